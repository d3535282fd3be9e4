// quadcheck eval on the batch core: result files byte-identical to the
// scalar engine's, whatever --threads, with or without skipping (--no-skip);
// bad --engine and --threads refused.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "../vectors/test_util.hpp"

namespace {

using quadcheck::vectors::testing::read_file;
using quadcheck::vectors::testing::TempDir;

int run_qc(const TempDir& dir, const std::string& args, std::string* err = nullptr) {
  const std::string e = dir.file("stderr.txt");
  const std::string cmd = "SOURCE_DATE_EPOCH=0 '" + std::string(QUADCHECK_EXE) + "' " + args + " >/dev/null 2>'" + e + "'";
  const int rc = std::system(cmd.c_str());
  if (err) *err = read_file(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(EvalBatch, ByteIdenticalToScalarUnderEveryPresetAndThreads) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl");
  ASSERT_EQ(run_qc(dir, "gen --out '" + v + "'"), 0);
  for (const char* p : {"intended", "csim-lp64", "lp64-odd", "hw-ftz", "hw-ftz-float-eps"}) {
    const std::string s = dir.file("s.jsonl"), b1 = dir.file("b1.jsonl"), b3 = dir.file("b3.jsonl");
    const std::string common = "eval --in '" + v + "' --profile " + p;
    ASSERT_EQ(run_qc(dir, common + " --engine scalar --out '" + s + "'"), 0);
    ASSERT_EQ(run_qc(dir, common + " --out '" + b1 + "'"), 0);  // batch is the default
    ASSERT_EQ(run_qc(dir, common + " --engine batch --threads 3 --out '" + b3 + "'"), 0);
    const std::string ns = dir.file("ns.jsonl");
    ASSERT_EQ(run_qc(dir, common + " --no-skip --out '" + ns + "'"), 0);
    const std::string scalar = read_file(s);
    EXPECT_GT(scalar.size(), 100000u);
    EXPECT_TRUE(read_file(b1) == scalar) << p << ": batch differs from scalar";
    EXPECT_TRUE(read_file(b3) == scalar) << p << ": batch on 3 threads differs from scalar";
    EXPECT_TRUE(read_file(ns) == scalar) << p << ": batch without skipping differs from scalar";
  }
}

TEST(EvalBatch, BadEngineOrThreadsExitTwoWithNoOutput) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), o = dir.file("o.jsonl");
  ASSERT_EQ(run_qc(dir, "gen --out '" + v + "'"), 0);
  std::string err;
  EXPECT_EQ(run_qc(dir, "eval --in '" + v + "' --out '" + o + "' --engine simd", &err), 2);
  EXPECT_EQ(err, "quadcheck eval: unknown --engine \"simd\" (batch or scalar)\n");
  EXPECT_EQ(run_qc(dir, "eval --in '" + v + "' --out '" + o + "' --threads 0", &err), 2);
  EXPECT_NE(err.find("--threads"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(o));
}
