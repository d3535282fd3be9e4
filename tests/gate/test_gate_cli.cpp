// quadcheck gate and quadcheck identify through the built binary: a pass,
// and every fail-closed case (each must not pass, with the exit status and
// verdict documented in docs/gate.md).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../vectors/test_util.hpp"

using quadcheck::vectors::testing::read_file;
using quadcheck::vectors::testing::TempDir;
using quadcheck::vectors::testing::write_file;

namespace {

struct Ran {
  int status = -1;
  std::string out, err;
};

Ran run(const std::string& args, const TempDir& dir) {
  const std::string o = dir.file("stdout.txt"), e = dir.file("stderr.txt");
  const std::string cmd = std::string(QUADCHECK_EXE) + " " + args + " >" + o + " 2>" + e;
  const int rc = std::system(cmd.c_str());
  Ran r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(o);
  r.err = read_file(e);
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::string join(const std::vector<std::string>& ls) {
  std::string s;
  for (const auto& l : ls) s += l + "\n";
  return s;
}

class GateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    vec = dir.file("gate.jsonl");
    res = dir.file("r.jsonl");
    ASSERT_EQ(run("gen --set gate --out " + vec, dir).status, 0);
    ASSERT_EQ(run("eval --in " + vec + " --out " + res + " --profile hw-ftz", dir).status, 0);
    lines = lines_of(read_file(res));
    ASSERT_GT(lines.size(), 100u);
  }
  Ran gate(const std::string& results_text, const std::string& extra = "") {
    const std::string p = dir.file("bad.jsonl");
    write_file(p, results_text);
    return run("gate --in " + vec + " --results " + p + " --profile hw-ftz " + extra, dir);
  }
  TempDir dir;
  std::string vec, res;
  std::vector<std::string> lines;  // header + one line per result
};

TEST_F(GateCli, PassesTheModelsOwnResults) {
  const auto r = run("gate --in " + vec + " --results " + res + " --profile hw-ftz --junit " + dir.file("j.xml") +
                         " --report " + dir.file("r.md"),
                     dir);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("gate: PASS"), std::string::npos);
  EXPECT_EQ(lines_of(r.out).size(), 1u);
  const std::string junit = read_file(dir.file("j.xml"));
  EXPECT_NE(junit.find("<testcase classname=\"gate\" name=\"eps_t0\">"), std::string::npos);
  EXPECT_EQ(junit.find("<failure"), std::string::npos);
  EXPECT_NE(read_file(dir.file("r.md")).find("| eps_t0 |"), std::string::npos);
}

TEST_F(GateCli, WrongProfileFails) {
  const auto r = run("gate --in " + vec + " --results " + res + " --profile intended", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("gate: FAIL"), std::string::npos);
}

TEST_F(GateCli, OneWordChangedFailsNamingIdAndWords) {
  auto ls = lines;
  auto j = nlohmann::json::parse(ls[5]);
  const std::string id = j["id"];
  j["words"][4] = j["words"][4] == "0x00000001" ? "0x00000002" : "0x00000001";
  ls[5] = j.dump();
  const auto r = gate(join(ls), "--junit " + dir.file("j.xml") + " --report " + dir.file("r.md"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(id), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("word 4"), std::string::npos) << r.out;
  const std::string junit = read_file(dir.file("j.xml"));
  EXPECT_NE(junit.find("<failure"), std::string::npos);
  EXPECT_NE(junit.find(id), std::string::npos);
  EXPECT_NE(junit.find("reproduce: quadcheck gate"), std::string::npos);
  EXPECT_NE(read_file(dir.file("r.md")).find(id), std::string::npos);
}

TEST_F(GateCli, OtherStatusFails) {
  auto ls = lines;
  auto j = nlohmann::json::parse(ls[3]);
  j["status"] = j["status"] == "ok" ? "coefficients_missing" : "ok";
  ls[3] = j.dump();
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("status"), std::string::npos);
}

TEST_F(GateCli, BoardStatusFails) {
  auto ls = lines;
  auto j = nlohmann::json::parse(ls[3]);
  j["status"] = "board_timeout";
  ls[3] = j.dump();
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("status board_timeout"), std::string::npos) << r.out;
}

TEST_F(GateCli, UnknownStatusCannotBeJudged) {
  auto ls = lines;
  auto j = nlohmann::json::parse(ls[3]);
  j["status"] = "exploded";
  ls[3] = j.dump();
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(":4: "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("CANNOT JUDGE"), std::string::npos);
}

TEST_F(GateCli, TruncatedAtALineFails) {
  auto ls = lines;
  ls.pop_back();
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("missing"), std::string::npos) << r.out;
}

TEST_F(GateCli, LineCutInHalfCannotBeJudged) {
  auto text = join(lines);
  text.resize(text.size() - 40);
  const auto r = gate(text, "--junit " + dir.file("j.xml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("truncated last line"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(dir.file("j.xml")).good()) << "no report on bad input";
}

TEST_F(GateCli, DuplicatedIdCannotBeJudged) {
  auto ls = lines;
  ls.insert(ls.begin() + 3, ls[2]);
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("duplicate id"), std::string::npos);
}

TEST_F(GateCli, ReorderedIdsFail) {
  auto ls = lines;
  std::swap(ls[2], ls[3]);
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("out of order"), std::string::npos) << r.out;
}

TEST_F(GateCli, ExtraIdFails) {
  auto ls = lines;
  auto j = nlohmann::json::parse(ls[2]);
  j["id"] = "gate/extra/1";
  ls.push_back(j.dump());
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("extra id"), std::string::npos) << r.out;
}

TEST_F(GateCli, MissingIdFails) {
  auto ls = lines;
  ls.erase(ls.begin() + 10);
  const auto r = gate(join(ls));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("missing"), std::string::npos) << r.out;
}

TEST_F(GateCli, ResultsOfAnotherVectorFileFail) {
  // Same ids and words, but the header's digest is of another file.
  const std::string other = dir.file("other.jsonl");
  write_file(other, read_file(vec) + "\n");  // one byte more: another file
  const std::string r2 = dir.file("r2.jsonl");
  ASSERT_EQ(run("eval --in " + other + " --out " + r2 + " --profile hw-ftz", dir).status, 0);
  const auto r = run("gate --in " + vec + " --results " + r2 + " --profile hw-ftz", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("another vector file"), std::string::npos) << r.out;
  // Without a header (a board file without digest) the ids and count still decide.
  const std::string def = dir.file("default.jsonl"), rd = dir.file("rd.jsonl");
  ASSERT_EQ(run("gen --out " + def, dir).status, 0);
  ASSERT_EQ(run("eval --in " + def + " --out " + rd + " --profile hw-ftz", dir).status, 0);
  auto ls = lines_of(read_file(rd));
  ls.erase(ls.begin());
  const auto r3 = gate(join(ls));
  EXPECT_EQ(r3.status, 1);
  EXPECT_NE(r3.out.find("extra id"), std::string::npos) << r3.out;
}

TEST_F(GateCli, EmptyFileCannotBeJudged) {
  EXPECT_EQ(gate("").status, 2);
  EXPECT_EQ(gate(lines[0] + "\n").status, 2);  // a header alone
}

TEST_F(GateCli, PolicyFiles) {
  auto ls = lines;
  // a hit: move t by one ulp
  std::size_t k = 1;
  for (; k < ls.size(); ++k)
    if (nlohmann::json::parse(ls[k])["hit"] == true && nlohmann::json::parse(ls[k])["id"].get<std::string>().find("word_coef") != std::string::npos) break;
  ASSERT_LT(k, ls.size());
  auto j = nlohmann::json::parse(ls[k]);
  const std::string w0 = j["words"][0];
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(std::stoul(w0.substr(2), nullptr, 16) + 1));
  j["words"][0] = buf;
  ls[k] = j.dump();
  const std::string pol = dir.file("p.toml");
  write_file(pol, "[gate]\ncompare = \"classes\"\n[classes]\nallow = [\"rounding_only\", \"agrees_exactly\"]\n[limits]\nmax_ulps_t = 4\n");
  EXPECT_EQ(gate(join(ls), "--policy " + pol).status, 0);
  write_file(pol, "[gate]\ncompare = \"classes\"\n[classes]\nallow = [\"rounding_only\", \"agrees_exactly\"]\n[limits]\nmax_ulps_t = 0\n");
  const auto r = gate(join(ls), "--policy " + pol);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("limit 0"), std::string::npos) << r.out;
  EXPECT_EQ(gate(join(ls)).status, 1);  // the default is bitwise
  write_file(pol, "[gate]\ncompare = \"classes\"\nmax_ulp = 3\n");
  const auto bad = gate(join(lines), "--policy " + pol);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("p.toml:3: unknown key \"gate.max_ulp\""), std::string::npos) << bad.err;
  write_file(pol, "[classes]\nallow = [\"no_such_class\"]\n");
  EXPECT_EQ(gate(join(lines), "--policy " + pol).status, 2);
  write_file(pol, "[gate\n");
  EXPECT_EQ(gate(join(lines), "--policy " + pol).status, 2);
}

TEST_F(GateCli, IdentifyNamesTheProfile) {
  const auto r = run("identify --in " + vec + " --results " + res + " --out " + dir.file("id.json"), dir);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(read_file(dir.file("id.json")));
  bool has = false;
  for (const auto& m : j["matches"]) has = has || m == "hw-ftz";
  EXPECT_TRUE(has) << j.dump();
  for (const auto& m : j["matches"]) EXPECT_NE(m, "hw-ftz-float-eps");
  // One word changed: nothing matches; the nearest is still hw-ftz's behaviour.
  auto ls = lines;
  auto w = nlohmann::json::parse(ls[5]);
  w["words"][1] = w["words"][1] == "0x00000001" ? "0x00000002" : "0x00000001";
  ls[5] = w.dump();
  write_file(dir.file("bad.jsonl"), join(ls));
  const auto r2 = run("identify --in " + vec + " --results " + dir.file("bad.jsonl") + " --out " + dir.file("id2.json"), dir);
  EXPECT_EQ(r2.status, 1);
  const auto j2 = nlohmann::json::parse(read_file(dir.file("id2.json")));
  EXPECT_TRUE(j2["matches"].empty());
  EXPECT_EQ(j2["nearest"]["mismatches"], 1);
  EXPECT_FALSE(j2["options"].empty());
  EXPECT_GT(j2["options"][0]["separating_vectors"].get<int>(), 0);
}

}  // namespace
