// fuzz/fuzz_profile_spec.cpp - the profile spec parser.
//
// Feeds: the bytes, as they are, as a profile spec string to
// core::parse_profile (quadcheck/core/profile.hpp), e.g. "hw-ftz",
// "intended,sub=ftz", "read=lp64,beyond=0x1,eps=float".
//
// Asserts (abort on failure): parse_profile either refuses the string
// (nullopt) or returns a profile p such that
//  * to_spec(p) parses back to exactly p, and to_spec of that is the same
//    text (the canonical spelling is a fixed point);
//  * profile_name(p) (a preset name or the spec) parses back to p;
//  * the parse is deterministic (a second parse of the same bytes gives p).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "quadcheck/core/profile.hpp"

namespace {

namespace core = quadcheck::core;
constexpr const char* kTarget = "fuzz_profile_spec";

std::string printable(std::string_view s) {
  std::string out;
  char b[8];
  for (unsigned char ch : s) {
    if (ch >= 0x20 && ch < 0x7F && ch != '\\') {
      out += static_cast<char>(ch);
    } else {
      std::snprintf(b, sizeof b, "\\x%02X", ch);
      out += b;
    }
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::optional<core::Profile> p = core::parse_profile(text);
  if (!p) return 0;
  const std::optional<core::Profile> again = core::parse_profile(text);
  if (!again || !(*again == *p)) quadcheck::fuzz::fail(kTarget, "two parses of \"" + printable(text) + "\" differ");

  const std::string spec = core::to_spec(*p);
  const std::optional<core::Profile> q = core::parse_profile(spec);
  if (!q) quadcheck::fuzz::fail(kTarget, "to_spec gave \"" + spec + "\", which does not parse (input \"" + printable(text) + "\")");
  if (!(*q == *p)) quadcheck::fuzz::fail(kTarget, "\"" + printable(text) + "\" -> \"" + spec + "\" parses to another profile");
  if (core::to_spec(*q) != spec) quadcheck::fuzz::fail(kTarget, "to_spec is not a fixed point: \"" + spec + "\"");

  const std::string name = core::profile_name(*p);
  const std::optional<core::Profile> r = core::parse_profile(name);
  if (!r || !(*r == *p))
    quadcheck::fuzz::fail(kTarget, "profile_name \"" + name + "\" does not parse back (input \"" + printable(text) + "\")");
  return 0;
}
