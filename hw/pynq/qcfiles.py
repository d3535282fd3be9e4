"""quadcheck vector and result files, for the Python side of hw/ (Python 3.8+,
standard library only, so it runs on the PYNQ-Z2 image as well as the host).

The format is docs/vector-format.md; this is a second, independent reader and
writer of it (hw/ may use the vector format only, never the quadcheck
libraries), kept to what the board driver and the result comparison need:

- read_vectors(path): the vectors, every float as its binary32 bit pattern
  (a "0x" + 8 hex digit string, or a JSON number rounded to nearest, ties to
  even, computed exactly from the decimal text);
- read_results(path): id, words, status, backend, profile of each result
  (the decoded fields are ignored, as the format says readers must);
- ResultWriter: a result file in the form `quadcheck eval` writes, through a
  temporary file renamed into place only when complete.

Every problem with an input file raises InputError, whose str() is
"FILE:LINE: message" (LINE 0 when the file itself is the problem).
"""

import json
import os
import re
import time
from fractions import Fraction

# The kernel's buffer (core/include/quadcheck/core/layout.hpp, mirrored, not
# imported: the listing and the paper's Figure 4).
MAX_QUADS = 50
COEFFS_PER_QUAD = 10
OUT_WORDS = 8        # words 0-7: t, point x y z, normal x y z, index
RAY_ORIGIN = 8       # words 8-10: px py pz
RAY_WORDS = 6        # words 8-13: px py pz dx dy dz
QUAD_BASE = 14       # word 14 + 10 q + k: coefficient k of quadric q
BUFFER_WORDS = QUAD_BASE + MAX_QUADS * COEFFS_PER_QUAD  # 514, the m_axi depth
MINUS_ONE = 0xBF800000  # -1.0f, word 0 on a miss

STATUSES = ("ok", "num_quads_negative", "num_quads_above_50", "coefficients_missing",
            "board_timeout", "board_not_idle")
# The statuses of a vector the board driver could not run (docs/vector-format.md):
# words are its out_init, not a measurement.
BOARD_FAILURES = ("board_timeout", "board_not_idle")


class InputError(Exception):
    """A problem with an input file: str() is 'FILE:LINE: message'."""

    def __init__(self, path, line, message):
        super().__init__("%s:%d: %s" % (path, line, message))
        self.path = path
        self.line = line
        self.message = message


class _Syntax(Exception):
    pass


# ---- Floats -------------------------------------------------------------------

_BITS = re.compile(r"0[xX][0-9A-Fa-f]{8}\Z")


class _Number:
    """A JSON number, kept as its text (json's parse_int / parse_float)."""

    __slots__ = ("text", "integer")

    def __init__(self, text, integer):
        self.text = text
        self.integer = integer


def _reject_constant(name):
    raise _Syntax("%s is not JSON" % name)


def parse_bits(s):
    """'0x3F800000' -> 0x3F800000; None unless exactly 0x/0X and 8 hex digits."""
    if isinstance(s, str) and _BITS.match(s):
        return int(s[2:], 16)
    return None


def format_bits(u):
    return "0x%08X" % u


def round_to_binary32(q, negative):
    """Bit pattern of the binary32 nearest the rational q (ties to even);
    `negative` gives the sign of a zero. None when it rounds beyond the
    float range (to infinity)."""
    sign = 0x80000000 if (q < 0 or (q == 0 and negative)) else 0
    a = abs(q)
    if a == 0:
        return sign
    # e = floor(log2(a))
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    if e < -126:  # subnormal range: units of 2^-149
        m = round(a * Fraction(2) ** 149)  # Fraction rounds half to even
        return sign | m  # m == 2^23 is the smallest normal, encoded the same way
    m = round(a * Fraction(2) ** (23 - e))
    if m == 1 << 24:
        m = 1 << 23
        e += 1
    if e > 127:
        return None
    return sign | ((e + 127) << 23) | (m - (1 << 23))


def decimal_to_bits(text, integer):
    """A JSON number's text to binary32 bits; None when beyond the float range.
    A JSON integer -0 is the integer zero, +0 (docs/vector-format.md)."""
    negative = text.startswith("-") and not integer
    return round_to_binary32(Fraction(text), negative)


def bits_to_fraction(u):
    e = (u >> 23) & 0xFF
    m = u & 0x7FFFFF
    if e == 0:
        v = Fraction(m, 1 << 149)
    else:
        v = Fraction(m | (1 << 23)) * Fraction(2) ** (e - 150)
    return -v if u >> 31 else v


def decimal_for_people(u):
    """The decoded form of a word in a result file: the shortest decimal that
    reads back as the same binary32 (fixed or scientific, the shorter, fixed
    on a tie, as C++ std::to_chars writes it), or "nan" / "inf" / "-inf"."""
    e = (u >> 23) & 0xFF
    neg = bool(u >> 31)
    if e == 0xFF:
        if u & 0x7FFFFF:
            return '"nan"'
        return '"-inf"' if neg else '"inf"'
    a = u & 0x7FFFFFFF
    if a == 0:
        return "-0" if neg else "0"
    x = bits_to_fraction(a)
    digits, exp10 = None, 0
    for prec in range(1, 10):
        # nearest prec-digit decimal: digits d, value d * 10^(k)
        k = _floor_log10(x) - (prec - 1)
        scaled = x / (Fraction(10) ** k)
        d = round(scaled)  # half to even
        if d >= 10 ** prec:  # rounded up to one more digit
            k += 1
            d = round(x / (Fraction(10) ** k))
        best = None
        for cand in (d, d - 1, d + 1):  # nearest first; a neighbour only if strictly closer
            if cand < 10 ** (prec - 1) or cand >= 10 ** prec:
                continue
            val = Fraction(cand) * Fraction(10) ** k
            if round_to_binary32(val, False) != a:
                continue
            err = abs(val - x)
            if best is None or err < best[0]:
                best = (err, cand)
        if best is not None:
            digits = str(best[1])
            exp10 = k + prec - 1
            break
    digits = digits.rstrip("0") or "0"
    n = len(digits)
    sci = digits[0] + ("." + digits[1:] if n > 1 else "")
    sci += "e%s%02d" % ("-" if exp10 < 0 else "+", abs(exp10))
    if exp10 >= n - 1:
        fix = str(int(x))  # a whole number: its exact digits (binary32 integers are exact)
    elif exp10 >= 0:
        fix = digits[: exp10 + 1] + "." + digits[exp10 + 1:]
    else:
        fix = "0." + "0" * (-exp10 - 1) + digits
    out = fix if len(fix) <= len(sci) else sci
    return ("-" if neg else "") + out


def _floor_log10(x):
    """floor(log10(x)) for a positive Fraction, exactly."""
    k = len(str(x.numerator)) - len(str(x.denominator))
    while Fraction(10) ** k > x:
        k -= 1
    while Fraction(10) ** (k + 1) <= x:
        k += 1
    return k


# ---- Lines --------------------------------------------------------------------

def _pairs_no_duplicates(pairs):
    seen = set()
    for k, _ in pairs:
        if k in seen:
            raise _Syntax('key "%s" given twice' % k)
        seen.add(k)
    return dict(pairs)


def _loads(text):
    return json.loads(
        text,
        object_pairs_hook=_pairs_no_duplicates,
        parse_int=lambda s: _Number(s, True),
        parse_float=lambda s: _Number(s, False),
        parse_constant=_reject_constant,
    )


def _kind(v):
    if v is None:
        return "null"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, _Number):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    return "an object"


def _json_str(s):
    return json.dumps(s, ensure_ascii=False)


def _blank(s):
    return s.strip(" \t\r") == ""


def _looks_like_header(s):
    return re.match(r'[ \t]*\{[ \t]*"quadcheck"', s) is not None


def _lines(path):
    """(line number, text, unterminated) for each line; CR of CRLF removed."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(path, 0, "cannot open: %s" % (e.strerror or e))
    parts = data.split(b"\n")
    unterminated_last = parts[-1] != b""
    if not unterminated_last:
        parts.pop()
    out = []
    for i, raw in enumerate(parts):
        if raw.endswith(b"\r"):
            raw = raw[:-1]
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise InputError(path, i + 1, "malformed JSON: invalid UTF-8")
        out.append((i + 1, text, unterminated_last and i == len(parts) - 1))
    return out


def _records(path, kind, header_out):
    """Yields (line, parsed object) of each record, in line order, with the
    header, blank line, last-line, empty-file and duplicate-id rules of the
    format; the header (or None) is stored in header_out[0]."""
    lines = _lines(path)
    header_out[0] = None
    ids = {}
    count = 0
    for ln, text, unterminated in lines:
        if _blank(text):
            continue
        try:
            obj = _loads(text)
        except (ValueError, _Syntax) as e:
            msg = "malformed JSON: %s" % e
            if unterminated:
                msg = "truncated last line (no newline at end of file): " + msg
            raise InputError(path, ln, msg)
        if ln == 1 and _looks_like_header(text):
            header_out[0] = _check_header(path, ln, obj, kind)
            continue
        if not isinstance(obj, dict):
            raise InputError(path, ln, "a record must be a JSON object, got %s" % _kind(obj))
        if "quadcheck" in obj:
            raise InputError(path, ln, 'a provenance header ("quadcheck") is allowed only on line 1')
        i = obj.get("id")
        if not isinstance(i, str) or not i:
            raise InputError(path, ln, '"id" must be a non-empty string' if "id" in obj else 'missing key "id"')
        if i in ids:
            raise InputError(path, ln, "duplicate id %s (first on line %d)" % (_json_str(i), ids[i]))
        ids[i] = ln
        count += 1
        yield ln, obj
    if count == 0:
        last = lines[-1][0] if lines else 1
        raise InputError(path, last, "no %s in file%s" % (kind, "" if lines else " (it is empty)"))


def _check_header(path, ln, obj, kind):
    bad = "bad provenance header: "
    if not isinstance(obj, dict) or list(obj) != ["quadcheck"] or not isinstance(obj["quadcheck"], dict):
        raise InputError(path, ln, bad + 'must be {"quadcheck": {...}} alone')
    h = obj["quadcheck"]
    if not isinstance(h.get("kind"), str):
        raise InputError(path, ln, bad + '"kind" must be a string')
    for key in ("generator", "tool_version", "date"):
        if key in h and not isinstance(h[key], str):
            raise InputError(path, ln, bad + '"%s" must be a string' % key)
    seed = h.get("seed", _Number("0", True))
    if not (isinstance(seed, _Number) and seed.integer and not seed.text.startswith("-")
            and int(seed.text) < 2 ** 64):
        raise InputError(path, ln, bad + '"seed" must be an unsigned integer')
    if "params" in h and not isinstance(h["params"], dict):
        raise InputError(path, ln, bad + '"params" must be an object')
    if h["kind"] != kind:
        raise InputError(path, ln, "this is a file of %s, expected \"%s\"" % (_json_str(h["kind"]), kind))
    return {"kind": h["kind"], "generator": h.get("generator", ""), "seed": int(seed.text)}


# ---- Vectors ------------------------------------------------------------------

class Vector:
    __slots__ = ("id", "num_quads", "ray", "quads", "out_init", "line")

    def __init__(self, id, num_quads, ray, quads, out_init, line):
        self.id = id
        self.num_quads = num_quads   # int (int32)
        self.ray = ray               # 6 bit patterns
        self.quads = quads           # list of 10 bit patterns each
        self.out_init = out_init     # 8 bit patterns
        self.line = line


def _float_bits(path, ln, where, v):
    if isinstance(v, str):
        u = parse_bits(v)
        if u is None:
            raise InputError(path, ln, '%s: bad float string %s: need "0x" and exactly 8 hex digits'
                             % (where, _json_str(v)))
        return u
    if isinstance(v, _Number):
        u = decimal_to_bits(v.text, v.integer)
        if u is None:
            raise InputError(path, ln, "%s: number %s is beyond the float range" % (where, v.text))
        return u
    raise InputError(path, ln, '%s: expected a float (a number or "0x" + 8 hex digits), got %s'
                     % (where, _kind(v)))


def _float_list(path, ln, where, v, n):
    if not isinstance(v, list):
        raise InputError(path, ln, "%s must be an array of %d floats, got %s" % (where, n, _kind(v)))
    if len(v) != n:
        if where == '"out_init"' and len(v) > n:
            raise InputError(path, ln, "%s has more than %d values" % (where, n))
        raise InputError(path, ln, "%s has %d values, needs %d" % (where, len(v), n))
    return [_float_bits(path, ln, "%s[%d]" % (where, k), x) for k, x in enumerate(v)]


def read_vectors(path):
    """(header or None, [Vector]) of a vector file; raises InputError."""
    header = [None]
    out = []
    for ln, obj in _records(path, "vectors", header):
        for key in obj:
            if key not in ("id", "num_quads", "ray", "quads", "out_init"):
                raise InputError(path, ln, "unknown key %s" % _json_str(key))
        for key in ("id", "num_quads", "ray", "quads"):
            if key not in obj:
                raise InputError(path, ln, 'missing key "%s"' % key)
        n = obj["num_quads"]
        if not (isinstance(n, _Number) and n.integer and -2 ** 31 <= int(n.text) < 2 ** 31):
            raise InputError(path, ln, '"num_quads" must be an integer in the int32 range, got %s'
                             % (n.text if isinstance(n, _Number) else _kind(n)))
        n = int(n.text)
        ray = _float_list(path, ln, '"ray"', obj["ray"], RAY_WORDS)
        if not isinstance(obj["quads"], list):
            raise InputError(path, ln, '"quads" must be an array, got %s' % _kind(obj["quads"]))
        quads = [_float_list(path, ln, '"quads"[%d]' % q, c, COEFFS_PER_QUAD)
                 for q, c in enumerate(obj["quads"])]
        out_init = ([0] * OUT_WORDS if "out_init" not in obj
                    else _float_list(path, ln, '"out_init"', obj["out_init"], OUT_WORDS))
        entries = "%d %s" % (len(quads), "entry" if len(quads) == 1 else "entries")
        if n < 0 and quads:
            raise InputError(path, ln, 'num_quads is %d but "quads" has %s (a negative count needs an empty list)'
                             % (n, entries))
        if n >= 0 and n != len(quads):
            raise InputError(path, ln, 'num_quads is %d but "quads" has %s' % (n, entries))
        out.append(Vector(obj["id"], n, ray, quads, out_init, ln))
    return header[0], out


def status_for(num_quads):
    """The status the core model gives a well-formed vector (coefficients are
    never missing in a valid file)."""
    if num_quads > MAX_QUADS:
        return "num_quads_above_50"
    if num_quads < 0:
        return "num_quads_negative"
    return "ok"


def buffer_words(v):
    """The kernel's 514-word buffer for vector v (bit patterns), per the
    paper's Figure 4: out_init, ray, quadrics, every other word +0.
    Only for num_quads <= 50 (the buffer holds 50 quadrics)."""
    w = [0] * BUFFER_WORDS
    w[0:OUT_WORDS] = v.out_init
    w[RAY_ORIGIN:RAY_ORIGIN + RAY_WORDS] = v.ray
    for q, c in enumerate(v.quads):
        base = QUAD_BASE + q * COEFFS_PER_QUAD
        w[base:base + COEFFS_PER_QUAD] = c
    return w


# ---- Results ------------------------------------------------------------------

class Result:
    __slots__ = ("id", "words", "status", "backend", "profile", "line", "extra")

    def __init__(self, id, words, status, backend, profile, line=0, extra=()):
        self.id = id
        self.words = words
        self.status = status
        self.backend = backend
        self.profile = profile
        self.line = line
        self.extra = extra  # (key, int) pairs written after the decoded fields


def _result_of(path, ln, obj):
    if "quadcheck" in obj:
        raise InputError(path, ln, 'a provenance header ("quadcheck") is allowed only on line 1')
    i = obj.get("id")
    if not isinstance(i, str) or not i:
        raise InputError(path, ln, '"id" must be a non-empty string' if "id" in obj else 'missing key "id"')
    for key in ("id", "words", "status", "backend", "profile"):
        if key not in obj:
            raise InputError(path, ln, 'missing key "%s"' % key)
    words = obj["words"]
    if not isinstance(words, list) or len(words) != OUT_WORDS:
        raise InputError(path, ln, '"words" must be an array of %d bit-pattern strings' % OUT_WORDS)
    ws = []
    for k, x in enumerate(words):
        u = parse_bits(x)
        if u is None:
            raise InputError(path, ln, '"words"[%d]: need "0x" and exactly 8 hex digits, got %s'
                             % (k, x if isinstance(x, str) else _kind(x)))
        ws.append(u)
    if obj["status"] not in STATUSES:
        raise InputError(path, ln, '"status" must be one of %s' % ", ".join(STATUSES))
    if not isinstance(obj["backend"], str) or not obj["backend"]:
        raise InputError(path, ln, '"backend" must be a non-empty string')
    if not isinstance(obj["profile"], str):
        raise InputError(path, ln, '"profile" must be a string')
    return Result(obj["id"], ws, obj["status"], obj["backend"], obj["profile"], ln)


def read_results(path):
    """(header or None, [Result]); only id, words, status, backend, profile
    are read (and checked), as the format says."""
    header = [None]
    out = []
    for ln, obj in _records(path, "results", header):
        out.append(_result_of(path, ln, obj))
    return header[0], out


def result_line(r):
    """One result line as quadcheck writes it: id, words, status, backend,
    profile, then the decoded fields for people."""
    w = r.words
    hit = w[0] != MINUS_ONE
    parts = [
        '{"id":%s' % _json_str(r.id),
        ',"words":[%s]' % ",".join('"%s"' % format_bits(u) for u in w),
        ',"status":"%s"' % r.status,
        ',"backend":%s,"profile":%s' % (_json_str(r.backend), _json_str(r.profile)),
        ',"hit":%s,"t":%s' % ("true" if hit else "false", decimal_for_people(w[0])),
        ',"point":[%s]' % ",".join(decimal_for_people(u) for u in w[1:4]),
        ',"normal":[%s]' % ",".join(decimal_for_people(u) for u in w[4:7]),
    ]
    if not hit:
        index = "-1"
    else:
        x = w[7]
        v = None if ((x >> 23) & 0xFF) == 0xFF else bits_to_fraction(x)
        if v is not None and 0 <= v <= 1000000 and v.denominator == 1:
            index = str(int(v))
        else:
            index = "null"
    parts.append(',"index":%s' % index)
    parts.extend(',%s:%d' % (_json_str(k), v) for k, v in r.extra)
    parts.append("}")
    return "".join(parts)


def iso8601_now():
    t = time.time()
    sde = os.environ.get("SOURCE_DATE_EPOCH", "")
    if sde.isdigit():
        t = int(sde)
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t))


def header_line(generator, seed, params):
    """The provenance header of a result file (no newline)."""
    header = {"quadcheck": {"kind": "results", "generator": generator, "seed": seed,
                            "tool_version": "hw/pynq", "date": iso8601_now(), "params": params}}
    return json.dumps(header, separators=(",", ":"), ensure_ascii=False)


def parse_result_text(path, ln, text):
    """One result line (text) of file `path` at line `ln` -> Result; raises
    InputError. The checks of read_results, for a file read line by line."""
    try:
        obj = _loads(text)
    except (ValueError, _Syntax) as e:
        raise InputError(path, ln, "malformed JSON: %s" % e)
    if not isinstance(obj, dict):
        raise InputError(path, ln, "a record must be a JSON object, got %s" % _kind(obj))
    return _result_of(path, ln, obj)


class ResultWriter:
    """Writes PATH.tmp.<pid> and renames it to PATH on commit(); close()
    without commit() removes the temporary file, leaving PATH untouched."""

    def __init__(self, path, generator, seed, params):
        self.path = path
        self.tmp = "%s.tmp.%d" % (path, os.getpid())
        self.count = 0
        self._f = open(self.tmp, "w", encoding="utf-8", newline="\n")
        self._f.write(header_line(generator, seed, params) + "\n")

    def write(self, r):
        self._f.write(result_line(r) + "\n")
        self.count += 1

    def commit(self):
        self._f.close()
        os.replace(self.tmp, self.path)
        self._f = None

    def close(self):
        if self._f is not None:
            self._f.close()
            self._f = None
            try:
                os.remove(self.tmp)
            except OSError:
                pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
