"""Tests of run_board.py and compare.py (stdlib unittest; no board, no numpy).

The `pynq` module is replaced by a fake: an overlay whose IP models the HLS
control protocol (ap_start, ap_done clear-on-read, ap_idle), keeps device
memory apart from the host view of each buffer (so a missing sync shows), and
computes its 8 output words from the buffer it reads at start:
 - by default with a stand-in function of the whole 514-word buffer and
   num_quads (CRC-based, with NaN payloads), so the expected words follow
   from the vector file and the layout of the format alone;
 - in the end-to-end test, by running the host C-simulation test bench
   (QUADCHECK_TB_LP64) on a one-vector file rebuilt from that buffer, so the
   board path must agree bit for bit with the test bench on the whole file.
Expected buffers are built here from the raw JSON (int(s, 16) of the bit
strings, the encodings the format document gives for the numbers), not with
qcfiles.

Environment (set by hw/tests/CMakeLists.txt; tests needing them are skipped
when absent): QUADCHECK (the quadcheck executable), QUADCHECK_TB_LP64.
"""

import hashlib
import io
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import types
import xml.etree.ElementTree as ElementTree
import unittest
import zlib
from contextlib import redirect_stderr, redirect_stdout

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import board_times  # noqa: E402
import compare  # noqa: E402
import qcfiles  # noqa: E402
import run_board  # noqa: E402

WORDS = 514


# ---- The fake pynq ------------------------------------------------------------

FIXTURE_HWH = os.path.join(HERE, "testdata", "dma_master_test.hwh")


def hwh_offsets(path, ip="dma_master_test_0"):
    """{register name: (offset, size)} of `ip` in a .hwh, read here with
    ElementTree (not with the driver's reader): the fake IP's register map."""
    root = ElementTree.parse(path).getroot()
    mod = [m for m in root.iter("MODULE") if m.get("INSTANCE") == ip][0]
    out = {}
    for r in mod.iter("REGISTER"):
        p = {e.get("NAME"): e.get("VALUE") for e in r.findall("PROPERTY")}
        out[r.get("NAME")] = (int(p["ADDRESS_OFFSET"], 0), int(p["SIZE"], 0))
    return out


def hwh_variant(src, dst, changes):
    """Copies the fixture .hwh, with {register: new ADDRESS_OFFSET or SIZE
    (name, value)} changes, or None to drop the register."""
    tree = ElementTree.parse(src)
    for mod in tree.getroot().iter("MODULE"):
        regs = mod.find("ADDRESSBLOCKS/ADDRESSBLOCK/REGISTERS")
        if regs is None:
            continue
        for r in list(regs):
            c = changes.get(r.get("NAME"), ())
            if c is None:
                regs.remove(r)
                continue
            for prop, value in c:
                for e in r.findall("PROPERTY"):
                    if e.get("NAME") == prop:
                        e.set("VALUE", value)
    tree.write(dst, encoding="UTF-8", xml_declaration=True)


class FakeBuffer(bytearray):
    """pynq.allocate's buffer: the host view is the bytearray itself; device
    memory is separate and only meets it at sync_to_device/sync_from_device."""

    def __init__(self, nbytes, address, board):
        super().__init__(nbytes)
        self.device_address = address
        self.device = bytearray(nbytes)
        self.board = board
        self.freed = False

    def sync_to_device(self):
        self.board.syncs += 1
        if self.board.syncs in self.board.sync_fail_at:
            raise RuntimeError("DMA cache flush failed (injected)")
        self.device[:] = self
        self.board.log.append(("sync_to_device",))

    def sync_from_device(self):
        self[:] = self.device
        self.board.log.append(("sync_from_device",))

    def freebuffer(self):
        self.freed = True


class FakeIP:
    """The HLS control protocol behind the register map of a .hwh (offsets by
    register name: CTRL, arr_1/arr_2 or a 32-bit arr, num_quads)."""

    def __init__(self, board, compute, regmap, latency=3):
        self.board = board
        self.compute = compute
        self.latency = latency  # control-register reads until done; None: never
        self.CTRL = regmap["CTRL"][0]
        if "arr_1" in regmap:
            self.ARR_LO, self.ARR_HI = regmap["arr_1"][0], regmap["arr_2"][0]
        else:
            self.ARR_LO, self.ARR_HI = regmap["arr"][0], None
        self.NUM_QUADS = regmap["num_quads"][0]
        self.regs = {o: 0 for o in (self.ARR_LO, self.ARR_HI, self.NUM_QUADS) if o is not None}
        self.starts = []  # (num_quads as int32, 514 input words) per start
        self.violations = []
        self.reset()

    def reset(self):
        self.busy = False
        self.done = False
        self.left = 0
        self.pending = None

    def write(self, offset, value):
        self.board.log.append(("w", offset, value))
        if not 0 <= value <= 0xFFFFFFFF:
            self.violations.append("write of %r to 0x%X is not a 32-bit word" % (value, offset))
        if self.busy:
            self.violations.append("write to 0x%X while running" % offset)
            return
        if offset == self.CTRL:
            if value & 1:
                self._start()
            return
        if offset not in self.regs:
            self.violations.append("write to unknown register 0x%X" % offset)
            return
        self.regs[offset] = value

    def _start(self):
        hi = self.regs[self.ARR_HI] if self.ARR_HI is not None else 0
        addr = self.regs[self.ARR_LO] | (hi << 32)
        buf = self.board.by_address.get(addr)
        if buf is None:
            self.violations.append("start with arr = 0x%X, not an allocated buffer" % addr)
            return
        n = self.regs[self.NUM_QUADS]
        n = n - (1 << 32) if n & 0x80000000 else n
        words = list(struct.unpack("<%dI" % WORDS, bytes(buf.device[:4 * WORDS])))
        k = len(self.starts)
        self.starts.append((n, words))
        if k in self.board.on_start:
            self.board.on_start[k]()
        out = self.compute(words, n)
        self.pending = (buf, out)
        self.busy = True
        self.done = False
        self.left = None if k in self.board.hang_at else self.latency

    def read(self, offset):
        if offset != self.CTRL:
            v = self.regs.get(offset, 0)
            self.board.log.append(("r", offset, v))
            return v
        if self.busy and self.left is not None:
            self.left -= 1
            if self.left <= 0:
                buf, out = self.pending
                buf.device[0:32] = struct.pack("<8I", *out)  # the kernel's final memcpy
                self.busy = False
                self.done = True
        v = (0x1 if self.busy else 0) | (0x2 if self.done else 0) | (0x4 if not self.busy else 0)
        self.done = False  # clear on read
        self.board.log.append(("r", offset, v))
        return v


class FakeBoard:
    """Builds a fake `pynq` module around one IP whose register map is read
    from a .hwh (the fixture by default). Faults: `hang_at` (start indices at
    which the IP never finishes), `stuck` (busy when the overlay first loads),
    `sync_fail_at` (1-based sync_to_device calls that raise), `on_start`
    ({start index: callable}), `load_fails`, `alloc_fails`."""

    def __init__(self, compute, latency=3, ip_name="dma_master_test_0", hwh=FIXTURE_HWH, hang_at=(),
                 stuck=False, sync_fail_at=(), on_start=None, load_fails=False, alloc_fails=False):
        self.log = []
        self.by_address = {}
        self.buffers = []
        self.overlays = []
        self.hang_at = set(hang_at)
        self.sync_fail_at = set(sync_fail_at)
        self.syncs = 0
        self.on_start = dict(on_start or {})
        self.ip = FakeIP(self, compute, hwh_offsets(hwh), latency)
        if stuck:
            self.ip.busy, self.ip.left = True, None
        board = self

        class Overlay:
            def __init__(self, path):
                if load_fails:
                    raise RuntimeError("Bitstream download failed (injected)")
                if board.overlays:  # reprogramming the PL resets the IP
                    board.ip.reset()
                board.overlays.append(path)
                setattr(self, ip_name, board.ip)
                self.ip_dict = {ip_name: {}}

        def allocate(shape, dtype="u4", **kw):
            assert dtype in ("u4", "uint32"), dtype
            if alloc_fails:
                raise MemoryError("CMA exhausted (injected)")
            n = shape[0] if isinstance(shape, tuple) else shape
            addr = 0x1F000000 + 0x10000 * len(board.buffers)  # a 32-bit PS address
            b = FakeBuffer(4 * n, addr, board)
            board.buffers.append(b)
            board.by_address[addr] = b
            return b

        self.module = types.ModuleType("pynq")
        self.module.Overlay = Overlay
        self.module.allocate = allocate
        self.module.__version__ = "0.0-fake"

    def patch_clock(self):
        """time.monotonic_ns advances 1000 ns per call: board times (and so
        the result files) are reproducible."""
        self._saved_clock = time.monotonic_ns
        t = [0]

        def clock():
            t[0] += 1000
            return t[0]
        time.monotonic_ns = clock

    def __enter__(self):
        self._saved = sys.modules.get("pynq")
        sys.modules["pynq"] = self.module
        self.patch_clock()
        return self

    def __exit__(self, *exc):
        time.monotonic_ns = self._saved_clock
        if self._saved is None:
            sys.modules.pop("pynq", None)
        else:
            sys.modules["pynq"] = self._saved
        return False


def stand_in(words, n):
    """The fake IP's outputs: a function of every input word and num_quads,
    with a signalling NaN payload in word 3 and -0 in word 5 on odd CRCs."""
    c = zlib.crc32(struct.pack("<%dI" % WORDS, *words) + struct.pack("<i", n))
    out = [(c * (k + 1) + k) & 0xFFFFFFFF for k in range(8)]
    out[3] = 0x7F800001 | (c & 0x3FFFFE)
    if c & 1:
        out[5] = 0x80000000
    return out


# ---- Vector files written here ----------------------------------------------------

def hexs(u):
    return "0x%08X" % u


def sphere():
    return [1, 0, 0, 0, 1, 0, 0, 1, 0, -1]


# (line text, expected num_quads, expected 514-word buffer or None when not run)
def handwritten_vectors():
    rows = []

    def add(obj, n, buffer):
        rows.append((json.dumps(obj), n, buffer))

    def buf(out_init, ray, quads):
        w = [0] * WORDS
        w[0:8] = out_init
        w[8:14] = ray
        for q, c in enumerate(quads):
            w[14 + 10 * q:24 + 10 * q] = c
        return w

    one = 0x3F800000
    sph = [one, 0, 0, 0, one, 0, 0, one, 0, 0xBF800000]
    # numbers, rounded per docs/vector-format.md: 0.1 is 0x3DCCCCCD,
    # 16777217 is 0x4B800000, -0.0 is 0x80000000, integer -0 is +0, 1e-46 is +0
    add({"id": "numbers", "num_quads": 1, "ray": [0, 0, -5, 0, 0, 1], "quads": [sphere()],
         "out_init": [0.1, 16777217, -0.0, 0, 1e-46, -1e-46, 1, 2]},
        1, buf([0x3DCCCCCD, 0x4B800000, 0x80000000, 0, 0, 0x80000000, one, 0x40000000],
               [0, 0, 0xC0A00000, 0, 0, one], [sph]))
    nan_ray = [0x7FC12345, 0x7F800001, 0xC0A00000, 0x00000001, 0x807FFFFF, one]
    add({"id": "nan-payloads", "num_quads": 1, "ray": [hexs(u) for u in nan_ray],
         "quads": [[hexs(u) for u in sph]]}, 1, buf([0] * 8, nan_ray, [sph]))
    add({"id": "zero", "num_quads": 0, "ray": [1, 2, 3, 4, 5, 6], "quads": [],
         "out_init": ["0x7FC00001"] * 8},
        0, buf([0x7FC00001] * 8, [one, 0x40000000, 0x40400000, 0x40800000, 0x40A00000, 0x40C00000], []))
    add({"id": "negative", "num_quads": -3, "ray": [0] * 6, "quads": []}, -3, buf([0] * 8, [0] * 6, []))
    fifty = [[hexs((q << 8) | k | 0x3F000000) for k in range(10)] for q in range(50)]
    add({"id": "fifty", "num_quads": 50, "ray": [0, 0, -5, 0, 0, 1], "quads": fifty},
        50, buf([0] * 8, [0, 0, 0xC0A00000, 0, 0, one], [[int(x, 16) for x in c] for c in fifty]))
    add({"id": "fifty-one", "num_quads": 51, "ray": [0] * 6, "quads": [sphere()] * 51,
         "out_init": [1, 2, 3, 4, 5, 6, 7, 8]}, 51, None)
    return rows


def write_vectors(path, rows, header=True, crlf_line=2):
    with open(path, "w", newline="") as f:
        if header:
            f.write('{"quadcheck":{"kind":"vectors","generator":"test","seed":42,"params":{}}}\n')
        f.write("\n")  # a blank line: counted, skipped
        for k, (text, _, _) in enumerate(rows):
            f.write(text + ("\r\n" if k == crlf_line else "\n"))


def read_json_lines(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def float_of(u):
    return struct.unpack("<f", struct.pack("<I", u))[0]


class Quiet:
    """Captures stdout and stderr of a main()."""

    def __enter__(self):
        self.out, self.err = io.StringIO(), io.StringIO()
        self._o, self._e = redirect_stdout(self.out), redirect_stderr(self.err)
        self._o.__enter__()
        self._e.__enter__()
        return self

    def __exit__(self, *exc):
        self._e.__exit__(*exc)
        self._o.__exit__(*exc)
        return False


class Base(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="qc_run_board_")
        # an overlay: a .bit (never read by the fake) with the fixture .hwh beside it
        self.bit = self.path("x.bit")
        with open(self.bit, "wb") as f:
            f.write(b"not a bitstream: the fake overlay never reads it\n")
        shutil.copy(FIXTURE_HWH, self.path("x.hwh"))
        os.environ["SOURCE_DATE_EPOCH"] = "1700000000"
        os.environ["BOARD"] = "Pynq-Z2"

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def no_temp_files(self):
        left = [n for n in os.listdir(self.dir) if ".tmp." in n]
        self.assertEqual(left, [], "temporary files left behind")


# ---- run_board ------------------------------------------------------------------

class RunBoardTest(Base):

    def run_main(self, board, vin, rout, *extra):
        with board, Quiet() as q:
            rc = run_board.main(["--overlay", self.bit, "--in", vin, "--out", rout] + list(extra))
        return rc, q

    def write_text(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)

    def one_line(self, q, *needles):
        err = q.err.getvalue()
        last = err.splitlines()[-1] if err else ""
        self.assertNotIn("Traceback", err)
        for n in needles:
            self.assertIn(n, last, err)
        return last

    def clean_run(self, *extra):
        """The uninterrupted run's result file (bytes) on a healthy board."""
        vin, rout = self.path("v.jsonl"), self.path("clean.jsonl")
        write_vectors(vin, handwritten_vectors())
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout, *extra)
        self.assertEqual(rc, 0, q.err.getvalue())
        with open(rout, "rb") as f:
            return vin, f.read()

    def test_layout_registers_and_result_file(self):
        rows = handwritten_vectors()
        vin, rout = self.path("v.jsonl"), self.path("r.jsonl")
        write_vectors(vin, rows)
        board = FakeBoard(stand_in)
        rc, q = self.run_main(board, vin, rout)
        self.assertEqual(rc, 0, q.err.getvalue())
        self.assertEqual(board.ip.violations, [])
        self.assertEqual(board.overlays, [self.bit])
        self.assertIn("run_board: 6/6 vectors", q.err.getvalue())  # progress on stderr
        self.assertEqual(q.out.getvalue(), "")

        # The IP was started once per vector it can run (not for 51 quadrics),
        # with the buffer laid out as the format and Figure 4 say.
        ran = [r for r in rows if r[2] is not None]
        self.assertEqual(len(board.ip.starts), len(ran))
        for (n, words), (_, n_exp, buf_exp) in zip(board.ip.starts, ran):
            self.assertEqual(n, n_exp)
            self.assertEqual([hexs(u) for u in words], [hexs(u) for u in buf_exp])

        # The register protocol, per start: idle checked, buffer synced to the
        # device, arr (low, high) = the buffer's device address, num_quads as
        # a 32-bit two's complement word, then ap_start; polled until done,
        # then synced back.
        addr = board.buffers[0].device_address
        self.assertEqual(len(board.buffers), 1)
        self.assertTrue(board.buffers[0].freed)
        log = board.log
        starts = [i for i, e in enumerate(log) if e[:2] == ("w", 0x00)]
        self.assertEqual(len(starts), len(ran))
        prev_end = 0
        for s, (_, n_exp, _) in zip(starts, ran):
            seg = log[prev_end:s + 1]
            self.assertEqual(seg[0], ("r", 0x00, 0x4), "idle read before the start")
            self.assertEqual(seg[1], ("sync_to_device",))
            self.assertEqual(seg[2:], [("w", 0x10, addr & 0xFFFFFFFF), ("w", 0x14, addr >> 32),
                                       ("w", 0x1C, n_exp & 0xFFFFFFFF), ("w", 0x00, 0x1)])
            # after the start: control reads until one shows ap_done, then the sync back
            end = log.index(("sync_from_device",), s)
            polls = log[s + 1:end]
            self.assertTrue(all(e[:2] == ("r", 0x00) for e in polls), polls)
            self.assertTrue(polls[-1][2] & 0x2 and not any(e[2] & 0x6 for e in polls[:-1]))
            prev_end = end + 1
        self.assertEqual(log[prev_end:], [])

        # The result file: a results header, one line per vector in order,
        # the stand-in's words (and out_init, not run, for 51 quadrics), the
        # core's status rule, backend "board", no profile, and decoded fields
        # that follow from the words.
        lines = read_json_lines(rout)
        head = lines[0]["quadcheck"]
        self.assertEqual(head["kind"], "results")
        self.assertEqual(head["seed"], 42)
        self.assertEqual(head["params"]["backend"], "board")
        self.assertEqual(head["params"]["registers"], {"ctrl": 0, "arr_lo": 16, "arr_hi": 20, "num_quads": 28})
        # provenance: the bitstream's and the vector file's digests, PYNQ, board, date
        with open(self.bit, "rb") as f:
            self.assertEqual(head["params"]["bitstream_sha256"], hashlib.sha256(f.read()).hexdigest())
        with open(vin, "rb") as f:
            self.assertEqual(head["params"]["input_sha256"], hashlib.sha256(f.read()).hexdigest())
        self.assertEqual(head["params"]["pynq_version"], "0.0-fake")
        self.assertEqual(head["params"]["board"], "Pynq-Z2")
        self.assertEqual(head["date"], "2023-11-14T22:13:20Z")
        recs = lines[1:]
        self.assertEqual([r["id"] for r in recs], [json.loads(t)["id"] for t, _, _ in rows])
        for rec, (text, n, buf_exp) in zip(recs, rows):
            exp = stand_in(buf_exp, n) if buf_exp is not None else [1, 2, 3, 4, 5, 6, 7, 8]
            if buf_exp is None:
                exp = [struct.unpack("<I", struct.pack("<f", x))[0] for x in exp]
            self.assertEqual(rec["words"], [hexs(u) for u in exp], rec["id"])
            self.assertEqual(rec["status"], "num_quads_above_50" if n > 50 else
                             "num_quads_negative" if n < 0 else "ok")
            self.assertEqual((rec["backend"], rec["profile"]), ("board", ""))
            self.assertEqual(rec["hit"], exp[0] != 0xBF800000)
            t = float_of(exp[0])
            if t == t and abs(t) != float("inf"):  # the decimal reads back to the same float
                self.assertEqual(struct.unpack("<I", struct.pack("<f", rec["t"]))[0], exp[0])
            # a signalling NaN with payload stays in words, "nan" in the decoded form
            if buf_exp is not None:
                self.assertEqual(rec["point"][2], "nan")
                # board time: the whole call, and the IP's run inside it (the
                # fake clock ticks 1 us per reading)
                self.assertGreater(rec["ip_ns"], 0)
                self.assertGreater(rec["board_ns"], rec["ip_ns"])
            else:
                self.assertNotIn("board_ns", rec)
        self.no_temp_files()

        # Readable by the comparison; equal to itself, different from a copy
        # with one bit changed.
        with Quiet():
            self.assertEqual(compare.main([rout, rout]), 0)

    def test_result_file_is_accepted_by_quadcheck_judge(self):
        qc = os.environ.get("QUADCHECK")
        if not qc:
            self.fail("QUADCHECK is not set (hw/tests/CMakeLists.txt sets it under ctest)")
        rows = handwritten_vectors()
        vin, rout = self.path("v.jsonl"), self.path("r.jsonl")
        write_vectors(vin, rows)
        # with a board failure recorded: quadcheck's reader knows the status
        rc, q = self.run_main(FakeBoard(stand_in, hang_at={1}), vin, rout, "--timeout", "0.001")
        self.assertEqual(rc, 1, q.err.getvalue())
        self.assertEqual(read_json_lines(rout)[2]["status"], "board_timeout")
        # board results name no profile: quadcheck judge refuses them without --profile
        p = subprocess.run([qc, "judge", "--in", vin, "--results", rout, "--out", self.path("j.jsonl"),
                            "--threads", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 2, p.stderr.decode())
        self.assertIn("--profile", p.stderr.decode())
        self.assertFalse(os.path.exists(self.path("j.jsonl")))
        p = subprocess.run([qc, "judge", "--in", vin, "--results", rout, "--out", self.path("j.jsonl"),
                            "--threads", "1", "--profile", "csim-lp64"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 0, p.stderr.decode())
        self.assertEqual(len(read_json_lines(self.path("j.jsonl"))), len(rows) + 1)

    # ---- board failures, one vector at a time ----------------------------------

    def test_hang_at_vector_k_is_recorded_and_the_ip_reset(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        board = FakeBoard(stand_in, hang_at={2})  # the third start never finishes
        rc, q = self.run_main(board, vin, rout, "--timeout", "0.01")
        self.assertEqual(rc, 1)
        self.one_line(q, "1 board_timeout on the board", "the gate fails them")
        self.assertIn("did not finish within 0.01 s", q.err.getvalue())
        self.assertEqual(board.overlays, [self.bit, self.bit], "one reset: the overlay reloaded")
        got = read_json_lines(rout)
        want = [json.loads(t) for t in clean.decode().splitlines()]
        self.assertEqual(len(got), len(want))
        # vector 3 (ran third: "zero") is recorded as board_timeout with out_init
        # as its words; every other line is the clean run's
        self.assertEqual(got[3]["id"], "zero")
        self.assertEqual(got[3]["status"], "board_timeout")
        self.assertEqual(got[3]["words"], ["0x7FC00001"] * 8)
        self.assertNotIn("board_ns", got[3])
        for k in (1, 2, 4, 5, 6):
            self.assertEqual(got[k], want[k], k)
        self.assertEqual(got[0]["quadcheck"]["params"]["timeout_s"], 0.01)
        self.assertEqual(board.ip.violations, [])
        # the reader of the format accepts the status
        _, results = qcfiles.read_results(rout)
        self.assertEqual(results[2].status, "board_timeout")
        self.no_temp_files()

    def test_resets_run_out(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        board = FakeBoard(stand_in, hang_at=set(range(100)))
        rc, q = self.run_main(board, vin, rout, "--timeout", "0.001", "--max-resets", "2")
        self.assertEqual(rc, 1)
        self.one_line(q, "failed again after 2 resets", "r.jsonl.partial keeps every finished vector",
                      "--resume")
        self.assertFalse(os.path.exists(rout))
        part = read_json_lines(rout + ".partial")
        self.assertEqual([r["status"] for r in part[1:]], ["board_timeout"] * 3)
        self.assertEqual(len(board.overlays), 3)
        # resumed on a healthy board: the recorded failures stay, the rest runs
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout, "--resume")
        self.assertEqual(rc, 0, q.err.getvalue())
        got = read_json_lines(rout)
        want = [json.loads(t) for t in clean.decode().splitlines()]
        self.assertEqual([r["status"] for r in got[1:4]], ["board_timeout"] * 3)
        self.assertEqual(got[4:], want[4:])

    def test_not_idle_is_recorded_and_the_ip_reset(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        board = FakeBoard(stand_in, stuck=True)  # busy when the overlay first loads
        rc, q = self.run_main(board, vin, rout)
        self.assertEqual(rc, 1)
        self.one_line(q, "1 board_not_idle on the board")
        got = read_json_lines(rout)
        want = [json.loads(t) for t in clean.decode().splitlines()]
        self.assertEqual(got[1]["status"], "board_not_idle")
        self.assertEqual(got[2:], want[2:])
        self.assertEqual(len(board.overlays), 2)
        # never started while busy
        self.assertEqual(board.ip.violations, [])

    def test_failed_sync_stops_then_resume_gives_the_uninterrupted_file(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        rc, q = self.run_main(FakeBoard(stand_in, sync_fail_at={3}), vin, rout)
        self.assertEqual(rc, 1)
        self.one_line(q, "sync_to_device failed: RuntimeError: DMA cache flush failed", "--resume")
        self.assertFalse(os.path.exists(rout))
        self.assertEqual(len(read_json_lines(rout + ".partial")), 3)  # header + 2: only the vector in flight lost
        # a new run without --resume refuses to overwrite the partial file
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout)
        self.assertEqual(rc, 2)
        self.one_line(q, "r.jsonl.partial:0: a run was interrupted here")
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout, "--resume")
        self.assertEqual(rc, 0, q.err.getvalue())
        self.assertIn("resuming", q.err.getvalue())
        with open(rout, "rb") as f:
            self.assertEqual(f.read(), clean)
        self.no_temp_files()

    # ---- register map -------------------------------------------------------------

    def test_wrong_offsets_are_one_line_naming_both(self):
        # an IP built with 32-bit m_axi addresses: arr is one 32-bit register,
        # num_quads moves to 0x18 (the fake IP decodes writes by this map)
        hwh_variant(FIXTURE_HWH, self.path("x.hwh"),
                    {"arr_1": [("SIZE", "32")], "arr_2": None, "num_quads": [("ADDRESS_OFFSET", "24")]})
        doc = ElementTree.parse(self.path("x.hwh"))
        for r in doc.getroot().iter("REGISTER"):
            if r.get("NAME") == "arr_1":
                r.set("NAME", "arr")
        doc.write(self.path("x.hwh"), encoding="UTF-8", xml_declaration=True)
        vin, rout = self.path("v.jsonl"), self.path("r.jsonl")
        write_vectors(vin, handwritten_vectors())
        board = FakeBoard(stand_in, hwh=self.path("x.hwh"))
        rc, q = self.run_main(board, vin, rout)
        self.assertEqual(rc, 2)
        self.assertEqual(q.err.getvalue().count("\n"), 1, q.err.getvalue())
        self.one_line(q, "x.hwh:0: register map of dma_master_test_0", "arr_hi at absent, expected 0x14",
                      "num_quads at 0x18, expected 0x1C")
        self.assertEqual(board.overlays, [], "checked before the overlay is loaded")
        self.assertFalse(os.path.exists(rout) or os.path.exists(rout + ".partial"))
        # the override flags name the map; then it runs, and the IP got every
        # argument at the offsets of its own map
        rc, q = self.run_main(board, vin, rout, "--reg-arr-hi", "none", "--reg-num-quads", "0x18")
        self.assertEqual(rc, 0, q.err.getvalue())
        self.assertEqual(board.ip.violations, [])
        self.assertEqual([n for n, _ in board.ip.starts], [1, 1, 0, -3, 50])
        self.assertNotIn(0x14, [e[1] for e in board.log if e[0] == "w"])
        # a wrong override is caught the same way
        rc, q = self.run_main(FakeBoard(stand_in), vin, self.path("r2.jsonl"), "--reg-num-quads", "0x20")
        self.assertEqual(rc, 2)
        self.one_line(q, "num_quads at 0x18, expected 0x20")

    def test_hwh_problems(self):
        vin, rout = self.path("v.jsonl"), self.path("r.jsonl")
        write_vectors(vin, handwritten_vectors())
        for name, action, needle in [
            ("missing", lambda: os.remove(self.path("x.hwh")), "x.hwh:0: cannot open"),
            ("not-xml", lambda: self.write_text("x.hwh", "<EDKSYSTEM><MODULES>\n"),
             "x.hwh:2: not a hardware handoff file"),
            ("no-ip", lambda: hwh_variant(FIXTURE_HWH, self.path("x.hwh"), {}), "no IP named other_0"),
        ]:
            with self.subTest(name):
                shutil.copy(FIXTURE_HWH, self.path("x.hwh"))
                action()
                extra = ["--ip", "other_0"] if name == "no-ip" else []
                board = FakeBoard(stand_in)
                rc, q = self.run_main(board, vin, rout, *extra)
                self.assertEqual(rc, 2)
                self.assertEqual(q.err.getvalue().count("\n"), 1, q.err.getvalue())
                self.one_line(q, needle)
                self.assertEqual(board.overlays, [])

    # ---- every other failure: one line, documented status ------------------------

    def test_failures_are_one_line_with_their_status(self):
        vin, rout = self.path("v.jsonl"), self.path("r.jsonl")
        write_vectors(vin, handwritten_vectors())
        cases = [
            ("overlay-load", FakeBoard(stand_in, load_fails=True), [], 1,
             "cannot load the overlay %s: RuntimeError: Bitstream download failed" % self.bit),
            ("allocate", FakeBoard(stand_in, alloc_fails=True), [], 1, "cannot allocate the 514-word buffer"),
            ("no-such-ip-object", FakeBoard(stand_in, ip_name="other_ip"), [], 1, "no IP named dma_master_test_0"),
            ("missing-vectors", FakeBoard(stand_in), ["--in", self.path("nope.jsonl")], 2,
             "nope.jsonl:0: cannot open"),
            ("missing-bit", FakeBoard(stand_in), ["--overlay", self.path("nope.bit")], 2, "nope.bit:0: cannot open"),
            ("unwritable", FakeBoard(stand_in), ["--out", self.path("no/such/dir/r.jsonl")], 2, "cannot write"),
            ("bad-offset", FakeBoard(stand_in), ["--reg-num-quads", "0x1D"], 2, "not a word offset"),
            ("bad-timeout", FakeBoard(stand_in), ["--timeout", "0"], 2, "--timeout must be > 0"),
            ("resume-nothing", FakeBoard(stand_in), ["--resume"], 2, "r.jsonl.partial:0: cannot resume"),
        ]
        for name, board, extra, status, needle in cases:
            with self.subTest(name):
                with board, Quiet() as q:
                    rc = run_board.main(["--overlay", self.bit, "--in", vin, "--out", rout] + extra)
                self.assertEqual(rc, status, q.err.getvalue())
                self.assertEqual(q.err.getvalue().count("\n"), 1, q.err.getvalue())
                self.one_line(q, needle)
                self.assertFalse(os.path.exists(rout) or os.path.exists(rout + ".partial"), name)
        # no pynq module at all (not on the board)
        saved = sys.modules.get("pynq")
        sys.modules["pynq"] = None
        try:
            with Quiet() as q:
                rc = run_board.main(["--overlay", self.bit, "--in", vin, "--out", rout])
        finally:
            if saved is None:
                sys.modules.pop("pynq", None)
            else:
                sys.modules["pynq"] = saved
        self.assertEqual(rc, 1)
        self.one_line(q, "cannot import pynq")

    # ---- resume --------------------------------------------------------------------

    def partial_after(self, vin, rout, k):
        """A partial file holding the first k results (a failed sync at k+1)."""
        rc, q = self.run_main(FakeBoard(stand_in, sync_fail_at={k + 1}), vin, rout)
        self.assertEqual(rc, 1, q.err.getvalue())
        return rout + ".partial"

    def test_torn_last_line_is_run_again(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        part = self.partial_after(vin, rout, 3)
        with open(part, "ab") as f:
            f.write(b'{"id":"fifty","words":["0x0000')  # a kill in the middle of a write
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout, "--resume")
        self.assertEqual(rc, 0, q.err.getvalue())
        self.assertIn("dropped a torn last line", q.err.getvalue())
        with open(rout, "rb") as f:
            self.assertEqual(f.read(), clean)
        # a power cut can leave zeros instead of the last line's bytes
        part = self.partial_after(vin, rout, 2)
        with open(part, "ab") as f:
            f.write(b"\0" * 300)
        rc, q = self.run_main(FakeBoard(stand_in), vin, rout, "--resume")
        self.assertEqual(rc, 0, q.err.getvalue())
        with open(rout, "rb") as f:
            self.assertEqual(f.read(), clean)

    def test_resume_checks_the_partial_file_against_this_run(self):
        vin, _ = self.clean_run()
        rout = self.path("r.jsonl")
        part = self.partial_after(vin, rout, 3)
        with open(part) as f:
            lines = f.read().splitlines()

        def attempt(text, *extra):
            with open(part, "w") as f:
                f.write(text)
            return self.run_main(FakeBoard(stand_in), vin, rout, "--resume", *extra)

        good = "\n".join(lines) + "\n"
        swapped = "\n".join([lines[0], lines[2], lines[1], lines[3]]) + "\n"
        rc, q = attempt(swapped)
        self.assertEqual(rc, 2)
        self.one_line(q, 'r.jsonl.partial:2: result for "nan-payloads", but vector 1 of the vector file is "numbers"')
        broken = "\n".join([lines[0], lines[1], "{not json", lines[3]]) + "\n"
        rc, q = attempt(broken)
        self.assertEqual(rc, 2)
        self.one_line(q, "r.jsonl.partial:3: malformed JSON")
        rc, q = attempt(good, "--backend", "board2")
        self.assertEqual(rc, 2)
        self.one_line(q, 'r.jsonl.partial:1: was run with backend "board", this run has "board2"')
        rc, q = attempt(good, "--reg-arr-hi", "none")
        self.assertEqual(rc, 2)  # the .hwh check comes first
        with open(self.bit, "ab") as f:
            f.write(b"another bitstream")
        rc, q = attempt(good)
        self.assertEqual(rc, 2)
        self.one_line(q, "was run with bitstream_sha256")
        with open(self.bit, "wb") as f:
            f.write(b"not a bitstream: the fake overlay never reads it\n")
        write_vectors(vin, handwritten_vectors()[:5])
        rc, q = attempt(good)
        self.assertEqual(rc, 2)
        self.one_line(q, "was run with input_sha256")

    # ---- kill and signals, in a child process ------------------------------------------

    def child(self, vin, rout, fault, *extra):
        """run_board.py in a child process, with a fake pynq module on its
        path (FakeBoard, configured by FAKE_PYNQ) and a reproducible clock."""
        fake = self.path("fake")
        os.makedirs(fake, exist_ok=True)
        with open(os.path.join(fake, "pynq.py"), "w") as f:
            f.write(FAKE_PYNQ_MODULE)
        env = dict(os.environ, PYTHONPATH=fake + os.pathsep + HERE, FAKE_PYNQ=json.dumps(fault),
                   PYTHONDONTWRITEBYTECODE="1")
        return subprocess.run([sys.executable, os.path.join(HERE, "run_board.py"), "--overlay", self.bit,
                               "--in", vin, "--out", rout] + list(extra),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, timeout=60)

    def test_kill_then_resume_gives_the_uninterrupted_file(self):
        vin, clean = self.clean_run()
        rout = self.path("r.jsonl")
        # SIGKILL in the middle of the fourth start: nothing can be flushed
        p = self.child(vin, rout, {"kill_at": 3, "signal": "SIGKILL"}, "--fsync-every", "0")
        self.assertEqual(p.returncode, -signal.SIGKILL, p.stderr.decode())
        self.assertFalse(os.path.exists(rout))
        part = read_json_lines(rout + ".partial")
        self.assertEqual(len(part), 1 + 3, "only the vector in flight is lost")
        p = self.child(vin, rout, {}, "--resume")
        self.assertEqual(p.returncode, 0, p.stderr.decode())
        with open(rout, "rb") as f:
            self.assertEqual(f.read(), clean)
        self.no_temp_files()

    def test_sigterm_while_the_ip_runs_then_resume(self):
        vin, clean = self.clean_run("--timeout", "30")
        rout = self.path("r.jsonl")
        # SIGTERM arrives while the second start hangs (timeout far away)
        p = self.child(vin, rout, {"kill_at": 1, "signal": "SIGTERM", "hang": True}, "--timeout", "30")
        err = p.stderr.decode()
        self.assertEqual(p.returncode, 1, err)
        self.assertNotIn("Traceback", err)
        self.assertIn("run_board: stopped by SIGTERM; %s.partial keeps every finished vector" % rout,
                      err.splitlines()[-1])
        self.assertEqual(len(read_json_lines(rout + ".partial")), 1 + 1)
        p = self.child(vin, rout, {}, "--resume")
        self.assertEqual(p.returncode, 0, p.stderr.decode())
        with open(rout, "rb") as f:
            self.assertEqual(f.read(), clean)

    def test_board_times_by_number_of_quadrics(self):
        vin, clean = self.clean_run()
        rout = self.path("clean.jsonl")
        recs = [json.loads(t) for t in clean.decode().splitlines()][1:]
        n_of = {"numbers": 1, "nan-payloads": 1, "zero": 0, "fifty": 50}  # ran with status ok
        want = {}
        for r in recs:
            if r["id"] in n_of:
                want.setdefault(n_of[r["id"]], []).append((r["board_ns"], r["ip_ns"]))
        rows = board_times.table(vin, rout)
        self.assertEqual(sorted(rows), [0, 1, 50])
        for n, t in want.items():
            b = sorted(x for x, _ in t)
            i = sorted(y for _, y in t)
            self.assertEqual(rows[n], (len(t), (b[0] + b[-1]) / 2, (i[0] + i[-1]) / 2), n)
        with Quiet() as q:
            self.assertEqual(board_times.main([vin, rout]), 0)
        line50 = [x for x in q.out.getvalue().splitlines() if x.split()[0] == "50"][0].split()
        self.assertEqual(float(line50[2]), round(rows[50][1] / 50 / 1e9, 9))
        # a file without board times (the host test bench's, say): exit 1; bad input: 2
        no_times = self.path("nt.jsonl")
        with open(no_times, "w") as f:
            f.write("\n".join(line.split(',"board_ns"')[0] + ("}" if ',"board_ns"' in line else "")
                              for line in clean.decode().splitlines()) + "\n")
        with Quiet() as q:
            self.assertEqual(board_times.main([vin, no_times]), 1)
        with Quiet() as q:
            self.assertEqual(board_times.main([vin, self.path("nope.jsonl")]), 2)
        self.assertIn("nope.jsonl:0: cannot open", q.err.getvalue())

    def test_ip_object_without_the_state_of_a_board(self):
        # DmaMasterTest alone: not idle and override of the registers
        board = FakeBoard(stand_in, stuck=True)
        buf = board.module.allocate((WORDS,))
        k = run_board.DmaMasterTest(board.ip, buf)
        with self.assertRaises(run_board.NotIdle):
            k.run([0] * WORDS, 1)
        board = FakeBoard(stand_in)
        buf = board.module.allocate((WORDS,))
        k = run_board.DmaMasterTest(board.ip, buf, regs={"arr_hi": None})
        k.run([0] * WORDS, 2)
        self.assertNotIn(0x14, [e[1] for e in board.log if e[0] == "w"])

    def test_bad_input(self):
        good = handwritten_vectors()[0][0]
        cases = [
            ("empty", "", 1, "no vectors in file (it is empty)"),
            ("header-only", '{"quadcheck":{"kind":"vectors"}}\n', 1, "no vectors in file"),
            ("results", '{"quadcheck":{"kind":"results"}}\n' + good + "\n", 1,
             'this is a file of "results", expected "vectors"'),
            ("syntax", good + "\n{\"id\":\"b\",,}\n", 2, "malformed JSON"),
            ("truncated", good + "\n{\"id\":\"b\"", 2, "truncated last line (no newline at end of file)"),
            ("ray5", '{"id":"a","num_quads":0,"ray":[0,0,0,0,0],"quads":[]}\n', 1, '"ray" has 5 values, needs 6'),
            ("bits", '{"id":"a","num_quads":0,"ray":["0x3F80000",0,0,0,0,0],"quads":[]}\n', 1,
             '"ray"[0]: bad float string "0x3F80000": need "0x" and exactly 8 hex digits'),
            ("range", '{"id":"a","num_quads":1,"ray":[0,0,0,0,0,0],"quads":[[1,2,3,1e39,5,6,7,8,9,0]]}\n', 1,
             '"quads"[0][3]: number 1e39 is beyond the float range'),
            ("count", '{"id":"a","num_quads":2,"ray":[0,0,0,0,0,0],"quads":[[1,2,3,4,5,6,7,8,9,0]]}\n', 1,
             'num_quads is 2 but "quads" has 1 entry'),
            ("float-count", '{"id":"a","num_quads":2.0,"ray":[0,0,0,0,0,0],"quads":[]}\n', 1,
             '"num_quads" must be an integer in the int32 range, got 2.0'),
            ("unknown", '{"id":"a","num_quads":0,"ray":[0,0,0,0,0,0],"quads":[],"out_int":[]}\n', 1,
             'unknown key "out_int"'),
            ("duplicate", good + "\n\n" + good + "\n", 3, 'duplicate id "numbers" (first on line 1)'),
            ("header-late", good + '\n{"quadcheck":{"kind":"vectors"}}\n', 2,
             'a provenance header ("quadcheck") is allowed only on line 1'),
            ("nan-literal", '{"id":"a","num_quads":0,"ray":[NaN,0,0,0,0,0],"quads":[]}\n', 1, "malformed JSON"),
        ]
        for name, text, line, message in cases:
            with self.subTest(name):
                vin, rout = self.path(name + ".jsonl"), self.path(name + ".out.jsonl")
                with open(vin, "w", newline="") as f:
                    f.write(text)
                board = FakeBoard(stand_in)
                rc, q = self.run_main(board, vin, rout)
                self.assertEqual(rc, 2)
                err = q.err.getvalue()
                self.assertEqual(err.count("\n"), 1, err)
                self.assertTrue(err.startswith("%s:%d: %s" % (vin, line, message)), err)
                self.assertFalse(os.path.exists(rout))
                self.assertEqual(board.overlays, [], "the overlay is not loaded for bad input")
        with Quiet() as q:
            self.assertEqual(run_board.main(["--in", "x"]), 2)
        self.assertEqual(q.err.getvalue().count("\n"), 1, q.err.getvalue())
        self.assertIn("--overlay", q.err.getvalue())
        self.no_temp_files()

    def test_numbers_round_to_nearest_binary32(self):
        # docs/vector-format.md: each encoding below is stated there or is the
        # boundary it describes (2^128 - 2^103 is the first number that
        # rounds to infinity; one less rounds to the largest finite float).
        cases = [("0.1", False, 0x3DCCCCCD), ("16777217", True, 0x4B800000), ("-0", True, 0),
                 ("-0.0", False, 0x80000000), ("1e-46", False, 0), ("-1e-46", False, 0x80000000),
                 ("1.4e-45", False, 1), ("1", True, 0x3F800000), ("-1", True, 0xBF800000),
                 ("340282356779733661637539395458142568447", True, 0x7F7FFFFF),
                 ("340282356779733661637539395458142568448", True, None), ("1e39", False, None),
                 ("-3.5e38", False, None)]
        for text, integer, bits in cases:
            with self.subTest(text):
                self.assertEqual(qcfiles.decimal_to_bits(text, integer), bits)


# ---- End to end with the host test bench --------------------------------------

def tb_compute(tb, workdir):
    """A fake IP that runs the host test bench on the buffer it was given."""
    count = [0]

    def compute(words, n):
        count[0] += 1
        nq = max(n, 0)
        vec = {"id": "x", "num_quads": n, "ray": [hexs(u) for u in words[8:14]],
               "quads": [[hexs(u) for u in words[14 + 10 * q:24 + 10 * q]] for q in range(nq)],
               "out_init": [hexs(u) for u in words[0:8]]}
        vin = os.path.join(workdir, "one.jsonl")
        rout = os.path.join(workdir, "one.out.jsonl")
        with open(vin, "w") as f:
            f.write(json.dumps(vec) + "\n")
        subprocess.run([tb, vin, rout], check=True, stdout=subprocess.DEVNULL)
        return [int(x, 16) for x in read_json_lines(rout)[1]["words"]]

    return compute, count


class EndToEndTest(Base):
    def test_board_path_equals_the_test_bench_bit_for_bit(self):
        tb, qc = os.environ.get("QUADCHECK_TB_LP64"), os.environ.get("QUADCHECK")
        if not tb or not qc:
            self.fail("QUADCHECK_TB_LP64 and QUADCHECK are not set (hw/tests/CMakeLists.txt sets them under ctest)")
        gen = self.path("gen.jsonl")
        subprocess.run([qc, "gen", "--out", gen, "--family", "mixed", "--rays", "specials", "--count", "40",
                        "--quads-per-vector", "3", "--seed", "5"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        vin = self.path("v.jsonl")
        with open(gen) as f:
            gen_lines = f.read().splitlines()
        write_vectors(vin, handwritten_vectors() + [(t, None, None) for t in gen_lines[1:]], header=False)
        work = self.path("ip")
        os.mkdir(work)
        compute, count = tb_compute(tb, work)
        board_out, tb_out = self.path("board.jsonl"), self.path("tb.jsonl")
        with FakeBoard(compute), Quiet() as q:
            rc = run_board.main(["--overlay", self.bit, "--in", vin, "--out", board_out])
        self.assertEqual(rc, 0, q.err.getvalue())
        self.assertEqual(count[0], len(gen_lines) - 1 + 5)  # every vector but the 51-quadric one
        subprocess.run([tb, vin, tb_out], check=True, stdout=subprocess.DEVNULL)
        with Quiet() as q:
            self.assertEqual(compare.main(["--same-text", board_out, tb_out]), 0, q.out.getvalue())
        # The comparison has teeth: one bit of one word changed is found.
        with open(board_out) as f:
            lines = f.read().splitlines()
        rec = json.loads(lines[1])
        rec["words"][6] = hexs(int(rec["words"][6], 16) ^ 0x80000000)
        lines[1] = json.dumps(rec)
        with open(self.path("flip.jsonl"), "w") as f:
            f.write("\n".join(lines) + "\n")
        with Quiet() as q:
            self.assertEqual(compare.main([self.path("flip.jsonl"), tb_out]), 1)
        self.assertIn("word 6 (normal.z)", q.out.getvalue())


# ---- compare.py -------------------------------------------------------------------

class CompareTest(Base):
    def write(self, name, recs, header=True):
        p = self.path(name)
        with open(p, "w") as f:
            if header:
                f.write('{"quadcheck":{"kind":"results","generator":"t","seed":0,"params":{}}}\n')
            for r in recs:
                f.write(json.dumps(r) + "\n")
        return p

    def rec(self, id, words, status="ok", backend="x"):
        return {"id": id, "words": [hexs(u) for u in words], "status": status, "backend": backend,
                "profile": "", "hit": True, "t": 1}

    def run_compare(self, *args):
        with Quiet() as q:
            rc = compare.main(list(args))
        return rc, q.out.getvalue(), q.err.getvalue()

    def test_equal_and_each_kind_of_difference(self):
        base = [0x40800000, 0, 0, 0xBF800000, 0, 0, 0xBF7F910F, 0]
        a = self.write("a.jsonl", [self.rec("p", base), self.rec("q", base)])
        b = self.write("b.jsonl", [self.rec("p", base, backend="other"), self.rec("q", base)])
        self.assertEqual(self.run_compare(a, b)[0], 0)  # backend names may differ
        for name, recs, needle in [
            ("zero", [self.rec("p", base[:1] + [0x80000000] + base[2:]), self.rec("q", base)],
             '"p": word 1 (point.x): 0x00000000 vs 0x80000000'),
            ("nan", [self.rec("p", base), self.rec("q", base[:7] + [0x7FC00001])], '"q": word 7'),
            ("status", [self.rec("p", base, status="num_quads_negative"), self.rec("q", base)],
             '"p": status ok vs num_quads_negative'),
            ("order", [self.rec("q", base), self.rec("p", base)], "ids differ"),
            ("short", [self.rec("p", base)], "record count"),
        ]:
            with self.subTest(name):
                c = self.write(name + ".jsonl", recs)
                rc, out, _ = self.run_compare(a, c)
                self.assertEqual(rc, 1)
                self.assertIn(needle, out)

    def test_same_text_checks_the_decoded_fields(self):
        base = [0x3F800000] * 8
        a = self.write("a.jsonl", [self.rec("p", base)])
        r = self.rec("p", base)
        r["t"] = 1.0
        b = self.write("b.jsonl", [r])
        self.assertEqual(self.run_compare(a, b)[0], 0)
        rc, out, _ = self.run_compare("--same-text", a, b)
        self.assertEqual(rc, 1)
        self.assertIn("decoded fields differ", out)

    def test_bad_input(self):
        base = [0] * 8
        good = self.write("good.jsonl", [self.rec("p", base)])
        bad_words = dict(self.rec("p", base))
        bad_words["words"] = [0] * 8
        for name, path in [("missing", self.path("nope.jsonl")),
                           ("number-words", self.write("n.jsonl", [bad_words])),
                           ("vectors", self.path("v.jsonl"))]:
            if name == "vectors":
                with open(path, "w") as f:
                    f.write('{"quadcheck":{"kind":"vectors"}}\n{"id":"a"}\n')
            with self.subTest(name):
                rc, out, err = self.run_compare(good, path)
                self.assertEqual(rc, 2)
                self.assertRegex(err, r"^%s:\d+: .+\n$" % path.replace(".", r"\."))
        self.assertEqual(self.run_compare(good)[0], 2)

# The fake pynq module of the child-process tests (written to a temporary
# directory as pynq.py). FAKE_PYNQ: {"kill_at": start index, "signal": name,
# "hang": the start at kill_at never finishes}.
FAKE_PYNQ_MODULE = """
import json, os, signal
import test_run_board as t
_cfg = json.loads(os.environ.get("FAKE_PYNQ", "{}"))
_on = {}
if "kill_at" in _cfg:
    _sig = getattr(signal, _cfg["signal"])
    _on[_cfg["kill_at"]] = lambda: os.kill(os.getpid(), _sig)
_board = t.FakeBoard(t.stand_in, on_start=_on, hang_at={_cfg["kill_at"]} if _cfg.get("hang") else ())
_board.patch_clock()
Overlay = _board.module.Overlay
allocate = _board.module.allocate
__version__ = _board.module.__version__
"""

if __name__ == "__main__":
    unittest.main()
