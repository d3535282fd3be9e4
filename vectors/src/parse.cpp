// quadcheck vectors: parsing vector, result and header lines.
//
// Vector lines go through nlohmann's SAX interface straight into the Vector
// (no DOM, buffers reused): they are the big ones. Result lines and header
// lines go through SAX handlers too, which answer as a DOM of the line would
// (a DOM per line was most of their cost); only a header's "params" object
// is built as a DOM, for its canonical text.
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "parse_impl.hpp"

namespace quadcheck::vectors::detail {
namespace {

using json = nlohmann::json;

std::string strip_json_prefix(const std::string& what) {
  // "[json.exception.parse_error.101] parse error at line 1, column 7: ..."
  std::string s = what;
  if (const auto p = s.find("] "); s.rfind("[json.exception.", 0) == 0 && p != std::string::npos)
    s.erase(0, p + 2);
  if (s.rfind("parse error at line 1, ", 0) == 0) s.erase(0, 23);
  return s;
}

LineError syntax_error(const std::string& what) {
  return {true, "malformed JSON: " + strip_json_prefix(what)};
}

// Decimal text of a JSON number to the nearest binary32. nullopt when the
// value is beyond the float range (rounds to infinity).
std::optional<float> decimal_to_float(const std::string& s, double approx) {
  float f = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), f);
  if (r.ec == std::errc{} && r.ptr == s.data() + s.size()) return f;
  if (r.ec == std::errc::result_out_of_range && std::fabs(approx) < 1.0) {
    // Underflow: the nearest float is a zero of the number's sign.
    return (!s.empty() && s[0] == '-') ? -0.0F : 0.0F;
  }
  return std::nullopt;
}

constexpr const char* kFloatWhat = "a float (a number or \"0x\" + 8 hex digits)";

// ---- The vector SAX handler -------------------------------------------------

enum class Field : std::uint8_t { kNone, kId, kNumQuads, kRay, kQuads, kOutInit };

constexpr const char* field_name(Field f) {
  switch (f) {
    case Field::kId: return "id";
    case Field::kNumQuads: return "num_quads";
    case Field::kRay: return "ray";
    case Field::kQuads: return "quads";
    case Field::kOutInit: return "out_init";
    case Field::kNone: break;
  }
  return "";
}

// The types nlohmann's sax_parse asks a handler for.
struct SaxTypes {
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;
};

class VectorSax : public SaxTypes {
 public:

  explicit VectorSax(Vector& v) : v_(v) {
    v_.id.clear();
    v_.num_quads = 0;
    v_.quads.clear();
    v_.out_init.fill(0.0F);
  }

  bool null() { return scalar("null"); }
  bool boolean(bool b) { return scalar(b ? "true" : "false"); }
  bool number_integer(number_integer_t x) {
    if (depth_ == 1 && field_ == Field::kNumQuads) return set_count(x);
    if (depth_ >= 2 && float_context()) return put(static_cast<float>(x));
    return scalar("a number");
  }
  bool number_unsigned(number_unsigned_t x) {
    if (depth_ == 1 && field_ == Field::kNumQuads) {
      if (x > static_cast<number_unsigned_t>(std::numeric_limits<std::int32_t>::max()))
        return fail("\"num_quads\" must be an integer in the int32 range");
      return set_count(static_cast<number_integer_t>(x));
    }
    if (depth_ >= 2 && float_context()) return put(static_cast<float>(x));
    return scalar("a number");
  }
  bool number_float(number_float_t x, const string_t& s) {
    if (depth_ >= 2 && float_context()) {
      const auto f = decimal_to_float(s, x);
      if (!f) return fail(where() + ": number " + s + " is beyond the float range");
      return put(*f);
    }
    if (depth_ == 1 && field_ == Field::kNumQuads)
      return fail("\"num_quads\" must be an integer in the int32 range, got " + s);
    return scalar("a number");
  }
  bool string(string_t& s) {
    if (depth_ == 1 && field_ == Field::kId) {
      if (s.empty()) return fail("\"id\" must be a non-empty string");
      v_.id = std::move(s);
      return true;
    }
    if (depth_ >= 2 && float_context()) {
      const auto u = parse_bits(s);
      if (!u)
        return fail(where() + ": bad float string " + json_quoted(s) +
                    ": need \"0x\" and exactly 8 hex digits");
      return put(core::from_bits(*u));
    }
    return scalar("a string");
  }
  bool binary(binary_t&) { return scalar("binary"); }

  bool start_object(std::size_t) {
    if (depth_ == 0) {
      depth_ = 1;
      return true;
    }
    return scalar("an object");
  }
  bool key(string_t& k) {
    Field f = Field::kNone;
    if (k == "id") f = Field::kId;
    else if (k == "num_quads") f = Field::kNumQuads;
    else if (k == "ray") f = Field::kRay;
    else if (k == "quads") f = Field::kQuads;
    else if (k == "out_init") f = Field::kOutInit;
    else if (k == "quadcheck") return fail("a provenance header (\"quadcheck\") is allowed only on line 1");
    else return fail("unknown key " + json_quoted(k));
    const unsigned bit = 1u << static_cast<unsigned>(f);
    if (seen_ & bit) return fail("key " + json_quoted(k) + " given twice");
    seen_ |= bit;
    field_ = f;
    return true;
  }
  bool end_object() {
    depth_ = 0;
    return true;
  }
  bool start_array(std::size_t) {
    if (depth_ == 1) {
      switch (field_) {
        case Field::kRay: begin(ray_.data(), 6); break;
        case Field::kOutInit: begin(v_.out_init.data(), 8); break;
        case Field::kQuads: break;
        default: return scalar("an array");
      }
      depth_ = 2;
      return true;
    }
    if (depth_ == 2 && field_ == Field::kQuads) {
      v_.quads.emplace_back();
      begin(v_.quads.back().data(), 10);
      depth_ = 3;
      return true;
    }
    return scalar("an array");
  }
  bool end_array() {
    if (depth_ == 3 || field_ != Field::kQuads) {
      if (idx_ != want_) return fail(container() + " has " + std::to_string(idx_) + " values, needs " +
                                     std::to_string(want_));
    }
    --depth_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) {
    if (ex.id == 406 && depth_ >= 2 && float_context()) {
      // nlohmann: a number beyond the double range.
      error_ = {false, where() + ": number is beyond the float range (" + strip_json_prefix(ex.what()) + ")"};
    } else {
      error_ = syntax_error(ex.what());
    }
    return false;
  }

  // After a successful parse: the cross-field checks.
  bool finish() {
    for (Field f : {Field::kId, Field::kNumQuads, Field::kRay, Field::kQuads})
      if (!(seen_ & (1u << static_cast<unsigned>(f))))
        return fail(std::string("missing key \"") + field_name(f) + "\"");
    for (std::size_t k = 0; k < 3; ++k) {
      v_.ray.origin[k] = ray_[k];
      v_.ray.direction[k] = ray_[3 + k];
    }
    const std::size_t n = v_.quads.size();
    if (v_.num_quads < 0) {
      if (n != 0)
        return fail("num_quads is " + std::to_string(v_.num_quads) + " but \"quads\" has " + entries(n) +
                    " (a negative count needs an empty list)");
    } else if (static_cast<std::size_t>(v_.num_quads) != n) {
      return fail("num_quads is " + std::to_string(v_.num_quads) + " but \"quads\" has " + entries(n));
    }
    return true;
  }

  const std::optional<LineError>& error() const { return error_; }

 private:
  static std::string entries(std::size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

  bool float_context() const {
    return field_ == Field::kRay || field_ == Field::kOutInit ||
           (field_ == Field::kQuads && depth_ == 3);
  }
  void begin(float* target, std::size_t want) {
    target_ = target;
    want_ = want;
    idx_ = 0;
  }
  bool put(float f) {
    if (idx_ >= want_)
      return fail(container() + " has more than " + std::to_string(want_) + " values");
    target_[idx_++] = f;
    return true;
  }
  bool set_count(number_integer_t x) {
    if (x < std::numeric_limits<std::int32_t>::min() || x > std::numeric_limits<std::int32_t>::max())
      return fail("\"num_quads\" must be an integer in the int32 range");
    v_.num_quads = static_cast<std::int32_t>(x);
    return true;
  }
  std::string container() const {
    std::string s = std::string("\"") + field_name(field_) + "\"";
    if (field_ == Field::kQuads) s += "[" + std::to_string(v_.quads.size() - 1) + "]";
    return s;
  }
  std::string where() const { return container() + "[" + std::to_string(idx_) + "]"; }
  // A value of the wrong type where one was expected.
  bool scalar(const char* got) {
    if (depth_ == 0) return fail("a vector line must be a JSON object");
    if (depth_ == 1) {
      switch (field_) {
        case Field::kId: return fail(std::string("\"id\" must be a non-empty string, got ") + got);
        case Field::kNumQuads:
          return fail(std::string("\"num_quads\" must be an integer, got ") + got);
        case Field::kRay: return fail(std::string("\"ray\" must be an array of 6 floats, got ") + got);
        case Field::kQuads:
          return fail(std::string("\"quads\" must be an array of arrays of 10 floats, got ") + got);
        case Field::kOutInit:
          return fail(std::string("\"out_init\" must be an array of 8 floats, got ") + got);
        case Field::kNone: break;
      }
      return fail(std::string("unexpected ") + got);
    }
    if (depth_ == 2 && field_ == Field::kQuads)
      return fail("\"quads\"[" + std::to_string(v_.quads.size()) + "] must be an array of 10 floats, got " + got);
    return fail(where() + ": expected " + kFloatWhat + ", got " + got);
  }
  bool fail(std::string message) {
    error_ = LineError{false, std::move(message)};
    return false;
  }

  Vector& v_;
  std::array<float, 6> ray_{};
  int depth_ = 0;
  Field field_ = Field::kNone;
  unsigned seen_ = 0;
  float* target_ = nullptr;
  std::size_t want_ = 0;
  std::size_t idx_ = 0;
  std::optional<LineError> error_;
};

// ---- The fast path ------------------------------------------------------------
//
// Lines exactly as append_vector_line writes them (no whitespace, keys in
// order, floats as bit strings, a plain id) are scanned directly, several
// times faster than the general parser. Anything else, including every line
// with a problem, returns false and goes through the SAX parser, which
// accepts the same lines with the same meaning and words the errors.
class FastScan {
 public:
  explicit FastScan(std::string_view s) : p_(s.data()), end_(s.data() + s.size()) {}

  bool vector(Vector& v) {
    if (!lit("{\"id\":\"")) return false;
    const char* id = p_;
    while (p_ < end_ && *p_ != '"') {
      const auto u = static_cast<unsigned char>(*p_);
      if (u < 0x20 || u > 0x7E || *p_ == '\\') return false;
      ++p_;
    }
    if (p_ == id || p_ == end_) return false;
    v.id.assign(id, p_);
    ++p_;
    std::int64_t n = 0;
    if (!lit(",\"num_quads\":") || !integer(n)) return false;
    v.num_quads = static_cast<std::int32_t>(n);
    float ray[6];
    if (!lit(",\"ray\":") || !floats(ray, 6)) return false;
    for (std::size_t k = 0; k < 3; ++k) {
      v.ray.origin[k] = ray[k];
      v.ray.direction[k] = ray[3 + k];
    }
    if (!lit(",\"quads\":[")) return false;
    v.quads.clear();
    if (!lit("]")) {
      for (;;) {
        v.quads.emplace_back();
        if (!floats(v.quads.back().data(), 10)) return false;
        if (lit("]")) break;
        if (!lit(",")) return false;
      }
    }
    if (!lit(",\"out_init\":") || !floats(v.out_init.data(), 8) || !lit("}") || p_ != end_) return false;
    const std::size_t q = v.quads.size();
    return v.num_quads < 0 ? q == 0 : static_cast<std::size_t>(v.num_quads) == q;
  }

 private:
  bool lit(std::string_view l) {
    if (static_cast<std::size_t>(end_ - p_) < l.size() || std::string_view(p_, l.size()) != l) return false;
    p_ += l.size();
    return true;
  }
  // A JSON integer in the int32 range: -?(0|[1-9][0-9]*).
  bool integer(std::int64_t& out) {
    const bool neg = lit("-");
    if (p_ == end_ || *p_ < '0' || *p_ > '9') return false;
    if (*p_ == '0' && p_ + 1 < end_ && p_[1] >= '0' && p_[1] <= '9') return false;
    std::int64_t x = 0;
    int digits = 0;
    while (p_ < end_ && *p_ >= '0' && *p_ <= '9') {
      if (++digits > 10) return false;
      x = x * 10 + (*p_++ - '0');
    }
    if (neg) x = -x;
    if (x < std::numeric_limits<std::int32_t>::min() || x > std::numeric_limits<std::int32_t>::max()) return false;
    out = x;
    return true;
  }
  // [H,H,...] with exactly n bit strings.
  bool floats(float* out, std::size_t n) {
    if (!lit("[")) return false;
    for (std::size_t k = 0; k < n; ++k) {
      if (k && !lit(",")) return false;
      if (end_ - p_ < static_cast<std::ptrdiff_t>(kBitsTextSize + 2) || *p_ != '"' || p_[kBitsTextSize + 1] != '"')
        return false;
      const auto u = parse_bits(std::string_view(p_ + 1, kBitsTextSize));
      if (!u) return false;
      out[k] = core::from_bits(*u);
      p_ += kBitsTextSize + 2;
    }
    return lit("]");
  }

  const char* p_;
  const char* end_;
};

LineError semantic(std::string m) { return {false, std::move(m)}; }

std::optional<core::Status> status_from_name(std::string_view s) {
  for (auto st : {core::Status::kOk, core::Status::kCountNegative, core::Status::kCountTooLarge,
                  core::Status::kCoeffsMissing, core::Status::kBoardTimeout, core::Status::kBoardNotIdle})
    if (s == core::status_name(st)) return st;
  return std::nullopt;
}


// A SAX handler's parse error, kept (not thrown) for syntax_error().
class KeepsParseError : public SaxTypes {
 public:
  template <typename Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& ex) {
    what_ = ex.what();
    return false;
  }
  const std::string& what() const { return what_; }

 private:
  std::string what_;
};

// Parses `text` with a Sax that never stops the parse itself: malformed JSON
// anywhere is the error; else Sax::finish(out) gives the line's checks.
template <typename Sax, typename Out>
std::optional<LineError> parse_with(std::string_view text, Out& out) {
  Sax sax;
  try {
    if (!json::sax_parse(text.begin(), text.end(), &sax, json::input_format_t::json, true))
      return syntax_error(sax.what());
  } catch (const json::exception& e) {
    return syntax_error(e.what());
  }
  return sax.finish(out);
}

// ---- The result SAX handler ---------------------------------------------------
//
// Result lines without a DOM: the handler keeps, for each key a result line
// uses, the last value given (as nlohmann's DOM would: a repeated key
// replaces the earlier value), as its JSON type and, for strings and the
// words' elements, its text. It never stops the parse, so malformed JSON
// anywhere in the line is reported first, as with the DOM; finish() then
// checks the keys in the DOM version's order with its messages.
const char* kTypeNull = "null";
const char* kTypeBoolean = "a boolean";
const char* kTypeString = "a string";
const char* kTypeArray = "an array";
const char* kTypeObject = "an object";
const char* kTypeBinary = "binary";
const char* kTypeNumber = "a number";

// A key's value where a string is wanted.
struct StringSlot {
  bool present = false;
  const char* type = nullptr;  // json_type of the value
  std::string text;            // when a string
};

// A "words" value: an array of 8 bit-pattern strings, or not.
struct WordsSlot {
  bool present = false;
  const char* type = nullptr;  // json_type of the value
  std::size_t count = 0;       // elements, when an array
  // The first 8 elements: the bits, or (a bad element) its json_type and,
  // when a string, the text.
  std::array<std::optional<std::uint32_t>, 8> bits{};
  std::array<const char*, 8> elem_type{};
  std::array<std::string, 8> elem_text{};
  void reset(const char* t) {
    present = true;
    type = t;
    count = 0;
  }
  void element(const char* t, std::string* str) {
    if (count < bits.size()) {
      elem_type[count] = t;
      bits[count] = str ? parse_bits(*str) : std::nullopt;
      if (str && !bits[count]) elem_text[count] = *str;
    }
    ++count;
  }
  std::optional<LineError> get(const std::string& name, core::Words8& dst) const {
    if (!present) return LineError{false, "missing key " + name};
    if (type != kTypeArray)
      return LineError{false, name + " must be an array of 8 bit-pattern strings, got " + type};
    if (count != dst.size())
      return LineError{false, name + " has " + std::to_string(count) + " values, needs 8"};
    for (std::size_t k = 0; k < dst.size(); ++k) {
      if (!bits[k])
        return LineError{false, name + "[" + std::to_string(k) + "]: need \"0x\" and exactly 8 hex digits, got " +
                                    (elem_type[k] == kTypeString ? json_quoted(elem_text[k]) : std::string(elem_type[k]))};
      dst[k] = core::from_bits(*bits[k]);
    }
    return std::nullopt;
  }
};

class ResultSax : public KeepsParseError {
 public:

  bool null() { return scalar(kTypeNull, nullptr); }
  bool boolean(bool) { return scalar(kTypeBoolean, nullptr); }
  bool number_integer(number_integer_t) { return scalar(kTypeNumber, nullptr); }
  bool number_unsigned(number_unsigned_t) { return scalar(kTypeNumber, nullptr); }
  bool number_float(number_float_t, const string_t&) { return scalar(kTypeNumber, nullptr); }
  bool string(string_t& s) { return scalar(kTypeString, &s); }
  bool binary(binary_t&) { return scalar(kTypeBinary, nullptr); }

  bool start_object(std::size_t) {
    if (skip_) return ++skip_, true;
    switch (mode_) {
      case Mode::kStart:
        mode_ = Mode::kTop;
        object_ = true;
        return true;
      case Mode::kTop:
        if (key_ == Key::kGeometric) {
          geometric_ = true;
          geometric_type_ = kTypeObject;
          geo_words_ = WordsSlot{};
          mode_ = Mode::kGeometric;
          return true;
        }
        break;
      default: break;
    }
    value(kTypeObject, nullptr);
    skip_ = 1;
    return true;
  }
  bool end_object() {
    if (skip_) return --skip_, true;
    mode_ = mode_ == Mode::kGeometric ? Mode::kTop : Mode::kDone;
    return true;
  }
  bool start_array(std::size_t) {
    if (skip_) return ++skip_, true;
    if (WordsSlot* w = words_slot()) {
      w->reset(kTypeArray);
      words_in_ = w;
      parent_ = mode_;
      mode_ = Mode::kWords;
      return true;
    }
    value(kTypeArray, nullptr);
    skip_ = 1;
    return true;
  }
  bool end_array() {
    if (skip_) return --skip_, true;
    mode_ = parent_;  // only a words array is entered
    return true;
  }
  bool key(string_t& k) {
    if (skip_) return true;
    if (mode_ == Mode::kTop) {
      key_ = k == "id"           ? Key::kId
             : k == "words"      ? Key::kWords
             : k == "geometric"  ? Key::kGeometric
             : k == "status"     ? Key::kStatus
             : k == "backend"    ? Key::kBackend
             : k == "profile"    ? Key::kProfile
             : k == "quadcheck"  ? Key::kQuadcheck
                                 : Key::kOther;
    } else {
      geo_key_words_ = k == "words";
    }
    return true;
  }
  // After a successful parse: the checks of a result line, in order.
  std::optional<LineError> finish(Result& out) {
    if (!object_) return semantic("a result line must be a JSON object");
    if (quadcheck_) return semantic("a provenance header (\"quadcheck\") is allowed only on line 1");
    if (auto e = get(id_, "id", true, out.id)) return e;
    if (auto e = top_words_.get("\"words\"", out.words)) return e;
    out.geometric.reset();
    if (geometric_) {
      if (geometric_type_ != kTypeObject)
        return semantic(std::string("\"geometric\" must be an object, got ") + geometric_type_);
      core::Words8 gw{};
      if (auto e = geo_words_.get("\"geometric\".\"words\"", gw)) return e;
      out.geometric = gw;
    }
    std::string status;
    if (auto e = get(status_, "status", true, status)) return e;
    const auto st = status_from_name(status);
    if (!st) return semantic("unknown status " + json_quoted(status));
    out.status = *st;
    if (auto e = get(backend_, "backend", true, out.backend)) return e;
    if (auto e = get(profile_, "profile", false, out.profile)) return e;
    return std::nullopt;
  }

 private:
  enum class Mode : std::uint8_t { kStart, kTop, kGeometric, kWords, kDone };
  enum class Key : std::uint8_t { kOther, kId, kWords, kGeometric, kStatus, kBackend, kProfile, kQuadcheck };

  static LineError semantic(std::string m) { return {false, std::move(m)}; }
  static std::optional<LineError> get(StringSlot& slot, const char* key, bool non_empty, std::string& dst) {
    if (!slot.present) return semantic(std::string("missing key \"") + key + "\"");
    if (slot.type != kTypeString || (non_empty && slot.text.empty()))
      return semantic(std::string("\"") + key + "\" must be a " + (non_empty ? "non-empty " : "") + "string, got " +
                      (slot.type == kTypeString ? "an empty string" : slot.type));
    dst = std::move(slot.text);
    return std::nullopt;
  }

  // The words slot a value at this point fills, if any.
  WordsSlot* words_slot() {
    if (mode_ == Mode::kTop && key_ == Key::kWords) return &top_words_;
    if (mode_ == Mode::kGeometric && geo_key_words_) return &geo_words_;
    return nullptr;
  }
  bool scalar(const char* type, std::string* s) {
    if (!skip_) value(type, s);
    return true;
  }
  // A value (a scalar, or a container about to be skipped) at this point.
  void value(const char* type, std::string* s) {
    switch (mode_) {
      case Mode::kStart: mode_ = Mode::kDone; return;  // not an object
      case Mode::kWords: words_in_->element(type, s); return;
      case Mode::kGeometric:
        if (geo_key_words_) geo_words_.reset(type);
        return;
      case Mode::kDone: return;
      case Mode::kTop: break;
    }
    StringSlot* slot = nullptr;
    switch (key_) {
      case Key::kId: slot = &id_; break;
      case Key::kStatus: slot = &status_; break;
      case Key::kBackend: slot = &backend_; break;
      case Key::kProfile: slot = &profile_; break;
      case Key::kWords: top_words_.reset(type); return;
      case Key::kGeometric:
        geometric_ = true;
        geometric_type_ = type;
        return;
      case Key::kQuadcheck: quadcheck_ = true; return;
      case Key::kOther: return;
    }
    slot->present = true;
    slot->type = type;
    if (s) slot->text = std::move(*s);
  }

  Mode mode_ = Mode::kStart;
  Mode parent_ = Mode::kTop;  // the mode a words array returns to
  Key key_ = Key::kOther;
  bool geo_key_words_ = false;
  std::size_t skip_ = 0;  // nesting depth inside a value that is skipped
  bool object_ = false;
  bool quadcheck_ = false;
  StringSlot id_, status_, backend_, profile_;
  WordsSlot top_words_;
  WordsSlot* words_in_ = nullptr;
  bool geometric_ = false;
  const char* geometric_type_ = nullptr;
  WordsSlot geo_words_;
};

// ---- The header SAX handler ---------------------------------------------------
//
// The provenance header {"quadcheck": {...}} without a DOM of the line: as
// the DOM would, a repeated key's last value counts (a later "quadcheck"
// object replaces the earlier one whole), other keys inside the object are
// ignored, and malformed JSON anywhere in the line is reported first;
// finish() then checks the DOM version's conditions in its order with its
// messages. The value of "params", when an object, is built as a DOM (by
// nlohmann's own builder, fed the same events) for its dump().
class HeaderSax : public KeepsParseError {
 public:
  bool null() { return forwarding() ? dom_->null() : scalar(kTypeNull); }
  bool boolean(bool b) { return forwarding() ? dom_->boolean(b) : scalar(kTypeBoolean); }
  bool number_integer(number_integer_t x) { return forwarding() ? dom_->number_integer(x) : scalar(kTypeNumber); }
  bool number_unsigned(number_unsigned_t x) {
    if (forwarding()) return dom_->number_unsigned(x);
    if (Slot* s = slot(kTypeNumber)) {
      s->is_unsigned = true;
      s->unsigned_value = x;
    }
    return true;
  }
  bool number_float(number_float_t x, const string_t& t) {
    return forwarding() ? dom_->number_float(x, t) : scalar(kTypeNumber);
  }
  bool string(string_t& t) {
    if (forwarding()) return dom_->string(t);
    if (Slot* s = slot(kTypeString)) s->text = std::move(t);
    return true;
  }
  bool binary(binary_t& b) { return forwarding() ? dom_->binary(b) : scalar(kTypeBinary); }

  bool start_object(std::size_t n) {
    if (forwarding()) return ++forward_, dom_->start_object(n);
    if (skip_) return ++skip_, true;
    if (depth_ == 0) {
      depth_ = 1;
      top_object_ = true;
      return true;
    }
    if (depth_ == 1 && top_key_quadcheck_) {
      // A (later) "quadcheck" object: it replaces any earlier one whole.
      quadcheck_type_ = kTypeObject;
      for (Slot* s : {&kind_, &generator_, &tool_version_, &date_, &seed_, &params_}) *s = Slot{};
      depth_ = 2;
      return true;
    }
    if (depth_ == 2 && key_ == &params_) {
      slot(kTypeObject);
      params_dom_ = json();
      dom_.emplace(params_dom_, false);
      forward_ = 1;
      return dom_->start_object(n);
    }
    value(kTypeObject);
    skip_ = 1;
    return true;
  }
  bool end_object() {
    if (forwarding()) return --forward_, dom_->end_object();
    if (skip_) return --skip_, true;
    --depth_;
    return true;
  }
  bool start_array(std::size_t n) {
    if (forwarding()) return ++forward_, dom_->start_array(n);
    if (skip_) return ++skip_, true;
    value(kTypeArray);
    skip_ = 1;
    return true;
  }
  bool end_array() {
    if (forwarding()) return --forward_, dom_->end_array();
    if (skip_) return --skip_, true;
    return true;  // (only skipped arrays are entered)
  }
  bool key(string_t& k) {
    if (forwarding()) return dom_->key(k);
    if (skip_) return true;
    if (depth_ == 1) {
      top_key_quadcheck_ = k == "quadcheck";
      if (!top_key_quadcheck_) other_top_key_ = true;
    } else {
      key_ = k == "kind"           ? &kind_
             : k == "generator"    ? &generator_
             : k == "tool_version" ? &tool_version_
             : k == "date"         ? &date_
             : k == "seed"         ? &seed_
             : k == "params"       ? &params_
                                   : nullptr;
    }
    return true;
  }
  // After a successful parse: the checks of a header, in order.
  std::optional<LineError> finish(Provenance& out) {
    const std::string bad = "bad provenance header: ";
    if (!top_object_ || other_top_key_ || quadcheck_type_ != kTypeObject)
      return semantic(bad + "must be {\"quadcheck\": {...}} alone");
    out = Provenance{};
    if (kind_.type != kTypeString) return semantic(bad + "\"kind\" must be a string");
    out.kind = std::move(kind_.text);
    for (auto [key, src, dst] : {std::tuple{"generator", &generator_, &out.generator},
                                 std::tuple{"tool_version", &tool_version_, &out.tool_version},
                                 std::tuple{"date", &date_, &out.date}}) {
      if (!src->type) continue;
      if (src->type != kTypeString) return semantic(bad + "\"" + key + "\" must be a string");
      *dst = std::move(src->text);
    }
    if (seed_.type) {
      if (!seed_.is_unsigned) return semantic(bad + "\"seed\" must be an unsigned integer");
      out.seed = seed_.unsigned_value;
    }
    out.params = "{}";
    if (params_.type) {
      if (params_.type != kTypeObject) return semantic(bad + "\"params\" must be an object");
      out.params = params_dom_.dump();
    }
    return std::nullopt;
  }

 private:
  // The last value of one key of the "quadcheck" object: its json_type
  // (nullptr: absent), and its text or unsigned value.
  struct Slot {
    const char* type = nullptr;
    std::string text;
    bool is_unsigned = false;
    std::uint64_t unsigned_value = 0;
  };

  bool forwarding() const { return forward_ > 0; }
  // The slot a value at this point fills (reset to `type`), if any.
  Slot* slot(const char* type) {
    if (skip_) return nullptr;
    if (depth_ == 1) {
      if (top_key_quadcheck_) quadcheck_type_ = type;
      return nullptr;
    }
    if (depth_ != 2 || !key_) return nullptr;
    *key_ = Slot{};
    key_->type = type;
    return key_;
  }
  void value(const char* type) { slot(type); }
  bool scalar(const char* type) {
    slot(type);
    return true;
  }

  int depth_ = 0;         // 1: in the top object, 2: in a "quadcheck" object
  std::size_t skip_ = 0;  // nesting depth inside a value that is skipped
  std::size_t forward_ = 0;  // nesting depth inside "params", fed to dom_
  bool top_object_ = false;
  bool top_key_quadcheck_ = false;
  bool other_top_key_ = false;
  const char* quadcheck_type_ = nullptr;  // of the last "quadcheck" value
  Slot* key_ = nullptr;                   // the slot of the current key in the object
  Slot kind_, generator_, tool_version_, date_, seed_, params_;
  json params_dom_;
  std::optional<nlohmann::detail::json_sax_dom_parser<json>> dom_;
};

}  // namespace

std::string json_quoted(std::string_view s) {
  return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<LineError> parse_vector(std::string_view text, Vector& out) {
  out.out_init.fill(0.0F);
  if (FastScan(text).vector(out)) return std::nullopt;
  VectorSax sax(out);
  const bool ok = json::sax_parse(text.begin(), text.end(), &sax, json::input_format_t::json, true);
  if (!ok) {
    if (sax.error()) return sax.error();
    return LineError{true, "malformed JSON"};
  }
  if (!sax.finish()) return sax.error();
  return std::nullopt;
}

std::optional<LineError> parse_result(std::string_view text, Result& out) { return parse_with<ResultSax>(text, out); }

bool looks_like_header(std::string_view text) {
  auto skip = [&](std::size_t p) {
    while (p < text.size() && (text[p] == ' ' || text[p] == '\t' || text[p] == '\r')) ++p;
    return p;
  };
  std::size_t p = skip(0);
  if (p >= text.size() || text[p] != '{') return false;
  p = skip(p + 1);
  return text.substr(p).starts_with("\"quadcheck\"");
}

std::optional<LineError> parse_header(std::string_view text, Provenance& out) {
  return parse_with<HeaderSax>(text, out);
}

}  // namespace quadcheck::vectors::detail

namespace quadcheck::vectors {

void parse_vector_line(std::string_view text, Vector& out, const std::string& file, std::size_t line) {
  if (auto e = detail::parse_vector(text, out)) throw InputError(file, line, e->message);
}

void parse_result_line(std::string_view text, Result& out, const std::string& file, std::size_t line) {
  if (auto e = detail::parse_result(text, out)) throw InputError(file, line, e->message);
}

}  // namespace quadcheck::vectors
