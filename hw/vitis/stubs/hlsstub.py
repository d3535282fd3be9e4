"""Stand-ins for the Vitis HLS executables, for the tests of hw/vitis/run_csim.sh
(hw/vitis/test_run_csim.py). They record how they were called and emulate C
simulation and co-simulation by compiling the kernel and the test bench with
the host compiler (c++) and running the test bench. They test the scripts'
control flow and file handling; they are not Vitis, and say nothing about
what Vitis does (docs/hardware.md).

Environment:
  HLS_STUB_LOG          file that gets one line per call / Tcl command (TAB-separated)
  HLS_STUB_CACHE        directory for compiled test benches (reused across calls)
  HLS_STUB_COSIM_FLIP   1: the "RTL" run flips the sign of word 4 of its first result
"""

import hashlib
import json
import os
import shlex
import subprocess
import sys


def log(*fields):
    path = os.environ.get("HLS_STUB_LOG")
    if path:
        with open(path, "a") as f:
            f.write("\t".join(fields) + "\n")


def die(msg):
    sys.stderr.write("hls stub: %s\n" % msg)
    sys.exit(1)


def build(kernel, kflags, tb, tbflags):
    """Compiles kernel + test bench as csim would (unoptimised); returns the
    executable (cached by sources and flags)."""
    for f in (kernel, tb):
        if not os.path.isabs(f) or not os.path.isfile(f):
            die("source %s is not an existing absolute path" % f)
    h = hashlib.sha256()
    for part in (kernel, kflags, tb, tbflags):
        h.update(part.encode() + b"\0")
    for f in (kernel, tb):
        with open(f, "rb") as fh:
            h.update(fh.read())
    cache = os.environ.get("HLS_STUB_CACHE") or os.getcwd()
    os.makedirs(cache, exist_ok=True)
    exe = os.path.join(cache, "csim-%s.exe" % h.hexdigest()[:16])
    if not os.path.exists(exe):
        tmp = exe + ".%d" % os.getpid()
        objs = []
        for src, flags in ((kernel, kflags), (tb, tbflags)):
            obj = "%s.%d.o" % (tmp, len(objs))
            subprocess.run(["c++", "-O0"] + shlex.split(flags) + ["-c", src, "-o", obj], check=True)
            objs.append(obj)
        subprocess.run(["c++"] + objs + ["-o", tmp], check=True)
        for o in objs:
            os.remove(o)
        os.replace(tmp, exe)
    return exe


def run(role, kernel, kflags, tb, tbflags, argv):
    exe = build(kernel, kflags, tb, tbflags)
    args = argv.split()  # csim_design -argv / csim.argv: split on blanks
    rc = subprocess.run([exe] + args).returncode
    if rc != 0:
        die("%s: the test bench returned %d" % (role, rc))
    if role == "cosim" and os.environ.get("HLS_STUB_COSIM_FLIP") == "1":
        out = args[-1]
        with open(out) as f:
            lines = f.read().splitlines()
        k = 1 if lines[0].lstrip().startswith('{"quadcheck"') else 0
        rec = json.loads(lines[k])
        w = int(rec["words"][4], 16) ^ 0x80000000
        rec["words"][4] = "0x%08X" % w
        lines[k] = json.dumps(rec, separators=(",", ":"))
        with open(out, "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    # hlsstub.py run ROLE KERNEL KFLAGS TB TBFLAGS ARGV  (called by the Tcl prelude)
    if len(sys.argv) == 8 and sys.argv[1] == "run":
        run(*sys.argv[2:])
    elif len(sys.argv) >= 3 and sys.argv[1] == "log":
        log(*sys.argv[2:])
    else:
        die("usage: hlsstub.py run ROLE KERNEL KFLAGS TB TBFLAGS ARGV | log FIELD...")
