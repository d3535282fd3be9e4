// The generators: deterministic for a seed, different between seeds, and the
// default set has what it promises.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"

namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;
using core::bits;

namespace {

std::vector<qv::Vector> generate(std::uint64_t seed) {
  const qv::Family* f = qv::find_family("default");
  EXPECT_NE(f, nullptr);
  std::vector<qv::Vector> out;
  qv::GenOptions opt;
  opt.seed = seed;
  f->generate(opt, [&](const qv::Vector& v) { out.push_back(v); });
  return out;
}

std::map<std::string, std::string> lines_by_id(const std::vector<qv::Vector>& vs) {
  std::map<std::string, std::string> m;
  for (const auto& v : vs) m[v.id] = qv::format_vector_line(v);
  return m;
}

bool starts(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST(Generate, RegistryHasTheDefaultFirst) {
  ASSERT_FALSE(qv::families().empty());
  EXPECT_EQ(qv::families()[0].name, "default");
  EXPECT_EQ(qv::find_family("nope"), nullptr);
}

TEST(Generate, SphereCoefficients) {
  // (x-1)^2 + (y-2)^2 + (z-3)^2 - 4: a=e=h=1, d=-1, g=-2, i=-3, j=1+4+9-4=10.
  const auto c = qv::sphere(1, 2, 3, 2);
  const float want[10] = {1, 0, 0, -1, 1, 0, -2, 1, -3, 10};
  for (std::size_t k = 0; k < 10; ++k) EXPECT_EQ(bits(c[k]), bits(want[k])) << k;
}

TEST(Generate, DeterministicForASeedDifferentBetweenSeeds) {
  const auto a = lines_by_id(generate(7));
  const auto b = lines_by_id(generate(7));
  const auto c = lines_by_id(generate(8));
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), c.size());
  std::size_t differ = 0;
  for (const auto& [id, line] : a) {
    ASSERT_TRUE(c.count(id)) << id;
    const bool same = c.at(id) == line;
    if (!same) ++differ;
    // The fixed parts do not depend on the seed.
    if (starts(id, "scene-a") || starts(id, "special/") || starts(id, "edge/")) {
      EXPECT_TRUE(same) << id;
    }
    // The random ones all do (a collision is astronomically unlikely).
    if (starts(id, "random/") || starts(id, "bits/")) {
      EXPECT_FALSE(same) << id;
    }
  }
  EXPECT_GT(differ, 1500u);
}

TEST(Generate, DefaultSetContents) {
  const auto vs = generate(1);
  EXPECT_GE(vs.size(), 2000u);
  EXPECT_LE(vs.size(), 10000u);
  std::set<std::string> ids;
  std::set<std::int32_t> counts;
  std::size_t scene_a = 0;
  for (const auto& v : vs) {
    EXPECT_TRUE(ids.insert(v.id).second) << "duplicate " << v.id;
    counts.insert(v.num_quads);
    if (v.num_quads >= 0) {
      EXPECT_EQ(v.quads.size(), static_cast<std::size_t>(v.num_quads)) << v.id;
    } else {
      EXPECT_TRUE(v.quads.empty()) << v.id;
    }
    // Round trip through the file format, bit for bit.
    qv::Vector back;
    const std::string line = qv::format_vector_line(v);
    qv::parse_vector_line(line, back);
    EXPECT_EQ(qv::format_vector_line(back), line);
    if (starts(v.id, "scene-a/")) {
      ++scene_a;
      // The eye, and normalised directions (to float rounding).
      EXPECT_EQ(bits(v.ray.origin[1]), bits(0.5F));
      EXPECT_EQ(bits(v.ray.origin[2]), bits(-6.0F));
      const double d0 = v.ray.direction[0], d1 = v.ray.direction[1], d2 = v.ray.direction[2];
      EXPECT_NEAR(std::sqrt(d0 * d0 + d1 * d1 + d2 * d2), 1.0, 1e-6) << v.id;
    }
  }
  EXPECT_EQ(scene_a, 400u);  // 20 x 20 pixels
  for (const std::int32_t n : {0, 1, 50, 51, -1}) EXPECT_TRUE(counts.count(n)) << n;
}

TEST(Generate, SpecialValuesAreWhereTheIdSays) {
  const auto vs = generate(1);
  std::map<std::string, const qv::Vector*> by_id;
  for (const auto& v : vs) by_id[v.id] = &v;
  ASSERT_TRUE(by_id.count("special/ray.px=0x7FC12345"));
  EXPECT_EQ(bits(by_id["special/ray.px=0x7FC12345"]->ray.origin[0]), 0x7FC12345u);
  ASSERT_TRUE(by_id.count("special/ray.dz=0x80000001"));
  EXPECT_EQ(bits(by_id["special/ray.dz=0x80000001"]->ray.direction[2]), 0x80000001u);
  ASSERT_TRUE(by_id.count("special/quad.j=0x7F800001"));
  EXPECT_EQ(bits(by_id["special/quad.j=0x7F800001"]->quads[0][9]), 0x7F800001u);
  ASSERT_TRUE(by_id.count("edge/count-0"));
  EXPECT_NE(bits(by_id["edge/count-0"]->out_init[1]), 0u);
}

// The centre pixels of the fixed scene look at sphere 0 (centre at the
// origin, radius 1): from the eye (0, 0.5, -6) the ray through pixel
// (row 9, col 10) reaches z = 0 at about (0.2, 0.7), inside the sphere, and
// nothing else is in front of it (the floor is a plane, A = 0, never hit).
TEST(Generate, SceneCentreHitsTheFirstSphere) {
  const auto vs = generate(1);
  for (const auto& v : vs) {
    if (v.id != "scene-a/r09c10" && v.id != "scene-a/r10c10") continue;
    const core::Output o = core::evaluate(v.input());
    EXPECT_TRUE(o.hit()) << v.id;
    EXPECT_EQ(bits(o.words[core::layout::kOutIndex]), bits(0.0F)) << v.id;
  }
}
