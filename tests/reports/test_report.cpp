// quadcheck report end to end: a small campaign's folder, the three forms of
// the report, the reproducing commands, bad input, and a missing plotting
// library failing loudly.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/reports/conditioning.hpp"
#include "quadcheck/vectors/io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const std::string kExe = QUADCHECK_EXE;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("quadcheck-report-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The campaign folder the ctest fixture report_campaign made (it writes its
// report as its last step); tests only read it.
class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = QUADCHECK_REPORT_CAMPAIGN;
    rc_ = fs::exists(dir_ / "report" / "report.json") ? 0 : 1;
  }
  fs::path dir_;
  int rc_ = -1;
};

TEST_F(Report, CampaignWritesTheReportInThreeForms) {
  ASSERT_EQ(rc_, 0) << "no campaign report in " << dir_;
  const fs::path r = dir_ / "report";
  for (const char* f : {"index.html", "report.md", "report.json", "plot-data.json"}) EXPECT_TRUE(fs::exists(r / f)) << f;
  const json j = json::parse(slurp(r / "report.json"));
  for (const char* k : {"provenance", "class_counts", "error_distribution", "error_vs_bound", "conditioning", "invsqrt",
                        "profile_differences", "worst_vectors", "plots"})
    EXPECT_TRUE(j.contains(k)) << k;
  // Every plot named exists, is a PNG, and is referenced by both text forms.
  const std::string html = slurp(r / "index.html"), md = slurp(r / "report.md");
  ASSERT_GE(j["plots"].size(), 6u);
  for (const auto& p : j["plots"]) {
    const std::string name = p.get<std::string>();
    EXPECT_EQ(slurp(r / name).substr(1, 3), "PNG") << name;
    EXPECT_NE(html.find("src=\"" + name + "\""), std::string::npos) << name;
    EXPECT_NE(md.find("](" + name + ")"), std::string::npos) << name;
  }
  // Class counts per profile add up to the vectors of the set.
  const std::uint64_t n = j["provenance"]["vectors"]["count"].get<std::uint64_t>();
  ASSERT_EQ(j["class_counts"].size(), 5u);
  for (const auto& p : j["class_counts"]) {
    std::uint64_t sum = 0;
    for (const auto& [k, c] : p["classes"].items()) sum += c.get<std::uint64_t>();
    EXPECT_EQ(sum, n) << p["profile"];
  }
  // Every error is within its bound (the bound is rigorous) and the fit of t
  // error against the grazing angle falls, as the error analysis says.
  EXPECT_EQ(j["error_vs_bound"]["within_bound"], j["error_vs_bound"]["points"]);
  EXPECT_GT(j["error_vs_bound"]["points"].get<std::uint64_t>(), 1000u);
  bool grazing = false;
  for (const auto& f : j["conditioning"]["fits"])
    if (f["measure"] == "sin_grazing" && f["field"] == "t") {
      grazing = true;
      EXPECT_GT(f["error"]["n"].get<std::uint64_t>(), 1000u);
      EXPECT_LT(f["error"]["slope"].get<double>(), 0.0);
    }
  EXPECT_TRUE(grazing);
  // The kernel's inverse square root: one Newton step leaves about 1.75e-3.
  EXPECT_NEAR(std::fabs(j["invsqrt"]["worst_relative"].get<double>()), 1.75e-3, 0.05e-3);
  // lp64-odd reverses every hit's normal.
  for (const auto& d : j["profile_differences"])
    if (d["profile"] == "lp64-odd") {
      EXPECT_GT(d["class_differs"].get<std::uint64_t>(), 1000u);
    }
}

TEST_F(Report, WorstVectorCommandReproducesItsJudgement) {
  ASSERT_EQ(rc_, 0);
  const json j = json::parse(slurp(dir_ / "report" / "report.json"));
  const auto& w = j["worst_vectors"]["vectors"];
  ASSERT_FALSE(w.empty());
  const fs::path run = fresh("reproduce");
  std::string cmd = w[0]["command"].get<std::string>();
  // The command names `quadcheck`; here it is the build's.
  for (std::size_t at = cmd.find("quadcheck "); at != std::string::npos; at = cmd.find("quadcheck ", at + kExe.size()))
    if (at == 0 || cmd[at - 1] == ' ') cmd.replace(at, 9, kExe);
  {
    std::ofstream script(run / "reproduce.sh");
    script << cmd << "\n";
  }
  ASSERT_EQ(sh("cd " + run.string() + " && bash reproduce.sh >log.txt 2>&1"), 0) << cmd << slurp(run / "log.txt");
  std::ifstream in(run / "one-judgement.jsonl");
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);
  const json one = json::parse(line);
  EXPECT_EQ(one["id"], w[0]["id"]);
  EXPECT_EQ(one["class"], w[0]["class"]);
  EXPECT_DOUBLE_EQ(one["vs_exact"]["max_bits"].get<double>(), w[0]["max_bits"].get<double>());
}

TEST_F(Report, NamedFilesGiveTheSameCounts) {
  ASSERT_EQ(rc_, 0);
  const fs::path out = fresh("named");
  ASSERT_EQ(sh(kExe + " report --vectors " + (dir_ / "vectors.jsonl").string() + " --judgements " +
               (dir_ / "judgements-hw-ftz.jsonl").string() + " -o " + out.string() + " >/dev/null"),
            0);
  const json a = json::parse(slurp(out / "report.json"));
  const json b = json::parse(slurp(dir_ / "report" / "report.json"));
  ASSERT_EQ(a["class_counts"].size(), 1u);
  for (const auto& p : b["class_counts"])
    if (p["profile"] == "hw-ftz") {
      EXPECT_EQ(a["class_counts"][0]["classes"], p["classes"]);
    }
}

TEST_F(Report, BadJudgementFileIsOneLineAndWritesNothing) {
  ASSERT_EQ(rc_, 0);
  const fs::path d = fresh("bad");
  // The judgements of the vectors in another order: line 3 names the wrong id.
  {
    std::ifstream in(dir_ / "judgements-intended.jsonl");
    std::ofstream out(d / "j.jsonl");
    std::string h, l1, l2;
    std::getline(in, h);
    std::getline(in, l1);
    std::getline(in, l2);
    out << h << "\n" << l2 << "\n" << l1 << "\n";
  }
  const fs::path log = d / "log.txt";
  EXPECT_EQ(sh(kExe + " report -i " + (dir_ / "vectors.jsonl").string() + " -j " + (d / "j.jsonl").string() +
               " -o " + (d / "out").string() + " 2>" + log.string()),
            2);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find((d / "j.jsonl").string() + ":2:"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_FALSE(fs::exists(d / "out" / "index.html"));
  EXPECT_FALSE(fs::exists(d / "out" / "plot-data.json"));
}

TEST_F(Report, MissingPlottingLibraryFailsLoudly) {
  ASSERT_EQ(rc_, 0);
  const fs::path d = fresh("nopython");
  const fs::path log = d / "log.txt";
  EXPECT_EQ(sh("QUADCHECK_PYTHON=/nonexistent/python3 " + kExe + " report -c " + dir_.string() + " -o " +
               (d / "out").string() + " 2>" + log.string()),
            2);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find("python3-matplotlib"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(d / "out" / "index.html"));
  EXPECT_FALSE(fs::exists(d / "out" / "plot-data.json"));
}

// The conditioning measures on a unit sphere: a ray through the centre meets
// it head on, a ray at height h grazes it with sin = sqrt(1 - h^2).
TEST(Conditioning, SphereAnglesAndDistance) {
  const float sphere[10] = {1, 0, 0, 0, 1, 0, 0, 1, 0, -1};
  quadcheck::core::Ray ray{{-3.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}};
  auto c = quadcheck::reports::conditioning(ray, sphere);
  ASSERT_TRUE(c.hit);
  EXPECT_DOUBLE_EQ(c.t, 2.0);
  EXPECT_DOUBLE_EQ(c.sin_grazing, 1.0);
  EXPECT_DOUBLE_EQ(c.distance, 2.0);
  EXPECT_DOUBLE_EQ(c.abs_a, 1.0);
  ray.origin[1] = 0.6F;
  c = quadcheck::reports::conditioning(ray, sphere);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.sin_grazing, std::sqrt(1.0 - 0.6 * 0.6), 1e-7);
  // Tangent: a double root, |disc| / B^2 = 0.
  ray.origin[1] = 1.0F;
  c = quadcheck::reports::conditioning(ray, sphere);
  EXPECT_EQ(c.double_root, 0.0);
  // Beyond: no hit.
  ray.origin[1] = 1.5F;
  EXPECT_FALSE(quadcheck::reports::conditioning(ray, sphere).hit);
}

}  // namespace
