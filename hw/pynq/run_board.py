#!/usr/bin/env python3
"""Run a quadcheck vector file on the dma_master_test IP of a PYNQ-Z2 overlay.

    run_board.py --overlay design.bit --in V.jsonl --out R.jsonl
                 [--ip dma_master_test_0] [--backend board] [--timeout 1.0]

For each vector: fill the kernel's 514-word buffer (allocated once with
pynq.allocate, in the layout of the paper's Figure 4), write the AXI-Lite
argument registers, start the IP, poll for completion with a timeout, read
back words 0-7, and write them to a quadcheck result file (backend "board";
the format of docs/vector-format.md, the same as `quadcheck eval` and the
C simulation test bench write), to be judged by `quadcheck judge` or compared
bit for bit with hw/pynq/compare.py.

Runs on the board (Python 3.8 on the PYNQ v2.7 image, 3.10 on v3.0), standard
library plus `pynq`; nothing here has been run on a board yet (docs/hardware.md).

Exit status: 0 when every vector ran; 1 when the board failed (the IP never
finished, was not idle, the overlay has no such IP); 2 on bad input (one line
FILE:LINE: message) or bad arguments. No result file is left unless it is
complete.
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qcfiles  # noqa: E402

# ---- The IP's AXI-Lite register map -------------------------------------------
# Sources: AMD UG1399 (the s_axilite register map) and the PYNQ docs (Overlay, MMIO): the
# map Vitis HLS generates for `void dma_master_test(volatile float *arr, int
# num_quads)` with `s_axilite port=return`, `s_axilite port=num_quads` and
# `m_axi port=arr offset=slave`, with the default 64-bit m_axi addresses.
# UNCONFIRMED for the paper's bitstream: read the generated
# solution/impl/ip/drivers/*/src/x*_hw.h or the overlay's `register_map` and
# override with --reg-* if they differ (with 32-bit addresses there is no
# high word and num_quads moves).
REG_CTRL = 0x00       # bit 0 ap_start, bit 1 ap_done (clear on read), bit 2 ap_idle, bit 3 ap_ready
REG_ARR_LO = 0x10     # arr, bits 31..0 of the buffer's physical address
REG_ARR_HI = 0x14     # arr, bits 63..32 (0 on the Zynq-7000's 32-bit PS); None: no high word
REG_NUM_QUADS = 0x1C  # num_quads, int32 two's complement

AP_START = 0x1
AP_DONE = 0x2
AP_IDLE = 0x4
AP_READY = 0x8


class BoardError(Exception):
    """The IP did not behave (timeout, not idle): exit status 1."""


class DmaMasterTest:
    """dma_master_test behind its AXI-Lite registers and one DMA buffer.

    `ip` needs read(offset) -> int and write(offset, value) (pynq.DefaultIP);
    `buffer` is a contiguous 514-word buffer (pynq.allocate(514, dtype="u4"))
    with .device_address, .sync_to_device(), .sync_from_device(). Words are
    handled as uint32 bit patterns throughout: no float conversion touches
    them, so NaN payloads and signalling NaNs reach the IP unchanged.
    """

    def __init__(self, ip, buffer, timeout=1.0, regs=None, clock=time.monotonic, pause=None):
        self.ip = ip
        self.buffer = buffer
        self.timeout = timeout
        r = {"ctrl": REG_CTRL, "arr_lo": REG_ARR_LO, "arr_hi": REG_ARR_HI, "num_quads": REG_NUM_QUADS}
        r.update(regs or {})
        self.regs = r
        self.clock = clock
        self.pause = pause if pause is not None else (lambda: None)
        view = memoryview(buffer).cast("B")
        if view.nbytes < 4 * qcfiles.BUFFER_WORDS:
            raise ValueError("buffer has %d bytes, the kernel reads %d" % (view.nbytes, 4 * qcfiles.BUFFER_WORDS))
        self.words = view.cast("I")  # native uint32 view (little-endian on both ARM and x86)
        if self.words.itemsize != 4:
            raise ValueError("uint32 is not 4 bytes on this platform")
        self.polls = 0  # AXI-Lite reads of the control register in the last run (for the log)

    def run(self, buffer_words, num_quads):
        """Runs one call; buffer_words are the 514 input words; returns words 0-7."""
        ctrl = self.ip.read(self.regs["ctrl"])
        if not ctrl & AP_IDLE:
            raise BoardError("the IP is not idle before start (control register 0x%X)" % ctrl)
        for k, u in enumerate(buffer_words):
            self.words[k] = u
        self.buffer.sync_to_device()
        addr = int(self.buffer.device_address)
        self.ip.write(self.regs["arr_lo"], addr & 0xFFFFFFFF)
        if self.regs["arr_hi"] is not None:
            self.ip.write(self.regs["arr_hi"], (addr >> 32) & 0xFFFFFFFF)
        self.ip.write(self.regs["num_quads"], num_quads & 0xFFFFFFFF)
        self.ip.write(self.regs["ctrl"], AP_START)
        deadline = self.clock() + self.timeout
        self.polls = 0
        while True:
            ctrl = self.ip.read(self.regs["ctrl"])
            self.polls += 1
            # ap_done is clear-on-read: seen once. ap_idle with ap_start
            # cleared also means finished (if something else read ap_done).
            if ctrl & AP_DONE or (ctrl & AP_IDLE and not ctrl & AP_START):
                break
            if self.clock() > deadline:
                raise BoardError("the IP did not finish within %g s (control register 0x%X)"
                                 % (self.timeout, ctrl))
            self.pause()
        self.buffer.sync_from_device()
        return [int(self.words[k]) for k in range(qcfiles.OUT_WORDS)]


def evaluate(kernel, vector):
    """(words, status) of one vector. num_quads above 50 is not run (the
    listing would index past its arrays): words = out_init, as the core
    model reports it."""
    status = qcfiles.status_for(vector.num_quads)
    if vector.num_quads > qcfiles.MAX_QUADS:
        return list(vector.out_init), status
    return kernel.run(qcfiles.buffer_words(vector), vector.num_quads), status


def run_file(kernel, in_path, out_path, backend="board", params=None, progress=None,
             every=1.0):
    """Reads the vector file, runs every vector, writes the result file
    (complete or not at all). Raises qcfiles.InputError, BoardError."""
    header, vectors = qcfiles.read_vectors(in_path)
    p = {"input": in_path, "backend": backend, "profile": ""}
    p.update(params or {})
    if header:
        p["input_generator"] = header["generator"]
    seed = header["seed"] if header else 0
    progress = progress or sys.stderr
    last = time.monotonic()
    with qcfiles.ResultWriter(out_path, "run_board.py", seed, p) as out:
        for k, v in enumerate(vectors):
            words, status = evaluate(kernel, v)
            out.write(qcfiles.Result(v.id, words, status, backend, ""))
            now = time.monotonic()
            if (now - last >= every or k + 1 == len(vectors)):
                progress.write("run_board: %d/%d vectors\n" % (k + 1, len(vectors)))
                progress.flush()
                last = now
        out.commit()
    return len(vectors)


def _offset(s):
    if s.lower() == "none":
        return None
    return int(s, 0)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Run a quadcheck vector file on the dma_master_test IP (PYNQ).")
    ap.add_argument("--overlay", required=True, help="bitstream (.bit, with its .hwh beside it)")
    ap.add_argument("--in", dest="inp", required=True, help="vector file (JSON Lines)")
    ap.add_argument("--out", required=True, help="result file to write (atomically)")
    ap.add_argument("--ip", default="dma_master_test_0",
                    help="IP instance name in the overlay (default dma_master_test_0, Vivado's default; UNCONFIRMED)")
    ap.add_argument("--backend", default="board", help="backend name in the result file")
    ap.add_argument("--timeout", type=float, default=1.0, help="seconds to wait for one call")
    ap.add_argument("--reg-arr-lo", type=_offset, default=REG_ARR_LO)
    ap.add_argument("--reg-arr-hi", type=_offset, default=REG_ARR_HI, help='offset or "none"')
    ap.add_argument("--reg-num-quads", type=_offset, default=REG_NUM_QUADS)
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0

    # Bad input first, before the (slow) overlay download.
    try:
        qcfiles.read_vectors(args.inp)
    except qcfiles.InputError as e:
        print(str(e), file=sys.stderr)
        return 2

    import pynq  # on the board only

    overlay = pynq.Overlay(args.overlay)
    ip = getattr(overlay, args.ip, None)
    if ip is None:
        print("run_board: the overlay %s has no IP named %s (ip_dict: %s)"
              % (args.overlay, args.ip, ", ".join(sorted(getattr(overlay, "ip_dict", {})))), file=sys.stderr)
        return 1
    buffer = pynq.allocate(shape=(qcfiles.BUFFER_WORDS,), dtype="u4")
    try:
        kernel = DmaMasterTest(ip, buffer, timeout=args.timeout,
                               regs={"arr_lo": args.reg_arr_lo, "arr_hi": args.reg_arr_hi,
                                     "num_quads": args.reg_num_quads})
        params = {"overlay": args.overlay, "ip": args.ip,
                  "registers": {"ctrl": REG_CTRL, "arr_lo": args.reg_arr_lo,
                                "arr_hi": args.reg_arr_hi, "num_quads": args.reg_num_quads}}
        n = run_file(kernel, args.inp, args.out, args.backend, params)
    except qcfiles.InputError as e:
        print(str(e), file=sys.stderr)
        return 2
    except BoardError as e:
        print("run_board: %s" % e, file=sys.stderr)
        return 1
    finally:
        free = getattr(buffer, "freebuffer", None)
        if free:
            free()
    print("run_board: %d vectors on %s -> %s" % (n, args.backend, args.out), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
