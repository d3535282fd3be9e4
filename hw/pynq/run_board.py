#!/usr/bin/env python3
"""Run a quadcheck vector file on the dma_master_test IP of a PYNQ-Z2 overlay.

    run_board.py --overlay design.bit --in V.jsonl --out R.jsonl [--resume]
                 [--ip dma_master_test_0] [--backend board] [--timeout 1.0]
                 [--max-resets 3] [--fsync-every 1.0]
                 [--reg-arr-lo OFF] [--reg-arr-hi OFF|none] [--reg-num-quads OFF]

For each vector: fill the kernel's 514-word buffer (allocated once with
pynq.allocate, in the layout of the paper's Figure 4), write the AXI-Lite
argument registers, start the IP, poll for completion with a timeout, read
back words 0-7, and append them to the result file (backend "board"; the
format of docs/vector-format.md), to be judged by `quadcheck judge` or
compared bit for bit with hw/pynq/compare.py.

Robust against the board (docs/hardware.md, "The board driver"):
 - results stream to R.jsonl.partial, one whole line per vector, fsync'd at
   least every --fsync-every seconds; the finished file is renamed to R.jsonl.
   A killed, interrupted (Ctrl-C, SIGTERM) or failed run continues with
   --resume from the last complete line, after checking that the partial
   file belongs to this vector file, bitstream, IP and registers;
 - a vector on which the IP hangs (no ap_done within --timeout) or is not
   idle before the start is recorded with status board_timeout or
   board_not_idle (words = out_init); the IP is then reset by reloading the
   overlay, and the run carries on, up to --max-resets resets;
 - the register offsets are read from the overlay's .hwh (its register map)
   and checked against the expected ones (the Vitis HLS map, or --reg-*);
 - the header records the backend, the SHA-256 of the bitstream and of the
   vector file, the PYNQ version, the board and the date; each result carries
   board_ns (the whole call as the host sees it: fill, syncs, registers, run)
   and ip_ns (ap_start written to ap_done seen).

Runs on the board (Python 3.8 on the PYNQ v2.7 image, 3.10 on v3.0), standard
library plus `pynq`; nothing here has been run on a board yet (docs/hardware.md).

Exit status (every failure is one line on stderr, never a traceback):
 0  every vector ran and none failed on the board; R.jsonl is complete;
 1  the board failed: a vector timed out or found the IP busy (R.jsonl is
    complete, those results carry the failure status), the resets ran out,
    the overlay did not load, allocation or a sync failed, or the run was
    interrupted (then R.jsonl.partial holds every finished vector: --resume);
 2  bad input or arguments: a missing or malformed file (FILE:LINE: message),
    a register map that differs from the expected one, an unwritable output,
    a partial file that does not belong to this run.
"""

import argparse
import hashlib
import json
import os
import signal
import sys
import time
import xml.etree.ElementTree as ElementTree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qcfiles  # noqa: E402

# ---- The IP's AXI-Lite register map -------------------------------------------
# The map Vitis HLS generates for `void dma_master_test(volatile float *arr, int
# num_quads)` with `s_axilite port=return`, `s_axilite port=num_quads` and
# `m_axi port=arr offset=slave` when m_axi addresses are 64 bits wide (pinned
# by hw/vitis: config_interface -m_axi_addr64 / syn.interface.m_axi_addr64):
# the generated x*_hw.h lists it, and the overlay's .hwh carries it as
# REGISTER elements (arr as arr_1 and arr_2). Every run checks these against
# the .hwh of the overlay it loads. UNCONFIRMED for the paper's bitstream.
REG_CTRL = 0x00       # bit 0 ap_start, bit 1 ap_done (clear on read), bit 2 ap_idle, bit 3 ap_ready
REG_ARR_LO = 0x10     # arr, bits 31..0 of the buffer's physical address
REG_ARR_HI = 0x14     # arr, bits 63..32 (0 on the Zynq-7000's 32-bit PS); None: no high word
REG_NUM_QUADS = 0x1C  # num_quads, int32 two's complement

AP_START = 0x1
AP_DONE = 0x2
AP_IDLE = 0x4
AP_READY = 0x8

EXIT_OK, EXIT_BOARD, EXIT_INPUT = 0, 1, 2


class BoardError(Exception):
    """The board failed (exit status 1)."""


class VectorFailure(BoardError):
    """The IP failed on one vector; the run records `status` and goes on."""
    status = ""


class Timeout(VectorFailure):
    status = "board_timeout"


class NotIdle(VectorFailure):
    status = "board_not_idle"


class Interrupted(BoardError):
    """SIGINT or SIGTERM arrived."""


class BadInput(Exception):
    """Bad input or arguments (exit status 2); str() is the one-line message."""


# ---- The register map of the .hwh -----------------------------------------------

def hwh_path_of(bitfile):
    """The .hwh that pynq.Overlay reads beside a .bit."""
    return os.path.splitext(bitfile)[0] + ".hwh"


def _int(text):
    t = text.strip().lower()
    return int(t, 16) if t.startswith("0x") else int(t, 10)


def read_register_map(hwh, ip):
    """{register name: (offset, size in bits)} of IP instance `ip` in the
    hardware handoff file `hwh` (MODULE INSTANCE=ip or FULLNAME=/ip, its
    REGISTER elements with ADDRESS_OFFSET and SIZE properties). Raises
    BadInput."""
    try:
        root = ElementTree.parse(hwh).getroot()
    except OSError as e:
        raise BadInput("%s:0: cannot open: %s (pynq.Overlay needs the .hwh beside the .bit)"
                       % (hwh, e.strerror or e))
    except ElementTree.ParseError as e:
        raise BadInput("%s:%d: not a hardware handoff file: %s" % (hwh, e.position[0], e))
    modules = list(root.iter("MODULE"))
    found = [m for m in modules if m.get("INSTANCE") == ip or (m.get("FULLNAME") or "").lstrip("/") == ip]
    if not found:
        names = sorted((m.get("FULLNAME") or m.get("INSTANCE") or "?").lstrip("/") for m in modules)
        raise BadInput("%s:0: no IP named %s in the overlay (IPs: %s); --ip names another"
                       % (hwh, ip, ", ".join(names) or "none"))
    regs = {}
    for r in found[0].iter("REGISTER"):
        props = {p.get("NAME"): p.get("VALUE") for p in r.findall("PROPERTY")}
        try:
            regs[r.get("NAME")] = (_int(props["ADDRESS_OFFSET"]), _int(props.get("SIZE", "32")))
        except (KeyError, ValueError, AttributeError):
            raise BadInput("%s:0: register %s of %s has no readable ADDRESS_OFFSET" % (hwh, r.get("NAME"), ip))
    return regs


def roles_of(regs):
    """The driver's registers {ctrl, arr_lo, arr_hi, num_quads} (offset or
    None when absent) in a register map: arr as arr_1/arr_2, or as one `arr`
    register (64 bits: low, then high at +4; 32 bits: no high word)."""
    out = {"ctrl": regs.get("CTRL", (None,))[0], "num_quads": regs.get("num_quads", (None,))[0]}
    if "arr_1" in regs:
        out["arr_lo"] = regs["arr_1"][0]
        out["arr_hi"] = regs["arr_2"][0] if "arr_2" in regs else None
    elif "arr" in regs:
        off, size = regs["arr"]
        out["arr_lo"], out["arr_hi"] = off, (off + 4 if size > 32 else None)
    else:
        out["arr_lo"] = out["arr_hi"] = None
    return out


def _hex(v):
    return "absent" if v is None else "0x%X" % v


def check_registers(hwh, ip, expected):
    """Raises BadInput (one line naming both) unless the .hwh's map of `ip`
    has every expected register at the expected offset."""
    got = roles_of(read_register_map(hwh, ip))
    bad = ["%s at %s, expected %s" % (k, _hex(got[k]), _hex(expected[k]))
           for k in ("ctrl", "arr_lo", "arr_hi", "num_quads") if got[k] != expected[k]]
    if bad:
        raise BadInput("%s:0: register map of %s differs from the expected one: %s "
                       "(rebuild the IP with 64-bit m_axi addresses, or give --reg-arr-lo/--reg-arr-hi/--reg-num-quads)"
                       % (hwh, ip, "; ".join(bad)))


# ---- One call of the IP -------------------------------------------------------------

class DmaMasterTest:
    """dma_master_test behind its AXI-Lite registers and one DMA buffer.

    `ip` needs read(offset) -> int and write(offset, value) (pynq.DefaultIP);
    `buffer` is a contiguous 514-word buffer (pynq.allocate(514, dtype="u4"))
    with .device_address, .sync_to_device(), .sync_from_device(). Words are
    handled as uint32 bit patterns throughout: no float conversion touches
    them, so NaN payloads and signalling NaNs reach the IP unchanged.
    `stop()` is polled while waiting (a signal arrived: raise Interrupted).
    """

    def __init__(self, ip, buffer, timeout=1.0, regs=None, clock_ns=None, stop=None):
        self.ip = ip
        self.buffer = buffer
        self.timeout_ns = int(timeout * 1e9)
        self.timeout = timeout
        r = {"ctrl": REG_CTRL, "arr_lo": REG_ARR_LO, "arr_hi": REG_ARR_HI, "num_quads": REG_NUM_QUADS}
        r.update(regs or {})
        self.regs = r
        self.clock_ns = clock_ns or (lambda: time.monotonic_ns())
        self.stop = stop or (lambda: False)
        view = memoryview(buffer).cast("B")
        if view.nbytes < 4 * qcfiles.BUFFER_WORDS:
            raise BoardError("buffer has %d bytes, the kernel reads %d" % (view.nbytes, 4 * qcfiles.BUFFER_WORDS))
        self.words = view.cast("I")  # native uint32 view (little-endian on both ARM and x86)
        self.polls = 0  # AXI-Lite reads of the control register in the last run (for the log)

    def _sync(self, name):
        try:
            getattr(self.buffer, name)()
        except Exception as e:  # pynq/xrt raise several kinds
            raise BoardError("%s failed: %s: %s" % (name, type(e).__name__, e))

    def run(self, buffer_words, num_quads):
        """One call; buffer_words are the 514 input words. Returns (words
        0-7, board_ns, ip_ns). Raises NotIdle, Timeout, BoardError (a failed
        sync), Interrupted."""
        t0 = self.clock_ns()
        ctrl = self.ip.read(self.regs["ctrl"])
        if not ctrl & AP_IDLE:
            raise NotIdle("the IP is not idle before start (control register 0x%X)" % ctrl)
        for k, u in enumerate(buffer_words):
            self.words[k] = u
        self._sync("sync_to_device")
        addr = int(self.buffer.device_address)
        self.ip.write(self.regs["arr_lo"], addr & 0xFFFFFFFF)
        if self.regs["arr_hi"] is not None:
            self.ip.write(self.regs["arr_hi"], (addr >> 32) & 0xFFFFFFFF)
        self.ip.write(self.regs["num_quads"], num_quads & 0xFFFFFFFF)
        self.ip.write(self.regs["ctrl"], AP_START)
        started = self.clock_ns()
        self.polls = 0
        while True:
            ctrl = self.ip.read(self.regs["ctrl"])
            self.polls += 1
            now = self.clock_ns()
            # ap_done is clear-on-read: seen once. ap_idle with ap_start
            # cleared also means finished (if something else read ap_done).
            if ctrl & AP_DONE or (ctrl & AP_IDLE and not ctrl & AP_START):
                break
            if now - started > self.timeout_ns:
                raise Timeout("the IP did not finish within %g s (control register 0x%X)" % (self.timeout, ctrl))
            if self.stop():
                raise Interrupted("interrupted while the IP ran")
        done = now
        self._sync("sync_from_device")
        out = [int(self.words[k]) for k in range(qcfiles.OUT_WORDS)]
        return out, self.clock_ns() - t0, done - started


# ---- The board: overlay, IP, buffer, reset ---------------------------------------

class Board:
    """Loads the overlay, finds the IP, allocates the buffer once; reset()
    reloads the overlay (reprogramming the PL resets the IP)."""

    def __init__(self, pynq, overlay, ip_name, regs, timeout, stop):
        self.pynq, self.overlay_path, self.ip_name = pynq, overlay, ip_name
        self.regs, self.timeout, self.stop = regs, timeout, stop
        self.buffer = None
        self.kernel = None
        self.resets = 0
        self.load()
        try:
            self.buffer = pynq.allocate(shape=(qcfiles.BUFFER_WORDS,), dtype="u4")
        except Exception as e:
            raise BoardError("cannot allocate the %d-word buffer: %s: %s" % (qcfiles.BUFFER_WORDS, type(e).__name__, e))
        self.kernel = DmaMasterTest(self.ip, self.buffer, timeout, regs, stop=stop)

    def load(self):
        try:
            ov = self.pynq.Overlay(self.overlay_path)
        except Exception as e:
            raise BoardError("cannot load the overlay %s: %s: %s" % (self.overlay_path, type(e).__name__, e))
        ip = getattr(ov, self.ip_name, None)
        if ip is None:
            raise BoardError("the overlay %s has no IP named %s (ip_dict: %s)"
                             % (self.overlay_path, self.ip_name, ", ".join(sorted(getattr(ov, "ip_dict", {})))))
        self.overlay, self.ip = ov, ip
        if self.kernel is not None:
            self.kernel.ip = ip

    def reset(self):
        self.resets += 1
        self.load()

    def free(self):
        free = getattr(self.buffer, "freebuffer", None)
        if free:
            try:
                free()
            except Exception:
                pass


# ---- The result file, streamed ----------------------------------------------------

def sha256_file(path):
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
    except OSError as e:
        raise BadInput("%s:0: cannot open: %s" % (path, e.strerror or e))
    return h.hexdigest()


# Header params a resumed run must share with the run it continues.
RESUME_KEYS = ("input_sha256", "backend", "bitstream_sha256", "ip", "registers")


class Stream:
    """Appends whole result lines to PATH.partial (one write per line, so a
    kill leaves only whole lines and at most one torn last line), fsyncs at
    least every `fsync_every` seconds, and renames to PATH when done."""

    def __init__(self, path, fsync_every, clock=time.monotonic):
        self.path, self.partial = path, path + ".partial"
        self.fsync_every, self.clock = fsync_every, clock
        self.fd = None
        self.last_sync = clock()

    def create(self, header):
        if os.path.exists(self.partial):
            raise BadInput("%s:0: a run was interrupted here: continue it with --resume, or delete the file"
                           % self.partial)
        try:
            self.fd = os.open(self.partial, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_APPEND, 0o644)
        except OSError as e:
            raise BadInput("%s:0: cannot write: %s" % (self.partial, e.strerror or e))
        self._write(header + "\n")
        self.sync()

    def resume(self, vectors, expect):
        """Opens PATH.partial for appending after its last complete line;
        returns how many vectors it holds. Checks its header against `expect`
        (RESUME_KEYS) and its ids against the vector file, in order."""
        p = self.partial
        try:
            with open(p, "rb") as f:
                data = f.read()
        except OSError as e:
            done = " (%s exists: that run is complete)" % self.path if os.path.exists(self.path) else ""
            raise BadInput("%s:0: cannot resume: %s%s" % (p, e.strerror or e, done))
        lines = data.split(b"\n")
        torn = lines.pop()  # after the last newline: b"" or a torn line
        if not lines:
            raise BadInput("%s:1: no complete header line to resume from; delete the file" % p)
        try:
            head = json.loads(lines[0].decode("utf-8"))
            params = head["quadcheck"]["params"]
            if head["quadcheck"]["kind"] != "results" or not isinstance(params, dict):
                raise ValueError("not a results header")
        except (ValueError, KeyError, TypeError, UnicodeDecodeError) as e:
            raise BadInput("%s:1: not a result file header: %s" % (p, e))
        for k in RESUME_KEYS:
            if params.get(k) != expect.get(k):
                raise BadInput("%s:1: was run with %s %s, this run has %s; resume with the same inputs"
                               % (p, k, json.dumps(params.get(k)), json.dumps(expect.get(k))))
        keep = len(lines[0]) + 1
        count = 0
        for n, raw in enumerate(lines[1:]):
            ln = n + 2
            try:
                r = qcfiles.parse_result_text(p, ln, raw.decode("utf-8"))
            except (qcfiles.InputError, UnicodeDecodeError) as e:
                if ln == len(lines):  # the last complete-looking line of a power cut: run it again
                    torn = raw
                    break
                raise BadInput(str(e) if isinstance(e, qcfiles.InputError) else "%s:%d: %s" % (p, ln, e))
            if count >= len(vectors) or r.id != vectors[count].id:
                want = vectors[count].id if count < len(vectors) else "(end of the vector file)"
                raise BadInput("%s:%d: result for %s, but vector %d of the vector file is %s"
                               % (p, ln, json.dumps(r.id), count + 1, json.dumps(want)))
            count += 1
            keep += len(raw) + 1
        try:
            if torn.strip(b"\0 \t\r"):
                sys.stderr.write("run_board: %s: dropped a torn last line (%d bytes); that vector runs again\n"
                                 % (p, len(torn)))
            os.truncate(p, keep)
            self.fd = os.open(p, os.O_WRONLY | os.O_APPEND)
        except OSError as e:
            raise BadInput("%s:0: cannot write: %s" % (p, e.strerror or e))
        return count

    def _write(self, text):
        data = text.encode("utf-8")
        while data:
            n = os.write(self.fd, data)
            data = data[n:]

    def write(self, line):
        self._write(line + "\n")
        if self.clock() - self.last_sync >= self.fsync_every:
            self.sync()

    def sync(self):
        os.fsync(self.fd)
        self.last_sync = self.clock()

    def finish(self):
        self.sync()
        os.close(self.fd)
        self.fd = None
        os.replace(self.partial, self.path)
        d = os.open(os.path.dirname(os.path.abspath(self.path)), os.O_RDONLY)
        try:
            os.fsync(d)
        finally:
            os.close(d)

    def close(self):
        if self.fd is not None:
            try:
                os.fsync(self.fd)
            finally:
                os.close(self.fd)
                self.fd = None


# ---- The run ----------------------------------------------------------------------------

def run_vectors(board, vectors, start, stream, backend, max_resets, stop, progress=None, every=1.0):
    """Runs vectors[start:], appending one line each. Returns {status: count}
    of the board failures recorded. Raises BoardError (a failed sync, a
    reload that failed, resets exhausted: the partial file keeps every
    finished vector) and Interrupted."""
    failures = {}
    progress = progress or sys.stderr
    last = time.monotonic()
    n = len(vectors)
    for k in range(start, n):
        if stop():
            raise Interrupted("interrupted")
        v = vectors[k]
        status = qcfiles.status_for(v.num_quads)
        extra = ()
        failure = None
        if v.num_quads > qcfiles.MAX_QUADS:
            words = list(v.out_init)  # not run: the listing would index past its arrays
        else:
            try:
                words, board_ns, ip_ns = board.kernel.run(qcfiles.buffer_words(v), v.num_quads)
                extra = (("board_ns", board_ns), ("ip_ns", ip_ns))
            except VectorFailure as e:
                failure = e
                words, status = list(v.out_init), e.status
        stream.write(qcfiles.result_line(qcfiles.Result(v.id, words, status, backend, "", extra=extra)))
        if failure is not None:
            failures[status] = failures.get(status, 0) + 1
            progress.write("run_board: vector %d (%s): %s; recorded as %s\n" % (k + 1, v.id, failure, status))
            if board.resets >= max_resets:
                raise BoardError("the IP failed again after %d resets (vector %d, %s): stopping"
                                 % (board.resets, k + 1, v.id))
            progress.write("run_board: resetting the IP (reloading the overlay, reset %d of at most %d)\n"
                           % (board.resets + 1, max_resets))
            board.reset()
        now = time.monotonic()
        if now - last >= every or k + 1 == n:
            progress.write("run_board: %d/%d vectors\n" % (k + 1, n))
            progress.flush()
            last = now
    return failures


def board_name():
    """The board as the PYNQ image names it ($BOARD, e.g. Pynq-Z2), else the
    device tree's model, else "unknown"."""
    if os.environ.get("BOARD"):
        return os.environ["BOARD"]
    try:
        with open("/proc/device-tree/model", "rb") as f:
            return f.read().rstrip(b"\0\n").decode("utf-8", "replace") or "unknown"
    except OSError:
        return "unknown"


def _offset(s):
    if s.lower() == "none":
        return None
    try:
        v = int(s, 0)
    except ValueError:
        raise argparse.ArgumentTypeError("not an offset: %r (e.g. 0x1C, or none)" % s)
    if not 0 <= v < 1 << 16 or v % 4:
        raise argparse.ArgumentTypeError("not a word offset of the AXI-Lite block: %r" % s)
    return v


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput("run_board: %s (run_board.py --help)" % message)


def parse_args(argv):
    ap = _Parser(description="Run a quadcheck vector file on the dma_master_test IP (PYNQ).")
    ap.add_argument("--overlay", required=True, help="bitstream (.bit, with its .hwh beside it)")
    ap.add_argument("--in", dest="inp", required=True, help="vector file (JSON Lines)")
    ap.add_argument("--out", required=True, help="result file (streamed to OUT.partial, renamed when complete)")
    ap.add_argument("--resume", action="store_true", help="continue the run in OUT.partial")
    ap.add_argument("--ip", default="dma_master_test_0",
                    help="IP instance name in the overlay (default dma_master_test_0, Vivado's default; UNCONFIRMED)")
    ap.add_argument("--backend", default="board", help="backend name in the result file")
    ap.add_argument("--timeout", type=float, default=1.0, help="seconds to wait for one call (default 1)")
    ap.add_argument("--max-resets", type=int, default=3, help="IP resets (overlay reloads) before giving up (default 3)")
    ap.add_argument("--fsync-every", type=float, default=1.0,
                    help="fsync the partial file at least this often, in seconds (0: after every vector)")
    ap.add_argument("--reg-arr-lo", type=_offset, default=REG_ARR_LO, help="offset of arr's low word (0x10)")
    ap.add_argument("--reg-arr-hi", type=_offset, default=REG_ARR_HI, help='offset of arr\'s high word (0x14) or "none"')
    ap.add_argument("--reg-num-quads", type=_offset, default=REG_NUM_QUADS, help="offset of num_quads (0x1C)")
    a = ap.parse_args(argv)
    if not a.timeout > 0 or a.max_resets < 0 or a.fsync_every < 0:
        raise BadInput("run_board: --timeout must be > 0, --max-resets and --fsync-every >= 0")
    return a


def main(argv=None):
    try:
        return _main(argv)
    except BadInput as e:
        print(str(e), file=sys.stderr)
        return EXIT_INPUT
    except qcfiles.InputError as e:
        print(str(e), file=sys.stderr)
        return EXIT_INPUT
    except Exception as e:  # never a traceback: one line, a board failure
        print("run_board: internal error: %s: %s" % (type(e).__name__, e), file=sys.stderr)
        return EXIT_BOARD


def _main(argv):
    try:
        args = parse_args(argv)
    except SystemExit as e:  # --help
        return EXIT_INPUT if e.code else EXIT_OK

    # Everything about the input before the (slow) overlay download.
    header, vectors = qcfiles.read_vectors(args.inp)
    regs = {"ctrl": REG_CTRL, "arr_lo": args.reg_arr_lo, "arr_hi": args.reg_arr_hi,
            "num_quads": args.reg_num_quads}
    bit_sha = sha256_file(args.overlay)
    hwh = hwh_path_of(args.overlay)
    check_registers(hwh, args.ip, regs)
    stream = Stream(args.out, args.fsync_every)
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.access(out_dir, os.W_OK):
        raise BadInput("%s:0: cannot write: the directory %s is not writable" % (args.out, out_dir))

    try:
        import pynq  # on the board only
    except ImportError as e:
        print("run_board: cannot import pynq (%s): run this on the board's PYNQ image" % e, file=sys.stderr)
        return EXIT_BOARD

    params = {"input": args.inp, "input_sha256": sha256_file(args.inp), "backend": args.backend, "profile": "",
              "overlay": args.overlay, "bitstream_sha256": bit_sha, "hwh_sha256": sha256_file(hwh),
              "pynq_version": str(getattr(pynq, "__version__", "unknown")), "board": board_name(),
              "ip": args.ip, "registers": regs, "timeout_s": args.timeout}
    if header:
        params["input_generator"] = header["generator"]
    seed = header["seed"] if header else 0

    # Ctrl-C and SIGTERM stop the run between vectors (or while the IP runs).
    signals = []
    old = {s: signal.signal(s, lambda n, f: signals.append(n)) for s in (signal.SIGINT, signal.SIGTERM)}
    stop = lambda: bool(signals)  # noqa: E731
    board = None
    start = 0
    try:
        if args.resume:  # checked before the overlay download
            start = stream.resume(vectors, params)
            print("run_board: resuming %s after %d of %d vectors" % (stream.partial, start, len(vectors)),
                  file=sys.stderr)
        elif os.path.exists(stream.partial):
            raise BadInput("%s:0: a run was interrupted here: continue it with --resume, or delete the file"
                           % stream.partial)
        failures = {}
        if start < len(vectors):
            board = Board(pynq, args.overlay, args.ip, regs, args.timeout, stop)
            if not args.resume:  # only once the board is up: a failed load leaves no file
                stream.create(qcfiles.header_line("run_board.py", seed, params))
            failures = run_vectors(board, vectors, start, stream, args.backend, args.max_resets, stop)
        stream.finish()
    except (BoardError, OSError) as e:
        what = "stopped by %s" % signal.Signals(signals[0]).name if signals else str(e)
        stream.close()
        if os.path.exists(stream.partial):
            print("run_board: %s; %s keeps every finished vector: rerun with --resume to continue"
                  % (what, stream.partial), file=sys.stderr)
        else:
            print("run_board: %s" % what, file=sys.stderr)
        return EXIT_BOARD
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        if board is not None:
            board.free()
    if failures:
        print("run_board: %d vectors -> %s, but %s on the board (recorded with those statuses; the gate fails them)"
              % (len(vectors), args.out, ", ".join("%d %s" % (c, s) for s, c in sorted(failures.items()))),
              file=sys.stderr)
        return EXIT_BOARD
    print("run_board: %d vectors on %s -> %s" % (len(vectors), args.backend, args.out), file=sys.stderr)
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
