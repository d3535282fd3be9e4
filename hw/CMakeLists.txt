# hw/ - the kernel listing as the device under test on the host, and the
# scripts that drive Vitis HLS C simulation and the PYNQ board.
