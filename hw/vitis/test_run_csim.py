"""Tests of hw/vitis/run_csim.sh against stand-ins for vitis_hls, vitis-run and
v++ (hw/vitis/stubs): they record their arguments and emulate C simulation and
co-simulation by compiling the listing and the test bench with the host
compiler. These tests check the script's control flow, the Tcl it runs, the
config file it writes and its file handling; they do NOT test Vitis
(docs/hardware.md).

Environment (set by hw/tests/CMakeLists.txt): QUADCHECK (the quadcheck
executable), QUADCHECK_BASH. The stand-ins need python3, tclsh and c++ on PATH.
"""

import json
import os
import shutil
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(HERE, "run_csim.sh")
STUBS = os.path.join(HERE, "stubs")
QUADCHECK = os.environ.get("QUADCHECK", "")
BASH = os.environ.get("QUADCHECK_BASH") or shutil.which("bash")

_cache = tempfile.mkdtemp(prefix="qc_hls_stub_cache_")  # one compile of the test bench for all tests


def records(path):
    with open(path) as f:
        lines = [json.loads(t) for t in f.read().splitlines() if t.strip()]
    return [r for r in lines if "quadcheck" not in r]


class RunCsimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not QUADCHECK:
            raise AssertionError("QUADCHECK is not set (hw/tests/CMakeLists.txt sets it under ctest)")
        cls.dir = tempfile.mkdtemp(prefix="qc_run_csim_")
        cls.v = os.path.join(cls.dir, "v.jsonl")
        env = dict(os.environ, SOURCE_DATE_EPOCH="0")
        subprocess.run([QUADCHECK, "gen", "--out", cls.v, "--family", "mixed", "--rays", "specials",
                        "--count", "60", "--quads-per-vector", "3"], check=True, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        cls.core = os.path.join(cls.dir, "core.jsonl")
        cls.odd = os.path.join(cls.dir, "odd.jsonl")
        for out, profile in ((cls.core, "csim-lp64"), (cls.odd, "lp64-odd")):
            subprocess.run([QUADCHECK, "eval", "--in", cls.v, "--out", out, "--profile", profile], check=True,
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def setUp(self):
        self.work = tempfile.mkdtemp(prefix="w_", dir=self.dir)
        self.log = os.path.join(self.work, "stub.log")

    def bin_with(self, *tools):
        """A directory on PATH holding only the named stand-ins."""
        d = tempfile.mkdtemp(prefix="bin_", dir=self.work)
        for t in tools:
            os.symlink(os.path.join(STUBS, t), os.path.join(d, t))
        return d

    def run_script(self, *args, tools=(), extra_env=None):
        # this PATH without any real Vitis tool, the stand-ins first
        keep = [d for d in os.environ.get("PATH", "").split(os.pathsep)
                if d and not any(os.path.exists(os.path.join(d, t)) for t in ("vitis_hls", "vitis-run", "v++"))]
        path = os.pathsep.join([self.bin_with(*tools)] + keep)
        env = dict(os.environ, PATH=path, HLS_STUB_LOG=self.log, HLS_STUB_CACHE=_cache, SOURCE_DATE_EPOCH="0")
        env.update(extra_env or {})
        p = subprocess.run([BASH, SCRIPT] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           env=env, timeout=300)
        err = p.stderr.decode()
        logf = os.path.join(self.work, "run_csim.log")
        if p.returncode != 0 and os.path.exists(logf):
            with open(logf) as f:
                err += "[run_csim.log]\n" + f.read()
        return p.returncode, p.stdout.decode(), err

    def calls(self):
        with open(self.log) as f:
            return [line.split("\t") for line in f.read().splitlines()]

    def out(self, name):
        return os.path.join(self.work, name)

    # ---- flow selection and bad arguments --------------------------------------

    def test_no_tool_on_path_is_one_line_and_exit_2(self):
        for args, needle in [
            ((), "neither vitis-run and v++ (2023.2 on) nor vitis_hls (up to 2023.1) is on PATH"),
            (("--flow", "tcl"), "--flow tcl: vitis_hls is not on PATH"),
            (("--flow", "cfg"), "--flow cfg: vitis-run and v++ must be on PATH"),
        ]:
            with self.subTest(args):
                rc, out, err = self.run_script(self.v, self.out("r.jsonl"), *args)
                self.assertEqual(rc, 2)
                self.assertEqual(err.count("\n"), 1, err)
                self.assertIn(needle, err)
                self.assertFalse(os.path.exists(self.out("r.jsonl")))

    def test_bad_arguments(self):
        tools = ("vitis_hls",)
        for args, needle in [
            ((self.v,), "usage"),
            ((self.out("nope.jsonl"), self.out("r.jsonl")), "nope.jsonl:0: cannot open"),
            ((self.v, self.out("r.jsonl"), "--cosim", "x"), "--cosim needs a positive number"),
            ((self.v, self.out("r.jsonl"), "--flow", "gui"), "--flow must be auto, tcl or cfg"),
            ((self.v, self.out("r.jsonl"), "--bogus"), "unknown option --bogus"),
            ((self.v, self.out("r r.jsonl")), "must not contain blanks"),
        ]:
            with self.subTest(args):
                rc, _, err = self.run_script(*args, tools=tools)
                self.assertEqual(rc, 2, err)
                self.assertIn(needle, err)
        self.assertFalse(os.path.exists(self.log), "no tool was called")

    # ---- the Tcl flow -------------------------------------------------------------------

    def test_tcl_flow_csim_expect(self):
        r = self.out("r.jsonl")
        rc, out, err = self.run_script(self.v, r, "--work", self.work, "--expect", self.core, tools=("vitis_hls",))
        self.assertEqual(rc, 0, err)
        self.assertIn("bit-identical", out)
        calls = self.calls()
        self.assertEqual(calls[0][:3], ["vitis_hls", "-f", SCRIPT.replace("run_csim.sh", "csim.tcl")])
        self.assertEqual(calls[0][3], "cwd=" + self.work)
        tcl = [c[1:] for c in calls if c[0] == "tcl"]
        self.assertIn(["set_part", "xc7z020clg400-1"], tcl)
        self.assertIn(["create_clock", "-period", "10"], tcl)
        self.assertIn(["config_interface", "-m_axi_addr64=true"], tcl)
        self.assertIn(["config_op", "fmadd", "-impl", "none"], tcl)
        self.assertIn(["add_files", "-tb", os.path.join(ROOT, "hw", "tb", "tb_dma_master_test.cpp"), "-cflags",
                       "-std=c++14 -ffp-contract=off -fno-fast-math"], tcl)
        self.assertIn(["add_files", os.path.join(ROOT, "hw", "kernel", "dma_master_test.cpp"), "-csimflags",
                       "-ffp-contract=off -fno-fast-math"], tcl)
        self.assertIn(["csim_design", "-argv", "--backend vitis-csim %s %s" % (self.v, r)], tcl)
        names = [c[0] for c in tcl]
        self.assertNotIn("csynth_design", names)
        self.assertNotIn("cosim_design", names)
        self.assertEqual({x["backend"] for x in records(r)}, {"vitis-csim"})
        # the comparison has teeth
        rc, out, err = self.run_script(self.v, self.out("r2.jsonl"), "--work", self.work, "--expect", self.odd,
                                       tools=("vitis_hls",))
        self.assertEqual(rc, 1, err)

    def test_tcl_flow_cosim_and_export(self):
        r, c = self.out("r.jsonl"), self.out("c.jsonl")
        rc, out, err = self.run_script(self.v, r, "--work", self.work, "--cosim", "5", "--cosim-out", c,
                                       "--synth", "--quadcheck", QUADCHECK, tools=("vitis_hls",))
        self.assertEqual(rc, 0, err)
        tcl = [x[1:] for x in self.calls() if x[0] == "tcl"]
        names = [x[0] for x in tcl]
        self.assertEqual(names[-4:], ["csim_design", "csynth_design", "cosim_design", "export_design"])
        cv = os.path.join(self.work, "cosim-vectors.jsonl")
        self.assertIn(["cosim_design", "-argv", "--backend vitis-cosim %s %s" % (cv, c)], tcl)
        self.assertIn(["export_design", "-format", "ip_catalog"], tcl)
        self.check_cosim(r, c, 5)
        self.assertTrue(os.path.exists(os.path.join(self.work, "qc_dma_master_test", "sol1", "impl", "ip",
                                                    "xilinx_com_hls_dma_master_test_1_0.zip")))

    def check_cosim(self, r, c, n):
        cv = os.path.join(self.work, "cosim-vectors.jsonl")
        with open(self.v) as f:
            vlines = f.read().splitlines()
        with open(cv) as f:
            self.assertEqual(f.read().splitlines(), vlines[:n + 1], "header and the first N vectors, verbatim")
        got = records(c)
        self.assertEqual([x["id"] for x in got], [x["id"] for x in records(r)][:n])
        self.assertEqual({x["backend"] for x in got}, {"vitis-cosim"})
        judged = records(os.path.join(self.work, "cosim-judge.jsonl"))
        self.assertEqual([x["id"] for x in judged], [x["id"] for x in got])

    # ---- the config-file flow ------------------------------------------------------

    def read_cfg(self):
        with open(os.path.join(self.work, "hls_config.cfg")) as f:
            text = f.read()
        cfg = {}
        for line in text.splitlines():
            if "=" in line and not line.startswith("#"):
                k, v = line.split("=", 1)
                cfg[k] = v
        return text, cfg

    def test_cfg_flow_is_chosen_by_path_and_matches_the_tcl_flow(self):
        r = self.out("r.jsonl")
        rc, out, err = self.run_script(self.v, r, "--work", self.work, "--expect", self.core,
                                       tools=("vitis_hls", "vitis-run", "v++"))
        self.assertEqual(rc, 0, err)
        calls = self.calls()
        self.assertEqual([c[0] for c in calls], ["vitis-run"], "2023.2 on: the config-file flow, csim only")
        cfgpath = os.path.join(self.work, "hls_config.cfg")
        self.assertEqual(calls[0][1:], ["--mode", "hls", "--csim", "--config", cfgpath, "--work_dir",
                                        os.path.join(self.work, "dma_master_test")])
        text, cfg = self.read_cfg()
        self.assertNotIn("/abs/path", text)
        self.assertEqual(cfg["part"], "xc7z020clg400-1")
        self.assertEqual(cfg["clock"], "10ns")
        self.assertEqual(cfg["flow_target"], "vivado")
        self.assertEqual(cfg["syn.top"], "dma_master_test")
        self.assertEqual(cfg["syn.interface.m_axi_addr64"], "1")
        self.assertEqual(cfg["syn.op"], "op:fmadd impl:none")
        self.assertIn("-ffp-contract=off", cfg["tb.cflags"].split())
        self.assertIn("-ffp-contract=off", cfg["syn.csimflags"].split())
        for key in ("syn.file", "tb.file"):
            self.assertTrue(os.path.isabs(cfg[key]) and os.path.isfile(cfg[key]), cfg[key])
        self.assertEqual(cfg["syn.file"], os.path.join(ROOT, "hw", "kernel", "dma_master_test.cpp"))
        self.assertEqual(cfg["csim.argv"], "--backend vitis-csim %s %s" % (self.v, r))
        self.assertNotIn("cosim.argv", cfg)
        # the two flows give the same file
        rt = self.out("rt.jsonl")
        rc, _, err = self.run_script(self.v, rt, "--work", self.out("wt"), "--flow", "tcl",
                                     tools=("vitis_hls", "vitis-run", "v++"))
        self.assertEqual(rc, 0, err)
        with open(r) as a, open(rt) as b:
            self.assertEqual(a.read(), b.read())

    def test_cfg_flow_cosim_synth_package(self):
        r, c = self.out("r.jsonl"), self.out("c.jsonl")
        rc, out, err = self.run_script(self.v, r, "--work", self.work, "--cosim", "7", "--cosim-out", c,
                                       "--synth", "--quadcheck", QUADCHECK, "--flow", "cfg",
                                       tools=("vitis-run", "v++"))
        self.assertEqual(rc, 0, err)
        steps = [(x[0], x[1] if x[0] == "v++" else x[3]) for x in self.calls()]
        self.assertEqual(steps, [("vitis-run", "--csim"), ("v++", "-c"), ("vitis-run", "--cosim"),
                                 ("vitis-run", "--package")])
        _, cfg = self.read_cfg()
        cv = os.path.join(self.work, "cosim-vectors.jsonl")
        self.assertEqual(cfg["cosim.argv"], "--backend vitis-cosim %s %s" % (cv, c))
        self.assertEqual(cfg["package.output.format"], "ip_catalog")
        self.check_cosim(r, c, 7)
        self.assertTrue(os.path.exists(os.path.join(self.work, "dma_master_test", "hls", "impl", "ip",
                                                    "xilinx_com_hls_dma_master_test_1_0.zip")))

    def test_cosim_that_differs_from_csim_fails(self):
        r = self.out("r.jsonl")
        rc, out, err = self.run_script(self.v, r, "--work", self.work, "--cosim", "3", "--quadcheck", QUADCHECK,
                                       tools=("vitis-run", "v++"), extra_env={"HLS_STUB_COSIM_FLIP": "1"})
        self.assertEqual(rc, 1, err)
        self.assertIn("word 4 (normal.x)", out)
        self.assertTrue(os.path.exists(self.out("r.cosim.jsonl")), "default --cosim-out")

    def test_cosim_needs_quadcheck(self):
        rc, _, err = self.run_script(self.v, self.out("r.jsonl"), "--work", self.work, "--cosim", "3",
                                     "--quadcheck", self.out("nope"), tools=("vitis-run", "v++"))
        self.assertEqual(rc, 2)
        self.assertIn("--cosim judges the RTL results", err)
        self.assertFalse(os.path.exists(self.log))

    def test_failing_tool_is_exit_1_with_the_log(self):
        # csim's test bench refuses a bad vector file: the step fails
        bad = self.out("bad.jsonl")
        with open(bad, "w") as f:
            f.write('{"id":"a","num_quads":1}\n')
        rc, _, err = self.run_script(bad, self.out("r.jsonl"), "--work", self.work, tools=("vitis-run", "v++"))
        self.assertEqual(rc, 1)
        script_err = err.split("[run_csim.log]")[0]
        self.assertIn("run_csim.sh: csim failed", script_err.splitlines()[-1])
        self.assertIn("run_csim.log", script_err.splitlines()[-1])

    def test_config_only_needs_no_tool(self):
        rc, out, err = self.run_script(self.v, self.out("r.jsonl"), "--work", self.work, "--config-only")
        self.assertEqual(rc, 0, err)
        self.assertEqual(out.strip(), os.path.join(self.work, "hls_config.cfg"))
        _, cfg = self.read_cfg()
        self.assertEqual(cfg["tb.file"], os.path.join(ROOT, "hw", "tb", "tb_dma_master_test.cpp"))


if __name__ == "__main__":
    unittest.main()
