// The C simulation test bench of `dma_master_test`.
//
//   tb_dma_master_test [--backend NAME] VECTORS.jsonl RESULTS.jsonl
//
// Reads a quadcheck vector file (docs/vector-format.md), fills the kernel's
// 514-word buffer for each vector exactly as the paper's Figure 4 lays it out
// (words 0-7 out_init, 8-13 the ray, 14 + 10 q + k coefficient k of quadric q,
// every other word +0), calls the kernel, and writes a quadcheck result file:
// the 8 output words as bit patterns, the status, the backend name and the
// decoded fields for people, in the form `quadcheck eval` writes.
//
// The same file is built three ways:
//  - by Vitis HLS csim (hw/vitis/csim.tcl), where the kernel is the listing's
//    own `dma_master_test`;
//  - on the host by CMake (hw/tb/CMakeLists.txt) against the two host builds
//    of the listing, with -DQC_TB_KERNEL=quadcheck_listing_lp64 or _int32.
//
// It must therefore be self-contained: the C++ standard library only, no
// quadcheck headers, no JSON library. The code keeps to C++14 (no
// std::optional, string_view, if-constexpr, structured bindings, <charconv>)
// because the compilers behind Vitis HLS csim are older than the host's; the
// host build compiles it with -std=c++14 to keep that true.
//
// Exit status: 0 when every vector was evaluated and the result file written;
// 2 on bad input or an I/O error, with one line `FILE:LINE: message` on stderr
// (LINE 0 when the file itself is the problem) and no result file: the output
// is written to RESULTS.tmp.<pid> and renamed only when complete.
//
// num_quads above 50 would make the listing index past `buff` and `t_finals`
// (undefined behaviour, stack corruption on the host): such a vector is not
// run; its result carries status num_quads_above_50 and words = out_init, as
// the core model reports it (core/include/quadcheck/core/kernel.hpp, Status).
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>  // getpid, for the temporary file's name only
#define QC_TB_HAVE_GETPID 1
#endif

#ifndef QC_TB_KERNEL
#define QC_TB_KERNEL dma_master_test  // the Vitis csim build: the listing's own name
#endif
#ifndef QC_TB_DEFAULT_BACKEND
#define QC_TB_DEFAULT_BACKEND "vitis-csim"
#endif
#define QC_TB_STR2(x) #x
#define QC_TB_STR(x) QC_TB_STR2(x)
#ifndef QC_TB_VERSION
#define QC_TB_VERSION "unknown"
#endif

// The kernel under test (hw/kernel/dma_master_test.cpp, the paper's listing).
void QC_TB_KERNEL(volatile float* arr, int num_quads);

namespace qctb {

// ---- The buffer layout ------------------------------------------------------
// Mirrors core/include/quadcheck/core/layout.hpp (not included: hw/ must not
// depend on the model). Source: the listing and the paper's "Numerical Value
// Representation" (Figure 4).
const int kMaxQuads = 50;        // MAX_QUAD
const int kCoeffsPerQuad = 10;   // a b c d e f g h i j
const int kOutWords = 8;         // words 0-7: t, point, normal, index
const int kRayOrigin = 8;        // words 8-10: px py pz
const int kRayWords = 6;         // words 8-13: px py pz dx dy dz
const int kQuadBase = 14;        // words 14 + 10 q + k
const int kBufferWords = kQuadBase + kMaxQuads * kCoeffsPerQuad;  // 514, the m_axi depth
const std::uint32_t kMinusOne = 0xBF800000u;  // -1.0f: word 0 on a miss

// ---- Errors -----------------------------------------------------------------

struct InputError {
  std::size_t line;
  std::string message;
  bool syntax;  // a JSON syntax error (for the truncated-last-line wording)
};

struct WriteError {};

// ---- A small strict JSON reader ---------------------------------------------
// RFC 8259 values; numbers keep their text (converted later, by strtof or as
// integers), strings are decoded (escapes, \u surrogate pairs) and must be
// valid UTF-8. Duplicate keys are an error. Nesting is limited.

struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = kNull;
  bool boolean = false;
  bool integer = false;  // number without fraction or exponent
  std::string text;      // number: its text; string: its value
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json> > members;
};

const char* kind_name(const Json& j) {
  switch (j.kind) {
    case Json::kNull: return "null";
    case Json::kBool: return j.boolean ? "true" : "false";
    case Json::kNumber: return "a number";
    case Json::kString: return "a string";
    case Json::kArray: return "an array";
    case Json::kObject: return "an object";
  }
  return "?";
}

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s), p_(0) {}

  // Parses the whole text as one value; false with error() set otherwise.
  bool parse(Json& out) {
    skip_ws();
    if (!value(out, 0)) return false;
    skip_ws();
    if (p_ != s_.size()) return fail("unexpected text after the value");
    return true;
  }
  const std::string& error() const { return err_; }

 private:
  static const int kMaxDepth = 16;

  bool fail(const std::string& what) {
    if (err_.empty()) err_ = "malformed JSON: column " + std::to_string(p_ + 1) + ": " + what;
    return false;
  }
  void skip_ws() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t' || s_[p_] == '\r' || s_[p_] == '\n')) ++p_;
  }
  bool at_end() const { return p_ >= s_.size(); }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.compare(p_, n, word) != 0) return fail("invalid literal");
    p_ += n;
    return true;
  }

  bool value(Json& out, int depth) {
    if (depth > kMaxDepth) return fail("nested too deeply");
    if (at_end()) return fail("unexpected end of input; expected a value");
    const char c = s_[p_];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      out.kind = Json::kString;
      return string(out.text);
    }
    if (c == 't') {
      out.kind = Json::kBool;
      out.boolean = true;
      return literal("true");
    }
    if (c == 'f') {
      out.kind = Json::kBool;
      out.boolean = false;
      return literal("false");
    }
    if (c == 'n') {
      out.kind = Json::kNull;
      return literal("null");
    }
    if (c == '-' || (c >= '0' && c <= '9')) return number(out);
    return fail(std::string("unexpected character '") + c + "'; expected a value");
  }

  bool object(Json& out, int depth) {
    out.kind = Json::kObject;
    ++p_;  // {
    skip_ws();
    if (!at_end() && s_[p_] == '}') {
      ++p_;
      return true;
    }
    std::set<std::string> keys;
    for (;;) {
      skip_ws();
      if (at_end() || s_[p_] != '"') return fail("expected a string as object key");
      std::string key;
      if (!string(key)) return false;
      if (!keys.insert(key).second) return fail("key \"" + key + "\" given twice");
      skip_ws();
      if (at_end() || s_[p_] != ':') return fail("expected ':' after an object key");
      ++p_;
      skip_ws();
      out.members.push_back(std::make_pair(key, Json()));
      if (!value(out.members.back().second, depth + 1)) return false;
      skip_ws();
      if (at_end()) return fail("unexpected end of input; expected ',' or '}'");
      if (s_[p_] == ',') {
        ++p_;
        continue;
      }
      if (s_[p_] == '}') {
        ++p_;
        return true;
      }
      return fail("expected ',' or '}'");
    }
  }

  bool array(Json& out, int depth) {
    out.kind = Json::kArray;
    ++p_;  // [
    skip_ws();
    if (!at_end() && s_[p_] == ']') {
      ++p_;
      return true;
    }
    for (;;) {
      skip_ws();
      out.items.push_back(Json());
      if (!value(out.items.back(), depth + 1)) return false;
      skip_ws();
      if (at_end()) return fail("unexpected end of input; expected ',' or ']'");
      if (s_[p_] == ',') {
        ++p_;
        continue;
      }
      if (s_[p_] == ']') {
        ++p_;
        return true;
      }
      return fail("expected ',' or ']'");
    }
  }

  static bool digit(char c) { return c >= '0' && c <= '9'; }

  bool number(Json& out) {
    const std::size_t start = p_;
    bool integer = true;
    if (s_[p_] == '-') ++p_;
    if (at_end() || !digit(s_[p_])) return fail("invalid number");
    if (s_[p_] == '0') {
      ++p_;
    } else {
      while (!at_end() && digit(s_[p_])) ++p_;
    }
    if (!at_end() && s_[p_] == '.') {
      integer = false;
      ++p_;
      if (at_end() || !digit(s_[p_])) return fail("invalid number: a digit must follow '.'");
      while (!at_end() && digit(s_[p_])) ++p_;
    }
    if (!at_end() && (s_[p_] == 'e' || s_[p_] == 'E')) {
      integer = false;
      ++p_;
      if (!at_end() && (s_[p_] == '+' || s_[p_] == '-')) ++p_;
      if (at_end() || !digit(s_[p_])) return fail("invalid number: a digit must follow the exponent");
      while (!at_end() && digit(s_[p_])) ++p_;
    }
    out.kind = Json::kNumber;
    out.integer = integer;
    out.text = s_.substr(start, p_ - start);
    return true;
  }

  static int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }

  bool hex4(unsigned& u) {
    if (p_ + 4 > s_.size()) return fail("incomplete \\u escape");
    u = 0;
    for (int k = 0; k < 4; ++k) {
      const int d = hex_value(s_[p_ + static_cast<std::size_t>(k)]);
      if (d < 0) return fail("bad \\u escape");
      u = (u << 4) | static_cast<unsigned>(d);
    }
    p_ += 4;
    return true;
  }

  static void put_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  // One UTF-8 sequence starting at p_ (the lead byte is >= 0x80), copied to out.
  bool utf8_sequence(std::string& out) {
    const unsigned char c = static_cast<unsigned char>(s_[p_]);
    int n = 0;
    unsigned cp = 0, min = 0;
    if (c >= 0xC2 && c <= 0xDF) { n = 1; cp = c & 0x1Fu; min = 0x80; }
    else if (c >= 0xE0 && c <= 0xEF) { n = 2; cp = c & 0x0Fu; min = 0x800; }
    else if (c >= 0xF0 && c <= 0xF4) { n = 3; cp = c & 0x07u; min = 0x10000; }
    else return fail("invalid UTF-8 in a string");
    if (p_ + static_cast<std::size_t>(n) >= s_.size()) return fail("invalid UTF-8 in a string");
    for (int k = 1; k <= n; ++k) {
      const unsigned char t = static_cast<unsigned char>(s_[p_ + static_cast<std::size_t>(k)]);
      if ((t & 0xC0u) != 0x80u) return fail("invalid UTF-8 in a string");
      cp = (cp << 6) | (t & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return fail("invalid UTF-8 in a string");
    out.append(s_, p_, static_cast<std::size_t>(n) + 1);
    p_ += static_cast<std::size_t>(n) + 1;
    return true;
  }

  bool string(std::string& out) {
    out.clear();
    ++p_;  // opening quote
    for (;;) {
      if (at_end()) return fail("unterminated string");
      const char c = s_[p_];
      const unsigned char u = static_cast<unsigned char>(c);
      if (c == '"') {
        ++p_;
        return true;
      }
      if (u < 0x20) return fail("control character in a string (escape it)");
      if (u >= 0x80) {
        if (!utf8_sequence(out)) return false;
        continue;
      }
      if (c != '\\') {
        out += c;
        ++p_;
        continue;
      }
      ++p_;
      if (at_end()) return fail("unterminated string");
      const char e = s_[p_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xDC00 && cp <= 0xDFFF) return fail("lone low surrogate in \\u escape");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            unsigned lo = 0;
            if (s_.compare(p_, 2, "\\u") != 0) return fail("high surrogate without a low one");
            p_ += 2;
            if (!hex4(lo)) return false;
            if (lo < 0xDC00 || lo > 0xDFFF) return fail("high surrogate without a low one");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          put_utf8(out, cp);
          break;
        }
        default: return fail(std::string("invalid escape '\\") + e + "'");
      }
    }
  }

  const std::string& s_;
  std::size_t p_;
  std::string err_;
};

// ---- Floats -----------------------------------------------------------------

std::uint32_t bits_of(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
float float_of(std::uint32_t u) {
  float f = 0;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// Exactly "0x" / "0X" and 8 hex digits of either case.
bool parse_bits(const std::string& s, std::uint32_t& u) {
  if (s.size() != 10 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) return false;
  u = 0;
  for (std::size_t k = 2; k < 10; ++k) {
    const char c = s[k];
    unsigned d;
    if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
    else return false;
    u = (u << 4) | d;
  }
  return true;
}

void hex8(std::uint32_t u, char out[11]) {
  static const char kDigits[] = "0123456789ABCDEF";
  out[0] = '0';
  out[1] = 'x';
  for (int k = 0; k < 8; ++k) out[2 + k] = kDigits[(u >> (28 - 4 * k)) & 0xFu];
  out[10] = '\0';
}

// A JSON string literal in the form the quadcheck writers use (printable
// ASCII as is; ", \ and control characters escaped; other UTF-8 as is).
std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (std::size_t k = 0; k < s.size(); ++k) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
  return out;
}

// The shortest decimal that reads back (strtof) as x, in the style of C++17
// std::to_chars(float) without a format: fixed or scientific, whichever is
// shorter, fixed on a tie. x is finite.
std::string shortest_decimal(float x) {
  const std::uint32_t xb = bits_of(x);
  const bool neg = (xb >> 31) != 0;
  const float ax = std::fabs(x);
  std::string digits;
  int exp10 = 0;
  if (ax == 0.0F) {
    digits = "0";
  } else {
    for (int prec = 1; prec <= 9 && digits.empty(); ++prec) {
      // The nearest prec-digit decimal, and its neighbours one unit in the
      // last digit away: beside a power of two the rounding interval is
      // lopsided and a neighbour can read back when the nearest does not.
      char buf[48];
      std::snprintf(buf, sizeof buf, "%.*e", prec - 1, static_cast<double>(ax));
      std::string m;  // mantissa digits
      const char* q = buf;
      for (; *q && *q != 'e'; ++q)
        if (*q != '.') m += *q;
      const int e = std::atoi(q + 1);
      const unsigned long long base = std::strtoull(m.c_str(), nullptr, 10);
      double best_err = -1.0;
      // printf's nearest first: on an exact tie (204559.375 to 8 digits) it
      // has rounded to even, as to_chars does; a neighbour replaces it only
      // when strictly closer.
      static const int kDeltas[3] = {0, -1, 1};
      for (int d = 0; d < 3; ++d) {
        const int delta = kDeltas[d];
        const unsigned long long cand = base + static_cast<unsigned long long>(static_cast<long long>(delta));
        std::string cd = std::to_string(cand);
        if (cd.size() != static_cast<std::size_t>(prec)) continue;  // left the prec-digit range
        char back[64];
        std::snprintf(back, sizeof back, "%se%d", cd.c_str(), e - (prec - 1));
        if (bits_of(std::strtof(back, nullptr)) != bits_of(ax)) continue;
        const double err = std::fabs(std::strtod(back, nullptr) - static_cast<double>(ax));
        if (best_err < 0 || err < best_err) {
          best_err = err;
          digits = cd;
          exp10 = e;
        }
      }
    }
    // Trailing zeros carry nothing (the value is digits * 10^(exp10 - n + 1)).
    while (digits.size() > 1 && digits[digits.size() - 1] == '0') digits.erase(digits.size() - 1);
  }
  const int n = static_cast<int>(digits.size());
  // Scientific: d[.ddd]e+XX (at least two exponent digits).
  std::string sci = digits.substr(0, 1);
  if (n > 1) sci += "." + digits.substr(1);
  {
    char eb[16];
    std::snprintf(eb, sizeof eb, "e%c%02d", exp10 < 0 ? '-' : '+', exp10 < 0 ? -exp10 : exp10);
    sci += eb;
  }
  // Fixed.
  std::string fix;
  if (exp10 >= n - 1) {
    // A whole number: printf's "%.0f" style, the exact integer value (as
    // libstdc++'s to_chars prints it: 3145750016, not 3145750000); as many
    // characters as the digits padded with zeros.
    char ib[64];
    std::snprintf(ib, sizeof ib, "%.0f", static_cast<double>(ax));
    fix = ib;
  } else if (exp10 >= 0) {
    fix = digits.substr(0, static_cast<std::size_t>(exp10 + 1)) + "." + digits.substr(static_cast<std::size_t>(exp10 + 1));
  } else {
    fix = "0." + std::string(static_cast<std::size_t>(-exp10 - 1), '0') + digits;
  }
  const std::string& pick = fix.size() <= sci.size() ? fix : sci;
  return (neg ? "-" : "") + pick;
}

std::string decimal_json(std::uint32_t u) {
  const float x = float_of(u);
  if (std::isnan(x)) return "\"nan\"";
  if (std::isinf(x)) return x > 0 ? "\"inf\"" : "\"-inf\"";
  return shortest_decimal(x);
}

// ---- Vectors ------------------------------------------------------------------

struct Vector {
  std::string id;
  std::int32_t num_quads = 0;
  std::uint32_t ray[kRayWords] = {0, 0, 0, 0, 0, 0};
  std::vector<std::uint32_t> coeffs;  // 10 per quadric
  std::uint32_t out_init[kOutWords] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// A JSON value as one binary32 (bit pattern string or number, rounded to
// nearest by strtof). `where` names it for the message.
void read_float(const Json& j, const std::string& where, std::size_t line, std::uint32_t& out) {
  if (j.kind == Json::kString) {
    if (!parse_bits(j.text, out))
      throw InputError{line, where + ": bad float string " + json_quote(j.text) +
                                 ": need \"0x\" and exactly 8 hex digits", false};
    return;
  }
  if (j.kind == Json::kNumber) {
    const float f = std::strtof(j.text.c_str(), nullptr);
    if (std::isinf(f))  // strtof returns +-HUGE_VALF (inf) when the value rounds beyond the range
      throw InputError{line, where + ": number " + j.text + " is beyond the float range", false};
    // A JSON integer -0 is the integer zero: +0 (docs/vector-format.md).
    out = (j.integer && f == 0.0F) ? 0u : bits_of(f);
    return;
  }
  throw InputError{line, where + ": expected a float (a number or \"0x\" + 8 hex digits), got " + kind_name(j), false};
}

void read_floats(const Json& j, const std::string& where, std::size_t line, std::uint32_t* out, std::size_t n) {
  if (j.kind != Json::kArray)
    throw InputError{line, where + " must be an array of " + std::to_string(n) + " floats, got " + kind_name(j), false};
  if (j.items.size() != n) {
    if (j.items.size() > n && where == "\"out_init\"")
      throw InputError{line, where + " has more than " + std::to_string(n) + " values", false};
    throw InputError{line, where + " has " + std::to_string(j.items.size()) + " values, needs " + std::to_string(n), false};
  }
  for (std::size_t k = 0; k < n; ++k) read_float(j.items[k], where + "[" + std::to_string(k) + "]", line, out[k]);
}

bool read_int32(const Json& j, std::int32_t& out) {
  if (j.kind != Json::kNumber || !j.integer) return false;
  errno = 0;
  const long long v = std::strtoll(j.text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < INT32_MIN || v > INT32_MAX) return false;
  out = static_cast<std::int32_t>(v);
  return true;
}

std::string entries(std::size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

void read_vector(const Json& j, std::size_t line, Vector& v) {
  if (j.kind != Json::kObject) throw InputError{line, std::string("a vector must be a JSON object, got ") + kind_name(j), false};
  v = Vector();
  bool has_id = false, has_n = false, has_ray = false, has_quads = false;
  const Json* quads = nullptr;
  for (std::size_t m = 0; m < j.members.size(); ++m) {
    const std::string& key = j.members[m].first;
    const Json& val = j.members[m].second;
    if (key == "id") {
      if (val.kind != Json::kString || val.text.empty())
        throw InputError{line, "\"id\" must be a non-empty string", false};
      v.id = val.text;
      has_id = true;
    } else if (key == "num_quads") {
      if (!read_int32(val, v.num_quads))
        throw InputError{line, "\"num_quads\" must be an integer in the int32 range, got " +
                                   (val.kind == Json::kNumber ? val.text : std::string(kind_name(val))), false};
      has_n = true;
    } else if (key == "ray") {
      read_floats(val, "\"ray\"", line, v.ray, kRayWords);
      has_ray = true;
    } else if (key == "quads") {
      if (val.kind != Json::kArray) throw InputError{line, std::string("\"quads\" must be an array, got ") + kind_name(val), false};
      quads = &val;
      has_quads = true;
    } else if (key == "out_init") {
      read_floats(val, "\"out_init\"", line, v.out_init, kOutWords);
    } else if (key == "quadcheck") {
      throw InputError{line, "a provenance header (\"quadcheck\") is allowed only on line 1", false};
    } else {
      throw InputError{line, "unknown key " + json_quote(key), false};
    }
  }
  if (!has_id) throw InputError{line, "missing key \"id\"", false};
  if (!has_n) throw InputError{line, "missing key \"num_quads\"", false};
  if (!has_ray) throw InputError{line, "missing key \"ray\"", false};
  if (!has_quads) throw InputError{line, "missing key \"quads\"", false};
  const std::size_t nq = quads->items.size();
  v.coeffs.assign(nq * static_cast<std::size_t>(kCoeffsPerQuad), 0u);
  for (std::size_t q = 0; q < nq; ++q)
    read_floats(quads->items[q], "\"quads\"[" + std::to_string(q) + "]", line,
                &v.coeffs[q * static_cast<std::size_t>(kCoeffsPerQuad)], static_cast<std::size_t>(kCoeffsPerQuad));
  if (v.num_quads < 0) {
    if (nq != 0)
      throw InputError{line, "num_quads is " + std::to_string(v.num_quads) + " but \"quads\" has " + entries(nq) +
                                 " (a negative count needs an empty list)", false};
  } else if (static_cast<std::size_t>(v.num_quads) != nq) {
    throw InputError{line, "num_quads is " + std::to_string(v.num_quads) + " but \"quads\" has " + entries(nq), false};
  }
}

struct Header {
  bool present = false;
  unsigned long long seed = 0;
  std::string generator;
};

void read_header(const Json& j, std::size_t line, Header& h) {
  const std::string bad = "bad provenance header: ";
  if (j.kind != Json::kObject || j.members.size() != 1 || j.members[0].first != "quadcheck" ||
      j.members[0].second.kind != Json::kObject)
    throw InputError{line, bad + "must be {\"quadcheck\": {...}} alone", false};
  const Json& o = j.members[0].second;
  bool has_kind = false;
  for (std::size_t m = 0; m < o.members.size(); ++m) {
    const std::string& key = o.members[m].first;
    const Json& val = o.members[m].second;
    if (key == "kind") {
      if (val.kind != Json::kString) throw InputError{line, bad + "\"kind\" must be a string", false};
      if (val.text != "vectors")
        throw InputError{line, "this is a file of " + json_quote(val.text) + ", expected \"vectors\"", false};
      has_kind = true;
    } else if (key == "generator" || key == "tool_version" || key == "date") {
      if (val.kind != Json::kString) throw InputError{line, bad + "\"" + key + "\" must be a string", false};
      if (key == "generator") h.generator = val.text;
    } else if (key == "seed") {
      bool ok = val.kind == Json::kNumber && val.integer && val.text[0] != '-';
      if (ok) {
        errno = 0;
        h.seed = std::strtoull(val.text.c_str(), nullptr, 10);
        ok = errno != ERANGE;
      }
      if (!ok) throw InputError{line, bad + "\"seed\" must be an unsigned integer", false};
    } else if (key == "params") {
      if (val.kind != Json::kObject) throw InputError{line, bad + "\"params\" must be an object", false};
    }
    // other keys: ignored, as by the quadcheck reader
  }
  if (!has_kind) throw InputError{line, bad + "\"kind\" must be a string", false};
  h.present = true;
}

bool blank(const std::string& s) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k] != ' ' && s[k] != '\t' && s[k] != '\r') return false;
  return true;
}

bool looks_like_header(const std::string& s) {
  std::size_t p = 0;
  while (p < s.size() && (s[p] == ' ' || s[p] == '\t')) ++p;
  if (p >= s.size() || s[p] != '{') return false;
  ++p;
  while (p < s.size() && (s[p] == ' ' || s[p] == '\t')) ++p;
  return s.compare(p, 11, "\"quadcheck\"") == 0;
}

// Line reader: one line at a time, CR of CRLF removed; knows whether the last
// line had a newline.
class Lines {
 public:
  explicit Lines(std::FILE* f) : f_(f), line_(0), unterminated_(false) {}
  bool next(std::string& out) {
    out.clear();
    int c;
    bool any = false;
    while ((c = std::fgetc(f_)) != EOF) {
      any = true;
      if (c == '\n') break;
      out += static_cast<char>(c);
    }
    if (!any) return false;
    unterminated_ = c == EOF;
    ++line_;
    if (!out.empty() && out[out.size() - 1] == '\r') out.erase(out.size() - 1);
    return true;
  }
  std::size_t line() const { return line_; }
  bool unterminated() const { return unterminated_; }
  bool error() const { return std::ferror(f_) != 0; }

 private:
  std::FILE* f_;
  std::size_t line_;
  bool unterminated_;
};

// ---- Running one vector ---------------------------------------------------------

const char* status_for(const Vector& v) {
  if (v.num_quads > kMaxQuads) return "num_quads_above_50";
  if (v.num_quads < 0) return "num_quads_negative";
  return "ok";
}

void run_kernel(const Vector& v, std::uint32_t out[kOutWords]) {
  if (v.num_quads > kMaxQuads) {  // not run: see the file comment
    std::memcpy(out, v.out_init, sizeof v.out_init);
    return;
  }
  // The whole buffer the kernel's memcpy reads; unused words are +0. Words
  // are stored as bit patterns (memcpy), so NaN payloads and signalling NaNs
  // reach the kernel unchanged.
  float buf[kBufferWords];
  std::memset(buf, 0, sizeof buf);
  std::memcpy(&buf[0], v.out_init, sizeof v.out_init);
  std::memcpy(&buf[kRayOrigin], v.ray, sizeof v.ray);
  if (!v.coeffs.empty()) std::memcpy(&buf[kQuadBase], v.coeffs.data(), v.coeffs.size() * sizeof(std::uint32_t));
  QC_TB_KERNEL(buf, v.num_quads);
  std::memcpy(out, buf, kOutWords * sizeof(float));
}

std::string result_line(const Vector& v, const std::uint32_t w[kOutWords], const std::string& backend) {
  std::string s = "{\"id\":" + json_quote(v.id) + ",\"words\":[";
  for (int k = 0; k < kOutWords; ++k) {
    char h[11];
    hex8(w[k], h);
    if (k) s += ',';
    s += '"';
    s += h;
    s += '"';
  }
  s += "],\"status\":\"";
  s += status_for(v);
  s += "\",\"backend\":" + json_quote(backend) + ",\"profile\":\"\"";
  // Decoded fields for people (quadcheck's rule: a hit is word 0 not -1.0f).
  const bool hit = w[0] != kMinusOne;
  s += hit ? ",\"hit\":true,\"t\":" : ",\"hit\":false,\"t\":";
  s += decimal_json(w[0]);
  s += ",\"point\":[" + decimal_json(w[1]) + "," + decimal_json(w[2]) + "," + decimal_json(w[3]) + "]";
  s += ",\"normal\":[" + decimal_json(w[4]) + "," + decimal_json(w[5]) + "," + decimal_json(w[6]) + "]";
  s += ",\"index\":";
  if (!hit) {
    s += "-1";
  } else {
    const float x = float_of(w[7]);
    if (x >= 0.0F && x <= 1.0e6F && std::floor(x) == x) s += std::to_string(static_cast<long long>(x));
    else s += "null";
  }
  s += '}';
  return s;
}

std::string iso8601_now() {
  std::time_t t = std::time(nullptr);
  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  if (sde && *sde) {
    bool digits = true;
    for (const char* q = sde; *q; ++q) digits = digits && *q >= '0' && *q <= '9';
    if (digits) t = static_cast<std::time_t>(std::strtoll(sde, nullptr, 10));
  }
  char buf[32] = "1970-01-01T00:00:00Z";
  if (const std::tm* tm = std::gmtime(&t)) std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", tm);
  return buf;
}

// ---- The output file ------------------------------------------------------------

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path) : path_(path), f_(nullptr), done_(false) {
#ifdef QC_TB_HAVE_GETPID
    tmp_ = path + ".tmp." + std::to_string(static_cast<long long>(getpid()));
#else
    tmp_ = path + ".tmp";
#endif
  }
  ~AtomicFile() {
    if (f_) std::fclose(f_);
    if (!done_ && opened_) std::remove(tmp_.c_str());
  }
  // Returns an error message, empty on success.
  std::string open() {
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) return tmp_ + ":0: cannot write: " + std::strerror(errno);
    opened_ = true;
    return "";
  }
  bool write_line(const std::string& s) {
    return std::fwrite(s.data(), 1, s.size(), f_) == s.size() && std::fputc('\n', f_) != EOF;
  }
  std::string commit() {
    const bool bad = std::ferror(f_) != 0;
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (bad || rc != 0) return tmp_ + ":0: write error: " + std::strerror(errno);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      // Windows refuses to rename over an existing file.
      std::remove(path_.c_str());
      if (std::rename(tmp_.c_str(), path_.c_str()) != 0) return path_ + ":0: cannot rename into place: " + std::strerror(errno);
    }
    done_ = true;
    return "";
  }

 private:
  std::string path_, tmp_;
  std::FILE* f_;
  bool done_;
  bool opened_ = false;
};

// ---- main -----------------------------------------------------------------------

int usage(const char* msg) {
  std::fprintf(stderr,
               "tb_dma_master_test: %s\n"
               "usage: tb_dma_master_test [--backend NAME] VECTORS.jsonl RESULTS.jsonl\n"
               "  backend name: --backend, else $QUADCHECK_BACKEND, else \"%s\"\n",
               msg, QC_TB_DEFAULT_BACKEND);
  return 2;
}

int run(int argc, char** argv) {
  std::string backend = QC_TB_DEFAULT_BACKEND;
  if (const char* env = std::getenv("QUADCHECK_BACKEND"))
    if (*env) backend = env;
  std::vector<std::string> pos;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--backend") {
      if (k + 1 >= argc || !*argv[k + 1]) return usage("--backend needs a non-empty name");
      backend = argv[++k];
    } else if (a == "-h" || a == "--help") {
      usage("evaluates a quadcheck vector file on dma_master_test and writes a result file");
      return 0;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) return usage("need a vector file and a result file");
  const std::string& in_path = pos[0];
  const std::string& out_path = pos[1];

  std::FILE* in = std::fopen(in_path.c_str(), "rb");
  if (!in) {
    std::fprintf(stderr, "%s:0: cannot open: %s\n", in_path.c_str(), std::strerror(errno));
    return 2;
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{in};

  // Streams: one line in memory at a time (plus the ids seen). The header of
  // the result file is written before the first vector, so it cannot quote
  // the input's seed until line 1 has been read: line 1 is read first.
  AtomicFile out(out_path);
  std::map<std::string, std::size_t> ids;
  std::size_t count = 0, hits = 0;
  Lines reader(in);
  std::string text;
  try {
    Header header;
    bool have = reader.next(text);
    bool pending = have;  // `text` holds line 1, not yet processed as a vector
    if (have && looks_like_header(text)) {
      Json j;
      Parser parser(text);
      if (!parser.parse(j)) throw InputError{reader.line(), parser.error(), true};
      read_header(j, reader.line(), header);
      pending = false;
    }
    const std::string err = out.open();
    if (!err.empty()) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    std::string prov = "{\"quadcheck\":{\"kind\":\"results\",\"generator\":\"tb_dma_master_test\",\"seed\":" +
                       std::to_string(header.seed) + ",\"tool_version\":" + json_quote(QC_TB_VERSION) +
                       ",\"date\":" + json_quote(iso8601_now()) + ",\"params\":{\"input\":" + json_quote(in_path) +
                       ",\"backend\":" + json_quote(backend) + ",\"profile\":\"\",\"kernel\":\"" +
                       QC_TB_STR(QC_TB_KERNEL) + "\"";
    if (header.present) prov += ",\"input_generator\":" + json_quote(header.generator);
    prov += "}}}";
    if (!out.write_line(prov)) throw WriteError();
    while (pending || reader.next(text)) {
      pending = false;
      const std::size_t ln = reader.line();
      if (blank(text)) continue;
      Json j;
      Parser parser(text);
      if (!parser.parse(j)) throw InputError{ln, parser.error(), true};
      Vector v;
      read_vector(j, ln, v);
      const std::pair<std::map<std::string, std::size_t>::iterator, bool> ins = ids.insert(std::make_pair(v.id, ln));
      if (!ins.second)
        throw InputError{ln, "duplicate id " + json_quote(v.id) + " (first on line " + std::to_string(ins.first->second) + ")", false};
      std::uint32_t w[kOutWords];
      run_kernel(v, w);
      if (w[0] != kMinusOne) ++hits;
      ++count;
      if (!out.write_line(result_line(v, w, backend))) throw WriteError();
    }
    if (reader.error()) throw InputError{reader.line() + 1, "read error", false};
    if (count == 0)
      throw InputError{reader.line() == 0 ? 1 : reader.line(),
                       reader.line() == 0 ? "no vectors in file (it is empty)" : "no vectors in file", false};
  } catch (const WriteError&) {
    std::fprintf(stderr, "%s:0: write error: %s\n", out_path.c_str(), std::strerror(errno));
    return 2;  // `out` removes its temporary file
  } catch (const InputError& e) {
    const std::string msg = (e.syntax && reader.unterminated() && e.line == reader.line())
                                ? "truncated last line (no newline at end of file): " + e.message
                                : e.message;
    std::fprintf(stderr, "%s:%zu: %s\n", in_path.c_str(), e.line, msg.c_str());
    return 2;  // `out` removes its temporary file
  }
  const std::string err = out.commit();
  if (!err.empty()) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  std::printf("tb_dma_master_test: %zu vectors (%zu hits) on %s -> %s\n", count, hits, backend.c_str(),
              out_path.c_str());
  return 0;
}

}  // namespace qctb

int main(int argc, char** argv) { return qctb::run(argc, argv); }
