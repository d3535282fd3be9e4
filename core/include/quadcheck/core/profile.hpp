// quadcheck core: platform profiles.
//
// Where the C source of the kernel leaves a result to the platform, the model
// takes the choice as a profile option. Each option, its source and default:
//
//  read      How `long i = *(long *)&y` in calcInvSqRoot reads the float.
//            kInt32 (default): the intended 32-bit reading, as on a platform
//              where long is 32 bits (Windows) or as the author meant it.
//            kLp64: long is 64 bits on 64-bit Linux, in C simulation and, per
//              UG1399 "Data Types", in synthesis. The read takes the float and
//              the 4 bytes beyond it (`beyond`). Only bit 0 of `beyond` reaches
//              the result (see invsqrt.hpp); what the hardware has there is
//              UNCONFIRMED.
//  beyond    The 32-bit word beyond `y` for kLp64 (little-endian high word).
//  sub       kIeee (default): gradual underflow, as C simulation on x86.
//            kFlushToZero: subnormal operands and results of every float
//              operation are zero with their sign, as the Xilinx Floating-Point
//              Operator cores (AMD PG109, Floating-Point Operator product
//              guide; clash-cores Xilinx/Floating model).
//  nan       kX86 (default): a NaN result is the first NaN operand in C source
//              order, quieted; an invalid operation gives 0xFFC00000.
//              (Operand order after compiler commutation is UNCONFIRMED.)
//            kCanonical: every NaN result is 0x7FC00000 (Xilinx FP Operator).
//  eps       How `t < 0.0008` compares a float against the double literal.
//            kDouble (default, C semantics): the float is widened to double.
//            kFloat: the literal narrowed to float(0.0008) = 0x3A51B717, a
//              hypothesis about synthesis; UNCONFIRMED. Differs from kDouble
//              only at t = 0x3A51B717.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace quadcheck::core {

enum class InvSqrtRead : std::uint8_t { kInt32, kLp64 };
enum class Subnormals : std::uint8_t { kIeee, kFlushToZero };
enum class NanMode : std::uint8_t { kX86, kCanonical };
enum class EpsCompare : std::uint8_t { kDouble, kFloat };

struct Profile {
  InvSqrtRead read = InvSqrtRead::kInt32;
  std::uint32_t beyond = 0;  // used only with kLp64
  Subnormals sub = Subnormals::kIeee;
  NanMode nan = NanMode::kX86;
  EpsCompare eps = EpsCompare::kDouble;

  friend constexpr bool operator==(const Profile&, const Profile&) = default;
};

struct NamedProfile {
  std::string_view name;
  Profile profile;
  std::string_view what;
};

// The named presets. The first is the default.
//  csim-lp64: what the paper's listing does compiled unoptimised (as Vitis C
//    simulation compiles it) by g++ 12 and clang 14 on x86-64 Linux: the 4
//    bytes beyond `y` hold `threehalfs` (1.5F = 0x3FC00000), seen in the
//    disassembly and confirmed on 100k vectors by tests/core's cross-check.
//  lp64-odd: what an odd word beyond `y` would do (normals negated); a
//    what-if for other compilers and for synthesis, UNCONFIRMED anywhere.
inline constexpr std::array<NamedProfile, 5> kPresets{{
    {"intended", Profile{},
     "the source as its author meant it on an x86 host: 32-bit read, IEEE subnormals, x86 NaNs"},
    {"csim-lp64",
     Profile{InvSqrtRead::kLp64, 0x3FC00000u, Subnormals::kIeee, NanMode::kX86, EpsCompare::kDouble},
     "host C simulation on 64-bit Linux (-O0): 8-byte read whose high word is threehalfs"},
    {"lp64-odd",
     Profile{InvSqrtRead::kLp64, 1u, Subnormals::kIeee, NanMode::kX86, EpsCompare::kDouble},
     "8-byte read with an odd word beyond y: every normal negated (what-if, UNCONFIRMED)"},
    {"hw-ftz",
     Profile{InvSqrtRead::kLp64, 0u, Subnormals::kFlushToZero, NanMode::kCanonical,
             EpsCompare::kDouble},
     "Xilinx FP cores: flush-to-zero, canonical NaN, 8-byte read with an even word beyond y"},
    {"hw-ftz-float-eps",
     Profile{InvSqrtRead::kLp64, 0u, Subnormals::kFlushToZero, NanMode::kCanonical,
             EpsCompare::kFloat},
     "hw-ftz, and the epsilon literal narrowed to float by synthesis (UNCONFIRMED)"},
}};

inline constexpr const NamedProfile& default_profile() { return kPresets[0]; }

constexpr std::optional<Profile> find_preset(std::string_view name) {
  for (const auto& p : kPresets)
    if (p.name == name) return p.profile;
  return std::nullopt;
}

namespace detail {
constexpr std::optional<std::uint32_t> parse_u32(std::string_view s) {
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  }
  if (s.empty() || s.size() > (base == 16 ? 8u : 10u)) return std::nullopt;
  std::uint64_t v = 0;
  for (char ch : s) {
    int d = -1;
    if (ch >= '0' && ch <= '9') d = ch - '0';
    else if (base == 16 && ch >= 'a' && ch <= 'f') d = ch - 'a' + 10;
    else if (base == 16 && ch >= 'A' && ch <= 'F') d = ch - 'A' + 10;
    if (d < 0) return std::nullopt;
    v = v * static_cast<std::uint64_t>(base) + static_cast<std::uint64_t>(d);
  }
  if (v > 0xFFFF'FFFFull) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}
}  // namespace detail

// Parses a preset name, or a preset name followed by comma-separated
// overrides, or overrides alone (applied to the default), e.g.
//   "hw-ftz"   "intended,sub=ftz"   "read=lp64,beyond=0x1,nan=canonical,eps=float"
// Keys: read=int32|lp64, beyond=N, sub=ieee|ftz, nan=x86|canonical, eps=double|float.
constexpr std::optional<Profile> parse_profile(std::string_view spec) {
  Profile p = default_profile().profile;
  bool first = true;
  while (!spec.empty() || first) {
    const auto comma = spec.find(',');
    std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    if (comma != std::string_view::npos && spec.empty()) return std::nullopt;  // trailing ','
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) {
      if (!first) return std::nullopt;
      auto preset = find_preset(item);
      if (!preset) return std::nullopt;
      p = *preset;
    } else {
      const auto key = item.substr(0, eq);
      const auto val = item.substr(eq + 1);
      if (key == "read" && val == "int32") p.read = InvSqrtRead::kInt32;
      else if (key == "read" && val == "lp64") p.read = InvSqrtRead::kLp64;
      else if (key == "sub" && val == "ieee") p.sub = Subnormals::kIeee;
      else if (key == "sub" && val == "ftz") p.sub = Subnormals::kFlushToZero;
      else if (key == "nan" && val == "x86") p.nan = NanMode::kX86;
      else if (key == "nan" && val == "canonical") p.nan = NanMode::kCanonical;
      else if (key == "eps" && val == "double") p.eps = EpsCompare::kDouble;
      else if (key == "eps" && val == "float") p.eps = EpsCompare::kFloat;
      else if (key == "beyond") {
        auto v = detail::parse_u32(val);
        if (!v) return std::nullopt;
        p.beyond = *v;
      } else {
        return std::nullopt;
      }
    }
    first = false;
  }
  return p;
}

}  // namespace quadcheck::core

#include <cstdio>
#include <string>

namespace quadcheck::core {

// Canonical spelling of a profile: every option, in a fixed order, so that
// parse_profile(to_spec(p)) == p.
inline std::string to_spec(const Profile& p) {
  char beyond[16];
  std::snprintf(beyond, sizeof beyond, "0x%08X", static_cast<unsigned>(p.beyond));
  std::string s;
  s += p.read == InvSqrtRead::kInt32 ? "read=int32" : "read=lp64";
  // beyond is used only with lp64, but is part of the profile: spelled whenever
  // it is not the default, so that the round trip holds for int32 too.
  if (p.read == InvSqrtRead::kLp64 || p.beyond != 0) s += std::string(",beyond=") + beyond;
  s += p.sub == Subnormals::kIeee ? ",sub=ieee" : ",sub=ftz";
  s += p.nan == NanMode::kX86 ? ",nan=x86" : ",nan=canonical";
  s += p.eps == EpsCompare::kDouble ? ",eps=double" : ",eps=float";
  return s;
}

// The preset's name when `p` is one, otherwise its spec.
inline std::string profile_name(const Profile& p) {
  for (const auto& n : kPresets)
    if (n.profile == p) return std::string(n.name);
  return to_spec(p);
}

}  // namespace quadcheck::core
