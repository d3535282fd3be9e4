// Profile presets, parsing and the canonical spelling.
#include <cstdint>
#include <string>

#include "support.hpp"

namespace {

using namespace qc_test;
using core::EpsCompare;
using core::InvSqrtRead;
using core::NanMode;
using core::Profile;
using core::Subnormals;

static_assert(core::parse_profile("hw-ftz").has_value(), "parse_profile is constexpr");
static_assert(!core::parse_profile("nope").has_value());

// The presets, field by field, as profile.hpp documents them.
TEST(CoreProfile, Presets) {
  EXPECT_EQ(core::default_profile().name, "intended");
  EXPECT_EQ(spec("intended"), (Profile{InvSqrtRead::kInt32, 0, Subnormals::kIeee, NanMode::kX86,
                                       EpsCompare::kDouble}));
  EXPECT_EQ(spec("intended"), Profile{});
  EXPECT_EQ(spec("csim-lp64"), (Profile{InvSqrtRead::kLp64, 0x3FC00000u, Subnormals::kIeee,
                                        NanMode::kX86, EpsCompare::kDouble}));
  EXPECT_EQ(spec("lp64-odd"), (Profile{InvSqrtRead::kLp64, 1, Subnormals::kIeee,
                                       NanMode::kX86, EpsCompare::kDouble}));
  EXPECT_EQ(spec("hw-ftz"), (Profile{InvSqrtRead::kLp64, 0, Subnormals::kFlushToZero,
                                     NanMode::kCanonical, EpsCompare::kDouble}));
  EXPECT_EQ(spec("hw-ftz-float-eps"), (Profile{InvSqrtRead::kLp64, 0, Subnormals::kFlushToZero,
                                               NanMode::kCanonical, EpsCompare::kFloat}));
  for (const auto& p : core::kPresets) {
    EXPECT_EQ(core::find_preset(p.name), p.profile) << p.name;
    EXPECT_EQ(core::profile_name(p.profile), std::string(p.name));
  }
}

TEST(CoreProfile, Overrides) {
  EXPECT_EQ(spec("intended,sub=ftz"), (Profile{InvSqrtRead::kInt32, 0, Subnormals::kFlushToZero,
                                               NanMode::kX86, EpsCompare::kDouble}));
  EXPECT_EQ(spec("read=lp64,beyond=0x1,nan=canonical,eps=float"),
            (Profile{InvSqrtRead::kLp64, 1, Subnormals::kIeee, NanMode::kCanonical,
                     EpsCompare::kFloat}));
  EXPECT_EQ(spec("hw-ftz,beyond=7,sub=ieee").beyond, 7u);
  EXPECT_EQ(spec("hw-ftz,beyond=7,sub=ieee").sub, Subnormals::kIeee);
  EXPECT_EQ(spec("hw-ftz,read=int32").read, InvSqrtRead::kInt32);
  EXPECT_EQ(spec("beyond=4294967295").beyond, 0xFFFFFFFFu);
  EXPECT_EQ(spec("beyond=0xDEADBEEF").beyond, 0xDEADBEEFu);
  EXPECT_EQ(spec("beyond=0Xdeadbeef").beyond, 0xDEADBEEFu);
  EXPECT_EQ(spec("beyond=00").beyond, 0u);
  // later overrides win
  EXPECT_EQ(spec("eps=float,eps=double").eps, EpsCompare::kDouble);
}

TEST(CoreProfile, BadSpecsAreRejected) {
  for (const char* bad :
       {"", ",", "nope", "Intended", "intended,,sub=ftz", "sub=ftz,intended", "intended,hw-ftz",
        "read=int64", "read=", "=lp64", "read", "sub=FTZ", "Read=lp64", "nan=ieee", "eps=single",
        "beyond=", "beyond=0x", "beyond=0x123456789", "beyond=4294967296", "beyond=-1",
        "beyond=1x", "beyond=0xG", "beyond= 1", "intended ", " intended", "intended;sub=ftz",
        "color=red", "intended,"}) {
    EXPECT_FALSE(core::parse_profile(bad).has_value()) << '"' << bad << '"';
  }
}

// parse_profile(to_spec(p)) == p, for every option combination and several
// beyond words, including beyond words under the 32-bit read.
TEST(CoreProfile, SpecRoundTrip) {
  for (auto read : {InvSqrtRead::kInt32, InvSqrtRead::kLp64})
    for (std::uint32_t beyond : {0u, 1u, 2u, 0xFFFFFFFFu, 0x80000000u})
      for (auto sub : {Subnormals::kIeee, Subnormals::kFlushToZero})
        for (auto nan : {NanMode::kX86, NanMode::kCanonical})
          for (auto eps : {EpsCompare::kDouble, EpsCompare::kFloat}) {
            const Profile p{read, beyond, sub, nan, eps};
            const auto s = core::to_spec(p);
            const auto back = core::parse_profile(s);
            ASSERT_TRUE(back.has_value()) << s;
            EXPECT_EQ(*back, p) << s;
          }
  // The canonical spelling, by hand.
  EXPECT_EQ(core::to_spec(Profile{}), "read=int32,sub=ieee,nan=x86,eps=double");
  EXPECT_EQ(core::to_spec(spec("hw-ftz-float-eps")),
            "read=lp64,beyond=0x00000000,sub=ftz,nan=canonical,eps=float");
  EXPECT_EQ(core::profile_name(spec("intended,sub=ftz")), "read=int32,sub=ftz,nan=x86,eps=double");
}

}  // namespace
