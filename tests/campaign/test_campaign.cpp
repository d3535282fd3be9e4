// The main job end to end: `quadcheck campaign` on the default set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <unistd.h>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/reports/picture.hpp"
#include "quadcheck/vectors/io.hpp"

namespace fs = std::filesystem;
namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("quadcheck-campaign-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(QUADCHECK_BIN) + " " + args + " >" + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::map<std::string, qv::Result> read_results(const fs::path& p) {
  std::map<std::string, qv::Result> m;
  qv::ResultReader r(p.string());
  qv::Result x;
  while (r.next(x)) m[x.id] = x;
  return m;
}

class Campaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_dir("default");
    rc_ = run("campaign --out-dir " + dir_.string(), dir_.string() + ".log");
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    fs::remove(dir_.string() + ".log");
  }
  static fs::path dir_;
  static int rc_;
};
fs::path Campaign::dir_;
int Campaign::rc_ = -1;

TEST_F(Campaign, RunsAndWritesOneResultFilePerPreset) {
  ASSERT_EQ(rc_, 0) << slurp(dir_.string() + ".log");
  EXPECT_TRUE(fs::exists(dir_ / "vectors.jsonl"));
  EXPECT_TRUE(fs::exists(dir_ / "summary.json"));
  const std::string out = slurp(dir_.string() + ".log");
  for (const auto& p : core::kPresets) {
    EXPECT_TRUE(fs::exists(dir_ / ("results-" + std::string(p.name) + ".jsonl"))) << p.name;
    EXPECT_NE(out.find(std::string(p.name)), std::string::npos) << "table lacks " << p.name;
  }
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// Every vector of the set has a result under every profile, in the same order.
TEST_F(Campaign, EveryVectorHasAResultPerProfile) {
  ASSERT_EQ(rc_, 0);
  std::size_t vectors = 0;
  {
    qv::VectorReader r((dir_ / "vectors.jsonl").string());
    qv::Vector v;
    while (r.next(v)) ++vectors;
  }
  ASSERT_GT(vectors, 1000u);
  for (const auto& p : core::kPresets)
    EXPECT_EQ(read_results(dir_ / ("results-" + std::string(p.name) + ".jsonl")).size(), vectors) << p.name;
}

// lp64-odd differs from intended only by the read's sign flip: words 0-3 and
// 7 identical, each normal word the sign-flipped one (a NaN stays a NaN).
// A flipped zero is -0, another encoding, so every hit differs: the summary's
// count of differing vectors is the number of hits. Derived from the read's
// definition (invsqrt.hpp), not from running the model.
TEST_F(Campaign, OddReadFlipsExactlyTheNormalOfEveryHit) {
  ASSERT_EQ(rc_, 0);
  const auto base = read_results(dir_ / "results-intended.jsonl");
  const auto odd = read_results(dir_ / "results-lp64-odd.jsonl");
  std::uint64_t hits = 0;
  for (const auto& [id, b] : base) {
    const auto& o = odd.at(id);
    const bool hit = core::is_hit(b.words) && b.status == core::Status::kOk;
    for (std::size_t w : {0u, 1u, 2u, 3u, 7u})
      EXPECT_EQ(core::bits(o.words[w]), core::bits(b.words[w])) << id << " word " << w;
    for (std::size_t w : {4u, 5u, 6u}) {
      if (!hit) {
        EXPECT_EQ(core::bits(o.words[w]), core::bits(b.words[w])) << id << " word " << w;
      } else if (core::is_nan(b.words[w])) {
        EXPECT_TRUE(core::is_nan(o.words[w])) << id << " word " << w;
      } else {
        EXPECT_EQ(core::bits(o.words[w]), core::bits(b.words[w]) ^ core::kSignBit) << id << " word " << w;
      }
    }
    hits += hit;
  }
  const auto summary = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  bool found = false;
  for (const auto& p : summary) {
    if (p["profile"] == "lp64-odd") {
      EXPECT_EQ(p["vectors_differ"].get<std::uint64_t>(), hits);
      EXPECT_EQ(p["hits"].get<std::uint64_t>(), hits);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

// One picture per camera scene (drawn by matplotlib from pictures-PROFILE.json),
// one cell per ray of the scene in its data.
TEST_F(Campaign, DrawsEveryCameraScene) {
  ASSERT_EQ(rc_, 0);
  std::map<std::string, std::size_t> rays;  // scene -> rays in the vector file
  {
    qv::VectorReader r((dir_ / "vectors.jsonl").string());
    qv::Vector v;
    while (r.next(v))
      if (const auto p = quadcheck::reports::parse_pixel_id(v.id)) ++rays[p->scene];
  }
  ASSERT_FALSE(rays.empty());
  const auto data = nlohmann::json::parse(slurp(dir_ / "pictures-intended.json"));
  ASSERT_EQ(data["scenes"].size(), rays.size());
  for (const auto& sc : data["scenes"]) {
    const std::string scene = sc["name"];
    EXPECT_EQ(sc["pixels"].size(), rays[scene]) << scene;
    const fs::path svg = dir_ / ("picture-" + scene + "-intended.svg");
    EXPECT_EQ(sc["file"], svg.filename().string());
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string text = slurp(svg);
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("</svg>"), std::string::npos);
  }
}

TEST(PictureIds, ParsesOnlyPixelIds) {
  const auto p = quadcheck::reports::parse_pixel_id("scene-a/r03c17");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->scene, "scene-a");
  EXPECT_EQ(p->row, 3);
  EXPECT_EQ(p->col, 17);
  EXPECT_EQ(quadcheck::reports::parse_pixel_id("a/b/r1c2")->scene, "a/b");
  for (const char* bad : {"r01c02", "scene/r01", "scene/x01c02", "scene/r01c", "scene/rc02", "scene/r-1c02",
                          "scene/r01c02x", "/r01c02"})
    EXPECT_FALSE(quadcheck::reports::parse_pixel_id(bad).has_value()) << bad;
}

TEST(CampaignInput, MissingVectorFileIsBadInputAndLeavesNoResults) {
  const fs::path d = fresh_dir("missing");
  const fs::path log = d.string() + ".log";
  EXPECT_EQ(run("campaign --out-dir " + d.string() + " --in /nonexistent/v.jsonl", log), 2);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find("/nonexistent/v.jsonl"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  for (const auto& p : core::kPresets)
    EXPECT_FALSE(fs::exists(d / ("results-" + std::string(p.name) + ".jsonl")));
  fs::remove_all(d);
  fs::remove(log);
}

}  // namespace
