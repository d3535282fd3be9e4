// Vector and result lines: exact text, round trips by float class, decimal input.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/random.hpp"

namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;
using core::bits;
using core::from_bits;

namespace {

// Representatives of every class of encoding, both signs.
std::vector<std::uint32_t> class_patterns() {
  std::vector<std::uint32_t> base = {
      0x00000000u,                              // zero
      0x00000001u, 0x00000002u, 0x00000003u,    // smallest subnormals
      0x00012345u, 0x00400000u, 0x00400001u,    // mid subnormals (top fraction bit set / not)
      0x007FFFFEu, 0x007FFFFFu,                 // largest subnormals
      0x00800000u, 0x00800001u,                 // smallest normals
      0x3F800000u, 0x3F800001u, 0x3DCCCCCDu,    // ordinary normals
      0x4B800000u, 0x7F000000u,
      0x7F7FFFFEu, 0x7F7FFFFFu,                 // largest finite
      0x7F800000u,                              // infinity
      0x7F800001u, 0x7F812345u, 0x7FBFFFFFu,    // signalling NaNs with payloads
      0x7FC00000u, 0x7FC00001u, 0x7FD23456u, 0x7FFFFFFFu,  // quiet NaNs with payloads
  };
  std::vector<std::uint32_t> all;
  for (auto u : base) {
    all.push_back(u);
    all.push_back(u | core::kSignBit);
  }
  // Plus random members of each class: exponent field 0, 1..254, 255.
  qv::Rng rng(12345);
  for (int k = 0; k < 300; ++k) {
    const std::uint32_t r = rng.next_u32();
    all.push_back(r & (core::kSignBit | core::kFracMask));                         // zero/subnormal
    all.push_back((r & ~core::kExpMask) | (static_cast<std::uint32_t>(1 + k % 254) << 23));  // normal
    all.push_back(r | core::kExpMask);                                            // inf/NaN
  }
  return all;
}

qv::Vector filled(std::uint32_t u, std::size_t nquads) {
  qv::Vector v;
  v.id = "v";
  v.num_quads = static_cast<std::int32_t>(nquads);
  for (auto& x : v.ray.origin) x = from_bits(u);
  for (auto& x : v.ray.direction) x = from_bits(u ^ 1u);
  v.quads.resize(nquads);
  for (auto& q : v.quads)
    for (auto& x : q) x = from_bits(u);
  for (auto& x : v.out_init) x = from_bits(u);
  return v;
}

void expect_same(const qv::Vector& a, const qv::Vector& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.num_quads, b.num_quads);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(bits(a.ray.origin[k]), bits(b.ray.origin[k]));
    EXPECT_EQ(bits(a.ray.direction[k]), bits(b.ray.direction[k]));
  }
  ASSERT_EQ(a.quads.size(), b.quads.size());
  for (std::size_t q = 0; q < a.quads.size(); ++q)
    for (std::size_t k = 0; k < 10; ++k) EXPECT_EQ(bits(a.quads[q][k]), bits(b.quads[q][k]));
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(bits(a.out_init[k]), bits(b.out_init[k]));
}

// Parses `{"id":"x","num_quads":0,"ray":[VALUE,0,0,0,0,0],"quads":[]}` and
// returns ray[0]'s encoding.
std::uint32_t parse_one(const std::string& value) {
  qv::Vector v;
  qv::parse_vector_line(R"({"id":"x","num_quads":0,"ray":[)" + value + R"(,0,0,0,0,0],"quads":[]})", v);
  return bits(v.ray.origin[0]);
}

}  // namespace

TEST(VectorLine, ExactText) {
  qv::Vector v;
  v.id = "s1";
  v.num_quads = 1;
  v.ray.origin = {0.0F, 0.0F, -5.0F};
  v.ray.direction = {0.0F, 0.0F, 1.0F};
  v.quads = {{1, 0, 0, 0, 1, 0, 0, 1, 0, -1}};
  v.out_init[7] = -0.0F;
  const std::string z = "\"0x00000000\"";
  const std::string one = "\"0x3F800000\"";
  const std::string expected =
      "{\"id\":\"s1\",\"num_quads\":1,\"ray\":[" + z + "," + z + ",\"0xC0A00000\"," + z + "," + z + "," + one +
      "],\"quads\":[[" + one + "," + z + "," + z + "," + z + "," + one + "," + z + "," + z + "," + one + "," + z +
      ",\"0xBF800000\"]],\"out_init\":[" + z + "," + z + "," + z + "," + z + "," + z + "," + z + "," + z +
      ",\"0x80000000\"]}";
  EXPECT_EQ(qv::format_vector_line(v), expected);
}

TEST(VectorLine, IdIsEscaped) {
  qv::Vector v = filled(0, 0);
  v.id = "a\"b\\c\n\xC3\xA9";
  const std::string line = qv::format_vector_line(v);
  EXPECT_NE(line.find(R"("a\"b\\c\n)"), std::string::npos) << line;
  qv::Vector back;
  qv::parse_vector_line(line, back);
  EXPECT_EQ(back.id, v.id);
}

TEST(VectorLine, EveryFloatClassRoundTrips) {
  for (const auto u : class_patterns()) {
    SCOPED_TRACE(qv::format_bits(u));
    const qv::Vector v = filled(u, 3);
    qv::Vector back;
    qv::parse_vector_line(qv::format_vector_line(v), back);
    expect_same(v, back);
  }
}

TEST(VectorLine, CountsRoundTrip) {
  for (const std::int32_t n : {0, 1, 50, 51}) {
    qv::Vector v = filled(0x3F800000u, static_cast<std::size_t>(n));
    qv::Vector back;
    qv::parse_vector_line(qv::format_vector_line(v), back);
    expect_same(v, back);
  }
  qv::Vector neg = filled(0, 0);
  neg.num_quads = -7;
  qv::Vector back;
  qv::parse_vector_line(qv::format_vector_line(neg), back);
  expect_same(neg, back);
}

TEST(VectorLine, OutInitDefaultsToPositiveZeroAndIsResetBetweenLines) {
  qv::Vector v;
  qv::parse_vector_line(R"({"id":"a","num_quads":0,"ray":[1,2,3,4,5,6],"quads":[],"out_init":[1,1,1,1,1,1,1,1]})", v);
  EXPECT_EQ(bits(v.out_init[3]), 0x3F800000u);
  qv::parse_vector_line(R"({"quads":[],"ray":[1,2,3,4,5,6],"num_quads":0,"id":"b"})", v);  // any key order
  for (const float w : v.out_init) EXPECT_EQ(bits(w), 0u);
  EXPECT_EQ(bits(v.ray.direction[2]), 0x40C00000u);  // 6
}

// Decimal numbers round to the nearest binary32; expected encodings by hand.
TEST(VectorLine, DecimalNumbersRoundToNearestFloat) {
  EXPECT_EQ(parse_one("1"), 0x3F800000u);
  EXPECT_EQ(parse_one("-2.5"), 0xC0200000u);
  EXPECT_EQ(parse_one("1.5E2"), 0x43160000u);  // 150 = 1.171875 * 2^7
  EXPECT_EQ(parse_one("0.1"), 0x3DCCCCCDu);
  // 2^24 + 1 is a tie between 2^24 and 2^24 + 2: to even, 2^24.
  EXPECT_EQ(parse_one("16777217"), 0x4B800000u);
  // 2^24 + 3 is a tie between 2^24 + 2 and 2^24 + 4: to even, 2^24 + 4.
  EXPECT_EQ(parse_one("16777219"), 0x4B800002u);
  // Just below the midpoint 2^128 - 2^103 between max finite and 2^128.
  EXPECT_EQ(parse_one("340282356779733661637539395458142568447"), 0x7F7FFFFFu);
  EXPECT_EQ(parse_one("-3.4028235677973366e38"), 0xFF7FFFFFu);
  // Half the smallest subnormal is 2^-150 ~ 7.006e-46.
  EXPECT_EQ(parse_one("8e-46"), 0x00000001u);
  EXPECT_EQ(parse_one("1e-46"), 0x00000000u);
  EXPECT_EQ(parse_one("-1e-46"), 0x80000000u);
  EXPECT_EQ(parse_one("1e-400"), 0x00000000u);
  EXPECT_EQ(parse_one("-0.0"), 0x80000000u);
  // "-0" is a JSON integer, and the integer zero has no sign (documented).
  EXPECT_EQ(parse_one("-0"), 0x00000000u);
  EXPECT_EQ(parse_one("18446744073709551615"), 0x5F800000u);  // 2^64 - 1 rounds to 2^64
}

TEST(VectorLine, HexInEitherCase) {
  EXPECT_EQ(parse_one("\"0x7fc12345\""), 0x7FC12345u);
  EXPECT_EQ(parse_one("\"0X7FC12345\""), 0x7FC12345u);
}

TEST(VectorLine, InputForTheCore) {
  qv::Vector v = filled(0x3F800000u, 2);
  v.quads[1][9] = 7.0F;
  const auto in = v.input();
  EXPECT_EQ(in.num_quads, 2);
  ASSERT_EQ(in.coeffs.size(), 20u);
  EXPECT_EQ(bits(in.coeffs[19]), bits(7.0F));
}

TEST(ResultLine, ExactTextOfAHit) {
  qv::Result r;
  r.id = "h";
  r.words = {4.0F, 0.0F, 0.0F, -1.0F, 0.0F, 0.0F, -0.5F, 3.0F};
  r.backend = "core";
  r.profile = "intended";
  EXPECT_EQ(qv::format_result_line(r),
            R"({"id":"h","words":["0x40800000","0x00000000","0x00000000","0xBF800000","0x00000000",)"
            R"("0x00000000","0xBF000000","0x40400000"],"status":"ok","backend":"core","profile":"intended",)"
            R"("hit":true,"t":4,"point":[0,0,-1],"normal":[0,0,-0.5],"index":3})");
}

TEST(ResultLine, MissAndSpecialValuesForPeople) {
  qv::Result r;
  r.id = "m";
  r.words = {-1.0F, from_bits(0x7FC00000u), from_bits(0xFF800000u), from_bits(0x7F800000u), 0.1F, 0, 0, 5};
  r.status = core::Status::kCountTooLarge;
  r.backend = "core";
  const std::string line = qv::format_result_line(r);
  EXPECT_NE(line.find(R"("status":"num_quads_above_50")"), std::string::npos) << line;
  EXPECT_NE(line.find(R"("profile":"")"), std::string::npos) << line;
  EXPECT_NE(line.find(R"("hit":false,"t":-1,"point":["nan","-inf","inf"],"normal":[0.1,0,0],"index":-1})"),
            std::string::npos)
      << line;
  // A hit whose index word is not a whole number shows null.
  r.words[0] = 2.0F;
  r.words[7] = 0.5F;
  EXPECT_NE(qv::format_result_line(r).find(R"("index":null})"), std::string::npos);
}

TEST(ResultLine, WordsRoundTripForEveryClass) {
  const auto pats = class_patterns();
  for (std::size_t k = 0; k + 8 <= pats.size(); k += 8) {
    qv::Result r;
    r.id = "r";
    for (std::size_t w = 0; w < 8; ++w) r.words[w] = from_bits(pats[k + w]);
    r.status = core::Status::kCountNegative;
    r.backend = "oracle";
    r.profile = "read=lp64,beyond=0x00000001,sub=ieee,nan=x86,eps=double";
    qv::Result back;
    qv::parse_result_line(qv::format_result_line(r), back);
    for (std::size_t w = 0; w < 8; ++w) EXPECT_EQ(bits(back.words[w]), pats[k + w]);
    EXPECT_EQ(back.status, r.status);
    EXPECT_EQ(back.backend, r.backend);
    EXPECT_EQ(back.profile, r.profile);
    EXPECT_EQ(back.id, r.id);
  }
}

TEST(ResultLine, BoardStatusesRoundTrip) {
  // The board driver's per-vector failures are statuses of the format.
  for (const auto& [st, name] : {std::pair{core::Status::kBoardTimeout, "board_timeout"},
                                 std::pair{core::Status::kBoardNotIdle, "board_not_idle"}}) {
    qv::Result r;
    r.id = "b";
    r.status = st;
    r.backend = "board";
    const std::string line = qv::format_result_line(r);
    EXPECT_NE(line.find(std::string(R"("status":")") + name + "\""), std::string::npos) << line;
    qv::Result back;
    qv::parse_result_line(line, back);
    EXPECT_EQ(back.status, st);
  }
}

TEST(ResultLine, DecodedFieldsAreIgnoredOnRead) {
  // The decoded fields contradict the words (and are not even well-typed):
  // only the words count.
  qv::Result r;
  qv::parse_result_line(
      R"({"id":"x","words":["0x3F800000","0x00000000","0x00000000","0x00000000","0x00000000",)"
      R"("0x00000000","0x00000000","0x40000000"],"status":"ok","backend":"b","profile":"",)"
      R"("hit":false,"t":"junk","point":null,"index":"zzz","extra":{"k":1}})",
      r, "f", 1);
  EXPECT_EQ(bits(r.words[0]), 0x3F800000u);
  EXPECT_EQ(bits(r.words[7]), 0x40000000u);
}

TEST(Provenance, LineAndRoundTrip) {
  qv::Provenance p;
  p.kind = "vectors";
  p.generator = "default";
  p.seed = 18446744073709551615ull;
  p.tool_version = "0.1.0";
  p.date = "2024-01-02T03:04:05Z";
  p.params = R"({"z":1,"a":[2]})";
  EXPECT_EQ(qv::format_provenance_line(p),
            R"({"quadcheck":{"kind":"vectors","generator":"default","seed":18446744073709551615,)"
            R"("tool_version":"0.1.0","date":"2024-01-02T03:04:05Z","params":{"z":1,"a":[2]}}})");
  p.params = "[1]";
  EXPECT_THROW(qv::format_provenance_line(p), std::invalid_argument);
}

// Lines exactly as written take a fast path; any other spelling of the same
// JSON goes through the general parser. Both must agree bit for bit.
TEST(VectorLine, FastPathAndGeneralParserAgree) {
  for (const auto u : class_patterns()) {
    qv::Vector v = filled(u, 2);
    v.num_quads = 2;
    const std::string line = qv::format_vector_line(v);
    std::string spaced = line;
    spaced.insert(1, " ");  // not the writer's form: general parser
    qv::Vector fast, general;
    qv::parse_vector_line(line, fast);
    qv::parse_vector_line(spaced, general);
    expect_same(fast, v);
    expect_same(general, v);
  }
}

// Writer-form lines with a problem are still rejected with the general message.
TEST(VectorLine, FastPathNeverAcceptsBadLines) {
  qv::Vector v = filled(0x3F800000u, 1);
  const std::string line = qv::format_vector_line(v);
  auto expect_error = [](const std::string& text, const std::string& message) {
    qv::Vector out;
    try {
      qv::parse_vector_line(text, out, "f", 9);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const qv::InputError& e) {
      EXPECT_EQ(std::string(e.what()), "f:9: " + message);
    }
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = line;
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  };
  expect_error(replace("\"num_quads\":1", "\"num_quads\":2"), "num_quads is 2 but \"quads\" has 1 entry");
  expect_error(replace("\"num_quads\":1", "\"num_quads\":-1"),
               "num_quads is -1 but \"quads\" has 1 entry (a negative count needs an empty list)");
  expect_error(replace("\"0x3F800000\"", "\"0x3F8000000\""),
               "\"ray\"[0]: bad float string \"0x3F8000000\": need \"0x\" and exactly 8 hex digits");
  expect_error(replace("],\"out_init\"", ",[]],\"out_init\""), "\"quads\"[1] has 0 values, needs 10");
  for (const std::string& bad : {replace("\"num_quads\":1", "\"num_quads\":01"), line + "x", line.substr(0, line.size() - 1)}) {
    qv::Vector out;
    try {
      qv::parse_vector_line(bad, out, "f", 9);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const qv::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("f:9: malformed JSON: ", 0), 0u) << e.what();
    }
  }
}
