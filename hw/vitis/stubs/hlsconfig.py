"""The command lines and config files the vitis-run / v++ stand-ins accept
(hlsstub.py)."""
import sys

import hlsstub


def parse_args(args, steps):
    """--mode hls, exactly one of `steps` (if any), --config F, --work_dir W."""
    out = {"step": None}
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("--mode", "--config", "--work_dir") and i + 1 < len(args):
            out[a] = args[i + 1]
            i += 2
            continue
        if a in steps and out["step"] is None:
            out["step"] = a
            i += 1
            continue
        hlsstub.die("unexpected argument %r in %s" % (a, args))
    if out.get("--mode") != "hls" or "--config" not in out or "--work_dir" not in out:
        hlsstub.die("need --mode hls --config F --work_dir W: %s" % args)
    if steps and out["step"] is None:
        hlsstub.die("need one of %s" % ", ".join(steps))
    return out


def read(path):
    """key=value lines; keys under [hls] as they are (part= above it)."""
    cfg = {}
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        hlsstub.die("cannot read the config %s: %s" % (path, e))
    section = ""
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith("["):
            section = s.strip("[]").lower()
            continue
        if "=" not in s:
            hlsstub.die("%s:%d: not key=value" % (path, n))
        k, v = s.split("=", 1)
        if k in cfg and not k.startswith("tb.file"):
            hlsstub.die("%s:%d: %s given twice" % (path, n, k))
        cfg[k] = v
    return cfg
