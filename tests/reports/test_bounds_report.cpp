// The error-bound report (reports/tightness.hpp, `quadcheck bounds`):
//  * the tally: ratios, exact and unbounded fields, violations, quantiles;
//  * the command on two families under both bound methods: every bound holds
//    (exit 0, violations 0), every median ratio is >= 1 (a bound below the
//    error would be a violation), the enclosure's medians are within 1e-6 of 1
//    on the sphere (docs/error-analysis.md), the running ones above;
//  * bad input: exit 2, one line, no report file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/reports/tightness.hpp"

namespace quadcheck::reports {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

TEST(Tightness, TalliesRatiosExactUnboundedAndViolations) {
  TightnessReport r({"x", "y"});
  r.add_vector("f", false);
  r.add_vector("f", true);
  r.add("f", 0, 2.0, 1.0, true);   // ratio 2
  r.add("f", 0, 3.0, 1.0, true);   // ratio 3
  r.add("f", 0, 1.0, 0.0, true);   // exact
  r.add("f", 0, std::numeric_limits<double>::infinity(), 5.0, true);  // unbounded
  r.add("f", 1, 1.0, 2.0, false);  // a violation
  EXPECT_EQ(r.violations(), 1u);
  const json j = json::parse(r.json());
  ASSERT_EQ(j["families"].size(), 1u);
  const json& f = j["families"][0];
  EXPECT_EQ(f["vectors"], 2);
  EXPECT_EQ(f["at_risk"], 1);
  const json& x = f["fields"]["x"];
  EXPECT_EQ(x["checked"], 4);
  EXPECT_EQ(x["samples"], 2);
  EXPECT_EQ(x["exact"], 1);
  EXPECT_EQ(x["unbounded"], 1);
  EXPECT_EQ(x["median"], 2.0);
  EXPECT_EQ(x["max"], 3.0);
  EXPECT_EQ(f["fields"]["y"]["violated"], 1);
  EXPECT_NE(r.table().find("f "), std::string::npos);
  EXPECT_EQ(r.vectors("f"), 2u);
  EXPECT_EQ(r.at_risk("f"), 1u);
  EXPECT_EQ(r.vectors("g"), 0u);
  ASSERT_NE(r.cell("f", 0), nullptr);
  EXPECT_EQ(r.cell("f", 0)->ratios.size(), 2u);
  EXPECT_EQ(r.cell("g", 0), nullptr);
  // Merging two tallies adds them up.
  TightnessReport other({"x", "y"});
  other.add_vector("f", true);
  other.add("f", 0, 4.0, 1.0, true);
  r.merge(other);
  EXPECT_EQ(r.vectors("f"), 3u);
  EXPECT_EQ(r.at_risk("f"), 2u);
  EXPECT_EQ(r.cell("f", 0)->ratios.size(), 3u);
  EXPECT_EQ(quantile(r.cell("f", 0)->ratios, 1.0), 4.0);
  EXPECT_THROW(r.merge(TightnessReport({"x"})), std::invalid_argument);
}

TEST(Tightness, QuantileByNearestRank) {
  EXPECT_EQ(quantile({5, 1, 4, 2, 3}, 0.5), 3);
  EXPECT_EQ(quantile({5, 1, 4, 2, 3}, 1.0), 5);
  EXPECT_EQ(quantile({5, 1, 4, 2, 3}, 0.0), 1);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

struct Proc {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class BoundsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("qc-bounds-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Proc run(const std::string& args) {
    const fs::path out = dir_ / ".out", err = dir_ / ".err";
    const std::string cmd = std::string("'") + QUADCHECK_EXE + "' bounds " + args + " >'" + out.string() + "' 2>'" +
                            err.string() + "'";
    Proc p;
    const int rc = std::system(cmd.c_str());
    p.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    p.out = slurp(out);
    p.err = slurp(err);
    return p;
  }
  fs::path dir_;
};

TEST_F(BoundsCli, BothMethodsHoldOnTwoFamilies) {
  for (const char* method : {"enclosure", "running"}) {
    SCOPED_TRACE(method);
    const fs::path rep = dir_ / (std::string(method) + ".json");
    const Proc p = run(std::string("--family sphere --family cone --rays grazing --count 300 --bound-method ") + method +
                       " --out '" + rep.string() + "'");
    ASSERT_EQ(p.status, 0) << p.err;
    EXPECT_NE(p.out.find("violations: 0"), std::string::npos) << p.out;
    const json j = json::parse(slurp(rep));
    EXPECT_EQ(j["violations"], 0);
    ASSERT_EQ(j["families"].size(), 2u);
    EXPECT_EQ(j["families"][0]["family"], "sphere");
    EXPECT_EQ(j["families"][1]["family"], "cone");
    int medians = 0;
    for (const json& f : j["families"])
      for (const auto& [field, c] : f["fields"].items()) {
        if (!c["median"].is_number()) continue;
        ++medians;
        EXPECT_GE(c["median"].get<double>(), 1.0) << f["family"] << " " << field;
        if (std::string(method) == "enclosure" && f["family"] == "sphere") {
          EXPECT_LT(c["median"].get<double>(), 1.0 + 1e-6) << field;
        }
      }
    EXPECT_GT(medians, 10);
    if (std::string(method) == "running") {
      // The running analysis adds magnitudes: above the error at the median for t.
      EXPECT_GT(j["families"][0]["fields"]["t"]["median"].get<double>(), 1.5);
    }
  }
}

TEST_F(BoundsCli, BadInputIsOneLineAndNoReport) {
  const fs::path rep = dir_ / "r.json";
  for (const std::string args : {"--family nope", "--count 0", "--bound-method exact", "--profile read=none",
                                 "--quads-per-vector 51"}) {
    SCOPED_TRACE(args);
    const Proc p = run(args + " --out '" + rep.string() + "'");
    EXPECT_EQ(p.status, 2);
    EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p.err;
    EXPECT_FALSE(fs::exists(rep));
  }
}

}  // namespace
}  // namespace quadcheck::reports
