#!/usr/bin/env python3
"""The gate's mutation run over the kernel listing (docs/gate.md, "Mutation score").

Each mutant is the listing (hw/kernel/dma_master_test.cpp) with one change,
built as the host test bench (hw/tb/tb_dma_master_test.cpp, the LP64 build, as
hw/tb/CMakeLists.txt builds it: -O0 -ffp-contract=off -fno-fast-math), run on
the gate set and judged by `quadcheck gate` against the unmutated model
profile the host bench matches (csim-lp64). A mutant the LP64 bench does not
kill is then tried on the int32 build against `intended`. A mutant is

  killed      the gate fails (exit 1), cannot judge it (exit 2), or the bench
              crashes or times out
  survived    the gate passes on both builds
  equivalent  it survives and is listed, with the reason, in equivalent.txt
  stillborn   it does not compile (not counted)

Operators: relational (ror) and arithmetic (aor) operator replacement;
constant and literal changes, float suffixes included (lit); operand swaps
(swap); statement deletion (del); off-by-one in loop bounds and indices (the
ror and lit operators on loop conditions, starts and buffer indices); fused
multiply-adds (fma); reassociated sums and products (assoc); changed initial
values (the lit operator on initialisers).

A survivor is then resolved with the solver where the mutant has a solver
form (`quadcheck equiv listing mutant:ID`, solver/mutant.hpp; under
csim-lp64 and intended, the two builds' profiles): proved equivalent (the
verdict, solver and seconds recorded in WORK/resolved.txt, and it counts as
equivalent), or a distinguishing vector (WORK/new-vectors/<ID>.jsonl, replayed
by equiv: a new gate vector; the mutant stays a survivor, a hole of the set),
or unresolved (no solver form, or unknown). A listed equivalent mutant with a
solver form is proved too; a listed one that the solver separates is WRONG.

usage: mutate.py --quadcheck EXE --source-dir DIR --work DIR [--cxx g++]
                 [--equivalent FILE] [--limit N] [--list] [--no-solver]
       mutate.py --quadcheck EXE --source-dir DIR --work DIR --resolve ID[,ID...]
Exit status 0 when every mutant is killed or equivalent (listed or proved;
and every entry of the list is a mutant that survives), 1 otherwise, 2 on bad
usage or a missing tool. With --resolve: only the solver step on those ids
(nothing is built); 0 when each is proved equivalent, 1 otherwise.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time

# ---- Mutation operators -------------------------------------------------------

TOKEN = re.compile(r"0x[0-9a-fA-F]+|\d+\.\d*[fF]?|\d+[fF]?|[A-Za-z_]\w*|>>|<<|<=|>=|==|!=|&&|\|\||[-+*/<>=!&|(){}\[\];,.]")
OPERAND_END = re.compile(r"^(0x[0-9a-fA-F]+|\d.*|[A-Za-z_]\w*|\)|\])$")
OPERAND_START = re.compile(r"^(0x[0-9a-fA-F]+|\d.*|[A-Za-z_]\w*|\()$")
KEYWORDS = {"float", "int", "long", "const", "void", "volatile", "return", "if", "else", "for", "continue"}

ROR = {"<": ["<=", ">", "!="], "<=": ["<"], ">": [">=", "<", "!="], ">=": [">"], "==": ["!=", "<="], "!=": ["=="]}
AOR = {"+": ["-", "*"], "-": ["+", "/"], "*": ["/", "+"], "/": ["*", "-"], ">>": ["<<"]}


# Fused multiply-adds and reassociated products and sums, as (pattern, replacement).
PATTERN_RULES = [
    ("fma", [
        (r"\((\w+) \* (\w+)\) \+ \((\w+) \* (\w+)\)", r"fmaf(\1, \2, (\3 * \4))"),
        (r"\((\w+) \* (\w+)\) - \((.+)\)\;", r"fmaf(\1, \2, -(\3));"),
        (r"\((\w+) \+ (\w+) \* (\w+)\)", r"fmaf(\2, \3, \1)"),
        (r"\((\w+) \* (\w+) \+ (\w+) \* (\w+)\)", r"fmaf(\1, \2, \3 * \4)"),
        (r"(buff\[\d+ \+ mult\]) \* (\w+) \+ (buff\[\d+ \+ mult\]) \* (\w+)", r"fmaf(\1, \2, \3 * \4)"),
        (r"\((\w+) \* (\w+) \* (\w+)\) \+$", r"fmaf(\1 * \2, \3, 0.0f +"),
    ]),
    ("assoc", [
        (r"\((\w+) \* (\w+) \* (\w+)\)", r"(\1 * (\2 * \3))"),
        (r"\((\w+) \* (\w+) \* (\w+) \* (\w+)\)", r"(\1 * \2 * (\3 * \4))"),
        (r"(\(\w+ \* \w+\)) \+ (\(\w+ \* \w+\)) \+ (\(\w+ \* \w+\))", r"\1 + (\2 + \3)"),
        (r"\(\(n \* 0\.5F\) \* y \* y\)", r"((n * 0.5F) * (y * y))"),
        (r"\(4 \* A \* C\)", r"(4 * (A * C))"),
    ]),
]


def code_lines(text):
    """Line numbers (1-based) of the listing's code: after the includes, no comments, pragmas or preprocessor."""
    out = []
    started = False
    for n, line in enumerate(text.split("\n"), 1):
        s = line.strip()
        if s.startswith("#define MAX_QUAD"):
            started = True
            out.append(n)
            continue
        if not started or not s or s.startswith("#") or s.startswith("//"):
            continue
        out.append(n)
    return out


def strip_comment(line):
    k = line.find("//")
    return line if k < 0 else line[:k]


def tokens(line):
    return [(m.start(), m.end(), m.group()) for m in TOKEN.finditer(strip_comment(line))]


def literal_variants(tok):
    """Changed constants: +-1 for integers, a nudge and the float suffix for floats."""
    if tok.startswith("0x"):
        v = int(tok, 16)
        return [hex(v + 1), hex(v - 1)]
    if "." in tok:
        suffix = tok[-1] if tok[-1] in "fF" else ""
        body = tok[:-1] if suffix else tok
        nudged = repr(float(body) * 1.0001 if float(body) != 0 else 1.0)
        out = [nudged + suffix]
        out.append(body if suffix else body + "F")  # the float suffix removed / added
        return out
    suffix = tok[-1] if tok[-1] in "fF" else ""
    v = int(tok[:-1] if suffix else tok)
    out = [str(v + 1), str(v - 1) if v > 0 else str(v + 2)]
    if v in (2, 4):
        out.append(str(v) + ".0001")
    return out


def mutants(text):
    lines = text.split("\n")
    found = []

    def add(op, n, what, new_line):
        if new_line != lines[n - 1]:
            found.append({"id": "L%d:%s:%s" % (n, op, what), "line": n, "new": new_line, "op": op})

    for n in code_lines(text):
        line = lines[n - 1]
        toks = tokens(line)
        for k, (a, b, t) in enumerate(toks):
            prev = toks[k - 1][2] if k > 0 else ""
            nxt = toks[k + 1][2] if k + 1 < len(toks) else ""
            binary = bool(OPERAND_END.match(prev)) and prev not in KEYWORDS and bool(OPERAND_START.match(nxt)) \
                and nxt not in KEYWORDS
            if t in ROR and binary:
                for r in ROR[t]:
                    add("ror", n, "%d:%s->%s" % (a, t, r), line[:a] + r + line[b:])
            if t in AOR and binary:
                for r in AOR[t]:
                    add("aor", n, "%d:%s->%s" % (a, t, r), line[:a] + r + line[b:])
                # operand swap of two simple operands
                ints = {"mult", "x", "MAX_QUAD", "num_quads", "success_index"}
                int_operand = prev in ints or nxt in ints or re.match(r"^\d+$", prev) or re.match(r"^\d+$", nxt)
                if not int_operand and k >= 1 and k + 1 < len(toks) and re.match(r"^[A-Za-z_]\w*$|^\d", prev) and \
                        re.match(r"^[A-Za-z_]\w*$|^\d", nxt) and (k < 2 or toks[k - 2][2] not in "*/") and \
                        (k + 2 >= len(toks) or toks[k + 2][2] not in "*/[("):
                    pa, pb = toks[k - 1][0], toks[k - 1][1]
                    na, nb = toks[k + 1][0], toks[k + 1][1]
                    add("swap", n, "%d:%s%s%s" % (a, prev, t, nxt), line[:pa] + nxt + line[pb:na] + prev + line[nb:])
            if re.match(r"^(0x[0-9a-fA-F]+|\d)", t):
                for r in literal_variants(t):
                    add("lit", n, "%d:%s->%s" % (a, t, r), line[:a] + r + line[b:])
        s = strip_comment(line).strip()
        if s.endswith(";") and not s.startswith(("float ", "int ", "long ", "const ")) and s != "return;":
            add("del", n, "statement", re.sub(r"\S.*", "/* deleted */;", line, count=1))
        for op, rules in PATTERN_RULES:
            for k, (pat, rep) in enumerate(rules):
                if re.search(pat, line):
                    new = re.sub(pat, rep, line, count=1)
                    if new.count("(") == new.count(")"):
                        add(op, n, "rule%d" % k, new)
    # reassociated sums: two adjacent terms of a multi-line sum swapped
    code = code_lines(text)
    for n in code:
        a, b = lines[n - 1], lines[n] if n < len(lines) else ""
        if re.match(r"^\s*\(.*\) \+$", a) and re.match(r"^\s*\(.*\) \+$", b):
            swapped = re.sub(r"\S.*", b.strip(), a, count=1) + "\n" + re.sub(r"\S.*", a.strip(), b, count=1)
            found.append({"id": "L%d:assoc:swap_terms" % n, "line": n, "new": swapped, "op": "assoc", "span": 2})
    return found


def apply(text, m):
    lines = text.split("\n")
    span = m.get("span", 1)
    lines[m["line"] - 1:m["line"] - 1 + span] = [m["new"]]
    return "\n".join(lines)


# ---- Build, run, judge --------------------------------------------------------

def run(cmd, timeout=120, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout, **kw)


# The profiles of the two builds (lp64 against csim-lp64, int32 against intended).
RESOLVE_PROFILES = ("csim-lp64", "intended")


def resolve(quadcheck, mid, work, timeout=60):
    """The solver's verdict on a mutant: ("equivalent" | "different" | "unresolved", detail)."""
    vec_dir = os.path.join(work, "new-vectors")
    details = []
    for profile in RESOLVE_PROFILES:
        safe = re.sub(r"[^A-Za-z0-9_.-]", "_", mid)
        out = os.path.join(vec_dir, "%s.%s.jsonl" % (safe, profile))
        os.makedirs(vec_dir, exist_ok=True)
        try:
            r = run([quadcheck, "equiv", "listing", "mutant:" + mid, "--profile", profile, "--template", "sphere",
                     "--timeout", str(timeout), "--out", out], timeout=4 * timeout + 60)
        except subprocess.TimeoutExpired:
            return "unresolved", "quadcheck equiv did not return"
        last = (r.stdout.decode().strip().split("\n") or [""])[-1]
        if r.returncode == 1 and "wrote" in last:
            lines = r.stdout.decode().strip().split("\n")
            return "different", "%s; new gate vector %s (%s)" % (lines[-2].strip() if len(lines) > 1 else "", out,
                                                                 profile)
        if r.returncode != 0:
            why = last if r.returncode == 3 else (r.stderr.decode().strip() or last)
            return "unresolved", "%s: %s" % (profile, why[:200])
        # Only the local stage proves equivalence on every input; a path proof
        # holds on the template's inputs alone, so the mutant stays unresolved.
        if "equivalent (local" not in last:
            return "unresolved", "%s: %s (on the sphere template only)" % (profile, last.split(": ", 1)[-1][:200])
        details.append("%s: %s" % (profile, last.split(": ", 1)[-1]))
    return "equivalent", "proved by quadcheck equiv: " + "; ".join(details)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quadcheck", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--cxx", default=os.environ.get("CXX", "g++"))
    ap.add_argument("--cc", default=os.environ.get("CC", "gcc"), help="C compiler for the mutants")
    ap.add_argument("--equivalent", default=None)
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--ids", default="", help="comma-separated mutant ids: run only these")
    ap.add_argument("--list", action="store_true", help="list the mutants and stop")
    ap.add_argument("--no-solver", action="store_true", help="do not resolve survivors with quadcheck equiv")
    ap.add_argument("--resolve", default="", help="comma-separated mutant ids: only the solver step on these")
    a = ap.parse_args()
    if a.resolve:
        if not os.path.exists(a.quadcheck):
            print("mutate.py: missing %s" % a.quadcheck, file=sys.stderr)
            return 2
        os.makedirs(a.work, exist_ok=True)
        ok = True
        for mid in [x for x in a.resolve.split(",") if x]:
            kind, detail = resolve(a.quadcheck, mid, os.path.abspath(a.work))
            print("%-10s %s | %s" % (kind, mid, detail))
            ok = ok and kind == "equivalent"
        return 0 if ok else 1
    src = a.source_dir
    listing = os.path.join(src, "hw", "kernel", "dma_master_test.cpp")
    wrapper = os.path.join(src, "hw", "kernel", "listing_int32.cpp")
    tb = os.path.join(src, "hw", "tb", "tb_dma_master_test.cpp")
    equiv_path = a.equivalent or os.path.join(src, "gate", "mutation", "equivalent.txt")
    for p in (listing, wrapper, tb, a.quadcheck, equiv_path):
        if not os.path.exists(p):
            print("mutate.py: missing %s" % p, file=sys.stderr)
            return 2
    for tool in (a.cxx, a.cc):
        if not shutil.which(tool):
            print("mutate.py: no compiler %s" % tool, file=sys.stderr)
            return 2
    text = open(listing).read()
    ms = mutants(text)
    all_ids = {m["id"] for m in ms}
    if a.ids:
        wanted = set(x for x in a.ids.split(",") if x)
        ms = [m for m in ms if m["id"] in wanted]
    if a.limit:
        ms = ms[:a.limit]
    if a.list:
        for m in ms:
            print(m["id"], "|", m["new"].strip())
        return 0
    equivalent = {}
    for line in open(equiv_path):
        line = line.strip()
        if line and not line.startswith("#"):
            mid, _, why = line.partition(" ")
            equivalent[mid] = why.strip()
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)
    flags = ["-O0", "-ffp-contract=off", "-fno-fast-math", "-w"]
    # The listing is C: each mutant is compiled as C (-x c, about five times
    # faster than as C++, whose <math.h> pulls in <cmath>); its arithmetic is
    # the same (sqrt of a float is correctly rounded either way), and the
    # unmutated C build must pass the gate before any mutant counts. The test
    # bench (C++14) sees the kernel through an extern "C" declaration.
    shim = os.path.join(work, "kernel_c.h")
    with open(shim, "w") as f:
        f.write('extern "C" void qc_mut_kernel(volatile float* arr, int num_quads);\n')
    cc = a.cc
    # A private copy of quadcheck: a rebuild during the run must not change the judge.
    qc = os.path.join(work, "quadcheck")
    shutil.copy2(a.quadcheck, qc)
    a.quadcheck = qc
    gate_set = os.path.join(work, "gate.jsonl")
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    r = run([a.quadcheck, "gen", "--set", "gate", "--out", gate_set], env=env)
    if r.returncode != 0:
        print("mutate.py: quadcheck gen --set gate failed: %s" % r.stderr.decode(), file=sys.stderr)
        return 2
    builds = {}
    for variant, profile in (("lp64", "csim-lp64"), ("int32", "intended")):
        obj = os.path.join(work, "tb_%s.o" % variant)
        r = run([a.cxx, "-std=c++14", "-c", tb, "-o", obj, "-include", shim, "-DQC_TB_KERNEL=qc_mut_kernel",
                 "-DQC_TB_DEFAULT_BACKEND=\"csim-host\"", "-DQC_TB_VERSION=\"mutant\""] + flags)
        if r.returncode != 0:
            print("mutate.py: cannot build the test bench: %s" % r.stderr.decode(), file=sys.stderr)
            return 2
        builds[variant] = (obj, profile)

    def verdict(mtext, variant):
        obj, profile = builds[variant]
        msrc = os.path.join(work, "mutant.c")
        with open(msrc, "w") as f:
            f.write(mtext)
        unit = msrc
        if variant == "int32":
            unit = os.path.join(work, "mutant_int32.c")
            with open(unit, "w") as f:
                f.write(open(wrapper).read().replace('"dma_master_test.cpp"', '"mutant.c"'))
        exe = os.path.join(work, "mutant_" + variant)
        mobj = os.path.join(work, "mutant_%s.o" % variant)
        r = run([cc, "-x", "c", "-std=c99", "-c", unit, "-o", mobj, "-I", work, "-Ddma_master_test=qc_mut_kernel",
                 "-DcalcInvSqRoot=qc_mut_invsqrt"] + flags)
        if r.returncode != 0:
            return "stillborn"
        r = run([a.cxx, obj, mobj, "-o", exe, "-lm"])
        if r.returncode != 0:
            return "stillborn"
        res = os.path.join(work, "results_%s.jsonl" % variant)
        if os.path.exists(res):
            os.remove(res)
        try:
            r = run([exe, gate_set, res], timeout=60)
        except subprocess.TimeoutExpired:
            return "killed (timeout)"
        if r.returncode != 0:
            return "killed (bench exit %d)" % r.returncode
        r = run([a.quadcheck, "gate", "--in", gate_set, "--results", res, "--profile", profile])
        if r.returncode == 0:
            return "survived"
        return "killed (%s)" % r.stdout.decode().strip()[:160]

    # The unmutated listing must pass, or nothing below means anything.
    for variant in builds:
        v = verdict(text, variant)
        if v != "survived":
            print("mutate.py: the unmutated listing does not pass the gate on %s: %s" % (variant, v), file=sys.stderr)
            return 1
    t0 = time.time()
    counts = {"killed": 0, "survived": 0, "equivalent": 0, "stillborn": 0}
    survivors = []
    wrong = []  # listed as equivalent, yet killed (or separated by the solver): the argument was wrong
    resolved = []  # the solver's verdicts on survivors
    for m in ms:
        mtext = apply(text, m)
        v = verdict(mtext, "lp64")
        if v == "survived":
            v = verdict(mtext, "int32")
        kind = v.split(" ")[0]
        note = ""
        if kind == "survived" and not a.no_solver:
            how, detail = resolve(a.quadcheck, m["id"], work)
            resolved.append("%s %s %s" % (how, m["id"], detail))
            if how == "equivalent":
                note = "  [" + detail + "]"
                if m["id"] not in equivalent:
                    kind = "equivalent"
            elif how == "different":
                note = "  [" + detail + "]"
                if m["id"] in equivalent:
                    wrong.append(m["id"])
                    equivalent.pop(m["id"])
        if kind == "survived" and m["id"] in equivalent:
            kind = "equivalent"
        counts[kind] += 1
        if kind == "survived":
            survivors.append(m)
        if kind == "killed" and m["id"] in equivalent:
            wrong.append(m["id"])
        print("%-10s %s | %s%s%s" % (kind, m["id"], m["new"].strip()[:100],
                                      ("  [" + equivalent[m["id"]] + "]") if m["id"] in equivalent and
                                      kind == "equivalent" else "", note))
        sys.stdout.flush()
    if resolved:
        with open(os.path.join(work, "resolved.txt"), "w") as f:
            f.write("\n".join(resolved) + "\n")
    stale = [k for k in equivalent if k not in all_ids]
    total = counts["killed"] + counts["survived"] + counts["equivalent"]
    score = 100.0 * counts["killed"] / max(1, counts["killed"] + counts["survived"])
    print("mutation: %d mutants (%d stillborn not counted): killed %d, survived %d, equivalent %d; "
          "score %.1f%% of the non-equivalent; %.0f s" % (total, counts["stillborn"], counts["killed"],
                                                          counts["survived"], counts["equivalent"], score,
                                                          time.time() - t0))
    for s in survivors:
        print("SURVIVOR %s | %s" % (s["id"], s["new"].strip()))
    for k in stale:
        print("STALE equivalent.txt entry %s (no such mutant)" % k)
    for k in wrong:
        print("WRONG equivalent.txt entry %s (the gate kills it)" % k)
    return 0 if not survivors and not stale and not wrong else 1


if __name__ == "__main__":
    sys.exit(main())
