// quadcheck gen and eval end to end, through the built binary.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/vectors/io.hpp"
#include "test_util.hpp"

namespace qv = quadcheck::vectors;
using quadcheck::core::bits;
using qv::testing::read_file;
using qv::testing::TempDir;
using qv::testing::write_file;

namespace {

struct Proc {
  int status = -1;
  std::string out, err;
};

// Runs the quadcheck binary with `args` (already shell-quoted where needed).
Proc run_qc(const TempDir& dir, const std::string& args, const std::string& env = "") {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = env + " '" + std::string(QUADCHECK_EXE) + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int rc = std::system(cmd.c_str());
  Proc r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// The unit sphere at the origin, as a vector line with decimal numbers.
std::string sphere_vector(const std::string& id, const std::string& ray, const std::string& extra = "") {
  return R"({"id":")" + id + R"(","num_quads":1,"ray":)" + ray + R"(,"quads":[[1,0,0,0,1,0,0,1,0,-1]])" + extra + "}\n";
}

}  // namespace

TEST(Cli, EvalSphereHitAndMiss) {
  TempDir dir;
  const std::string in = dir.file("v.jsonl"), out = dir.file("r.jsonl");
  write_file(in, sphere_vector("hit", "[0,0,-5,0,0,1]") +
                     sphere_vector("miss", "[0,0,-5,0,1,0]", R"(,"out_init":[9,1,2,3,4,5,6,"0x7FC12345"])"));
  const Proc r = run_qc(dir, "eval --in '" + in + "' --out '" + out + "' --backend core");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  qv::ResultReader rr(out);
  ASSERT_TRUE(rr.provenance().has_value());
  EXPECT_EQ(rr.provenance()->kind, "results");
  qv::Result res;
  // Hit: A = 1, B = 2*(h*pz*dz) = -10, C = 25 - 1 = 24, disc = 4, t0 = (10 - 2)/2 = 4.
  ASSERT_TRUE(rr.next(res));
  EXPECT_EQ(res.id, "hit");
  EXPECT_EQ(res.status, quadcheck::core::Status::kOk);
  EXPECT_EQ(res.backend, "core");
  EXPECT_EQ(res.profile, "intended");
  EXPECT_EQ(bits(res.words[0]), 0x40800000u);  // t = 4
  EXPECT_EQ(bits(res.words[1]), 0x00000000u);  // point (0, 0, -1)
  EXPECT_EQ(bits(res.words[2]), 0x00000000u);
  EXPECT_EQ(bits(res.words[3]), 0xBF800000u);
  EXPECT_EQ(bits(res.words[4]), 0x00000000u);  // normal x: 0 * invsqrt(1)
  EXPECT_NE(bits(res.words[6]) & 0x80000000u, 0u);  // normal z negative
  EXPECT_EQ(bits(res.words[7]), 0x00000000u);  // index 0
  // Miss: B = 0, disc = -96 < 0; word 0 is -1, words 1-7 keep out_init.
  ASSERT_TRUE(rr.next(res));
  EXPECT_EQ(res.id, "miss");
  EXPECT_EQ(bits(res.words[0]), 0xBF800000u);
  EXPECT_EQ(bits(res.words[1]), 0x3F800000u);
  EXPECT_EQ(bits(res.words[6]), 0x40C00000u);
  EXPECT_EQ(bits(res.words[7]), 0x7FC12345u);
  EXPECT_FALSE(rr.next(res));
  const std::string text = read_file(out);
  EXPECT_NE(text.find(R"("hit":true,"t":4,"point":[0,0,-1])"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("hit":false,"t":-1,"point":[1,2,3],"normal":[4,5,6],"index":-1})"), std::string::npos) << text;
  EXPECT_EQ(dir.list(), (std::vector<std::string>{"r.jsonl", "v.jsonl"}));
}

TEST(Cli, EvalProfileAndStatus) {
  TempDir dir;
  const std::string in = dir.file("v.jsonl"), out = dir.file("r.jsonl");
  write_file(in, sphere_vector("a", "[0,0,-5,0,0,1]") +
                     R"({"id":"neg","num_quads":-1,"ray":[0,0,0,0,0,1],"quads":[]})" "\n");
  const Proc r = run_qc(dir, "eval -i '" + in + "' -o '" + out + "' --profile intended,sub=ftz");
  ASSERT_EQ(r.status, 0) << r.err;
  qv::ResultReader rr(out);
  qv::Result res;
  ASSERT_TRUE(rr.next(res));
  EXPECT_EQ(res.profile, "read=int32,sub=ftz,nan=x86,eps=double");
  ASSERT_TRUE(rr.next(res));
  EXPECT_EQ(res.status, quadcheck::core::Status::kCountNegative);
  EXPECT_EQ(bits(res.words[0]), 0xBF800000u);
}

TEST(Cli, EvalBadInputExitsTwoWithOneLineAndNoOutput) {
  TempDir dir;
  const std::string in = dir.file("v.jsonl"), out = dir.file("r.jsonl");
  write_file(in, sphere_vector("a", "[0,0,-5,0,0,1]") + sphere_vector("b", "[0,0,-5,0,0,1]") +
                     sphere_vector("c", "[0,0,-5,0,0]"));
  const Proc r = run_qc(dir, "eval --in '" + in + "' --out '" + out + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, in + ":3: \"ray\" has 5 values, needs 6\n");
  EXPECT_EQ(dir.list(), std::vector<std::string>{"v.jsonl"});  // no result file, no temporary

  const Proc missing = run_qc(dir, "eval --in '" + dir.file("none.jsonl") + "' --out '" + out + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, dir.file("none.jsonl") + ":0: cannot open: No such file or directory\n");
  EXPECT_EQ(dir.list(), std::vector<std::string>{"v.jsonl"});
}

TEST(Cli, EvalBadProfileOrBackend) {
  TempDir dir;
  const std::string in = dir.file("v.jsonl"), out = dir.file("r.jsonl");
  write_file(in, sphere_vector("a", "[0,0,-5,0,0,1]"));
  const Proc p = run_qc(dir, "eval --in '" + in + "' --out '" + out + "' --profile hw-fast");
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err, "quadcheck eval: bad --profile \"hw-fast\" (see --help)\n");
  const Proc b = run_qc(dir, "eval --in '" + in + "' --out '" + out + "' --backend fpga");
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(b.err, "quadcheck eval: unknown backend \"fpga\"\n");
  const Proc m = run_qc(dir, "eval --in '" + in + "'");  // --out missing: a CLI11 error
  EXPECT_EQ(m.status, 2);
  EXPECT_EQ(dir.list(), std::vector<std::string>{"v.jsonl"});
}

TEST(Cli, EvalHelpListsPresetsAndBackends) {
  TempDir dir;
  const Proc h = run_qc(dir, "eval --help");
  EXPECT_EQ(h.status, 0);
  for (const char* s : {"--in", "--out", "--backend", "--profile", "core"})
    EXPECT_NE(h.out.find(s), std::string::npos) << s;
  for (const auto& p : quadcheck::core::kPresets)
    EXPECT_NE(h.out.find("\n  " + std::string(p.name) + ": "), std::string::npos) << p.name;
}

TEST(Cli, GenIsReproducibleAndEvaluates) {
  TempDir dir;
  const std::string a = dir.file("a.jsonl"), b = dir.file("b.jsonl"), c = dir.file("c.jsonl");
  const std::string env = "SOURCE_DATE_EPOCH=0";
  ASSERT_EQ(run_qc(dir, "gen --out '" + a + "' --seed 5", env).status, 0);
  ASSERT_EQ(run_qc(dir, "gen --out '" + b + "' --seed 5", env).status, 0);
  ASSERT_EQ(run_qc(dir, "gen --out '" + c + "' --seed 6", env).status, 0);
  const std::string ta = read_file(a);
  EXPECT_EQ(ta, read_file(b));
  EXPECT_NE(ta, read_file(c));
  EXPECT_EQ(ta.rfind(R"({"quadcheck":{"kind":"vectors","generator":"default","seed":5,)", 0), 0u);
  EXPECT_NE(ta.find(R"("date":"1970-01-01T00:00:00Z")"), std::string::npos);
  qv::VectorReader vr(a);
  qv::Vector v;
  std::size_t n = 0;
  while (vr.next(v)) ++n;
  const std::string r = dir.file("r.jsonl");
  const Proc e = run_qc(dir, "eval --in '" + a + "' --out '" + r + "' --profile hw-ftz");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(e.err, "");  // stderr is not a terminal: no progress
  qv::ResultReader rr(r);
  qv::Result res;
  std::size_t m = 0;
  while (rr.next(res)) {
    EXPECT_EQ(res.profile, "hw-ftz");
    ++m;
  }
  EXPECT_EQ(m, n);
  EXPECT_EQ(rr.provenance()->seed, 5u);
}

TEST(Cli, GenUnknownFamilyAndUnwritableOutput) {
  TempDir dir;
  const Proc f = run_qc(dir, "gen --out '" + dir.file("x.jsonl") + "' --family nope");
  EXPECT_EQ(f.status, 2);
  EXPECT_EQ(f.err, "quadcheck gen: unknown family \"nope\"\n");
  const Proc w = run_qc(dir, "gen --out /nonexistent/dir/x.jsonl");
  EXPECT_EQ(w.status, 2);
  EXPECT_EQ(w.err.find('\n'), w.err.size() - 1) << w.err;  // one line
  EXPECT_TRUE(dir.list().empty());
}
