// quadcheck vectors: writing vector and result lines.
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/vectors/io.hpp"

namespace quadcheck::vectors {
namespace {

bool plain_ascii(std::string_view s) {
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u > 0x7E || ch == '"' || ch == '\\') return false;
  }
  return true;
}

// A JSON string literal for `s` (nlohmann escapes anything unusual; invalid
// UTF-8 throws).
void append_json_string(std::string& out, std::string_view s) {
  if (plain_ascii(s)) {
    out += '"';
    out.append(s);
    out += '"';
    return;
  }
  out += nlohmann::json(std::string(s)).dump();
}

void append_bits(std::string& out, float x) {
  char buf[kBitsTextSize + 2];
  buf[0] = '"';
  format_bits_to(core::bits(x), buf + 1);
  buf[kBitsTextSize + 1] = '"';
  out.append(buf, sizeof buf);
}

template <typename It>
void append_bits_array(std::string& out, It first, It last) {
  out += '[';
  for (It it = first; it != last; ++it) {
    if (it != first) out += ',';
    append_bits(out, *it);
  }
  out += ']';
}

// A float as a JSON value for people: the shortest decimal that reads back
// as the same float, or "nan" / "inf" / "-inf" as strings.
void append_decimal(std::string& out, float x) {
  if (std::isnan(x)) {
    out += "\"nan\"";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "\"inf\"" : "\"-inf\"";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void append_int(std::string& out, long long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// `"0x........"` at p; returns the end.
char* put_bits(char* p, float x) {
  *p++ = '"';
  format_bits_to(core::bits(x), p);
  p += kBitsTextSize;
  *p++ = '"';
  return p;
}

// `[H,H,...]` of n floats at p; returns the end.
char* put_bits_array(char* p, const float* x, std::size_t n) {
  *p++ = '[';
  for (std::size_t k = 0; k < n; ++k) {
    if (k) *p++ = ',';
    p = put_bits(p, x[k]);
  }
  *p++ = ']';
  return p;
}

constexpr std::size_t array_text_size(std::size_t n) { return 2 + n * (kBitsTextSize + 2) + (n ? n - 1 : 0); }

// The decoded fields of 8 output words, for people: ,"hit":..,"t":..,
// "point":[..],"normal":[..],"index":.. Same rule as core::Output::hit().
void append_decoded(std::string& out, const core::Words8& w) {
  using namespace core::layout;
  const bool hit = core::is_hit(w);
  out += hit ? ",\"hit\":true,\"t\":" : ",\"hit\":false,\"t\":";
  append_decimal(out, w[kOutT]);
  out += ",\"point\":[";
  for (std::size_t k = 0; k < 3; ++k) {
    if (k) out += ',';
    append_decimal(out, w[kOutPoint + k]);
  }
  out += "],\"normal\":[";
  for (std::size_t k = 0; k < 3; ++k) {
    if (k) out += ',';
    append_decimal(out, w[kOutNormal + k]);
  }
  out += "],\"index\":";
  if (!hit) {
    out += "-1";
  } else {
    // The kernel writes (float)success_index, 0..49; anything that is not a
    // small whole number (a broken backend) is shown as null.
    const float x = w[kOutIndex];
    if (x >= 0.0F && x <= 1.0e6F && std::floor(x) == x)
      append_int(out, static_cast<long long>(x));
    else
      out += "null";
  }
}

}  // namespace

void append_vector_line(std::string& out, const Vector& v) {
  out += "{\"id\":";
  append_json_string(out, v.id);
  out += ",\"num_quads\":";
  append_int(out, v.num_quads);
  // The rest has a known length: write it in place.
  const std::size_t nq = v.quads.size();
  const std::size_t rest = 7 + array_text_size(6) + 10 + nq * array_text_size(10) + (nq ? nq - 1 : 0) +
                           13 + array_text_size(8) + 1;
  const std::size_t at = out.size();
  out.resize(at + rest);
  char* const start = out.data() + at;
  char* p = start;
  auto put = [&p](std::string_view s) {
    std::memcpy(p, s.data(), s.size());
    p += s.size();
  };
  put(",\"ray\":");
  const float ray[6] = {v.ray.origin[0], v.ray.origin[1], v.ray.origin[2],
                        v.ray.direction[0], v.ray.direction[1], v.ray.direction[2]};
  p = put_bits_array(p, ray, 6);
  put(",\"quads\":[");
  for (std::size_t q = 0; q < nq; ++q) {
    if (q) *p++ = ',';
    p = put_bits_array(p, v.quads[q].data(), 10);
  }
  put("],\"out_init\":");
  p = put_bits_array(p, v.out_init.data(), 8);
  *p++ = '}';
  if (static_cast<std::size_t>(p - start) != rest) throw std::logic_error("append_vector_line: size mismatch");
}

std::string format_vector_line(const Vector& v) {
  std::string s;
  append_vector_line(s, v);
  return s;
}

void append_result_line(std::string& out, const Result& r) {
  const auto& w = r.words;
  out += "{\"id\":";
  append_json_string(out, r.id);
  out += ",\"words\":";
  append_bits_array(out, w.begin(), w.end());
  out += ",\"status\":\"";
  out += core::status_name(r.status);
  out += "\",\"backend\":";
  append_json_string(out, r.backend);
  out += ",\"profile\":";
  append_json_string(out, r.profile);
  append_decoded(out, w);
  if (r.geometric) {
    out += ",\"geometric\":{\"words\":";
    append_bits_array(out, r.geometric->begin(), r.geometric->end());
    append_decoded(out, *r.geometric);
    out += '}';
  }
  out += '}';
}

std::string format_result_line(const Result& r) {
  std::string s;
  append_result_line(s, r);
  return s;
}

}  // namespace quadcheck::vectors
