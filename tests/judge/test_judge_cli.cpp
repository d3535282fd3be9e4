// quadcheck judge (and eval --backend oracle) end to end, through the built binary.
//
// Expected classes and words are derived in this file by hand or by an
// independent computation (integer arithmetic for the inverse square root's
// exact Newton step), never copied from a run of the oracle.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/vectors/io.hpp"

namespace fs = std::filesystem;
namespace qv = quadcheck::vectors;
using json = nlohmann::json;
using quadcheck::core::bits;
using quadcheck::core::from_bits;

namespace {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("qc_judge_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> list() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.insert(e.path().filename().string());
    return {names.begin(), names.end()};
  }

 private:
  fs::path path_;
};

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

struct Proc {
  int status = -1;
  std::string out, err;
};

Proc run_qc(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file(".stdout"), err = dir.file(".stderr");
  const std::string cmd = "SOURCE_DATE_EPOCH=0 '" + std::string(QUADCHECK_EXE) + "' " + args + " >'" + out +
                          "' 2>'" + err + "'";
  const int rc = std::system(cmd.c_str());
  Proc r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// The judgement lines of J (after its header), by id, in order.
std::vector<json> judgements(const std::string& path) {
  const auto ls = lines_of(read_file(path));
  std::vector<json> out;
  for (std::size_t k = 0; k < ls.size(); ++k) {
    const json j = json::parse(ls[k]);
    if (k == 0) {
      EXPECT_TRUE(j.contains("quadcheck")) << ls[k];
      EXPECT_EQ(j["quadcheck"]["kind"], "judgements");
      continue;
    }
    out.push_back(j);
  }
  return out;
}

const std::set<std::string> kDomainClasses = {"domain_num_quads_negative", "domain_num_quads_above_50",
                                              "domain_coefficients_missing", "domain_non_finite"};

bool non_finite(float x) { return !std::isfinite(x); }

// ---- An independent model of the inverse square root's two readings ---------

__extension__ typedef unsigned __int128 U128;

// Round P * 2^E (P > 0) to the nearest float, ties to even (normal range only).
float round_to_float(U128 p, int e) {
  int len = 0;
  for (U128 q = p; q; q >>= 1) ++len;
  if (len > 24) {
    const int shift = len - 24;
    U128 q = p >> shift;
    const U128 rem = p & ((U128{1} << shift) - 1), half = U128{1} << (shift - 1);
    if (rem > half || (rem == half && (q & 1))) ++q;
    p = q;
    e += shift;
  }
  return std::ldexp(static_cast<float>(static_cast<std::uint32_t>(p)), e);
}

// For a float n = k^2 (k a small positive integer): the normal word -k * y of
// a hit with half-gradient (-k, 0, 0), computed (1) as the kernel does, in
// float, and (2) as reference (a) defines it: the Newton step exact, then one
// rounding of -k * y.
struct NormalWord {
  float kernel, exact;
};
NormalWord normal_word(std::uint32_t k) {
  const float n = static_cast<float>(k * k);
  const float y0 = from_bits(0x5f3759dfu - (bits(n) >> 1));
  const float half = n * 0.5F;
  const float t1 = half * y0;
  const float t2 = t1 * y0;
  const float f = 1.5F - t2;
  const float y = y0 * f;
  NormalWord w{};
  w.kernel = static_cast<float>(-static_cast<int>(k)) * y;
  // y0 = m0 * 2^e0 with m0 a 24-bit integer.
  int e0 = 0;
  const float frac = std::frexp(y0, &e0);  // y0 = frac * 2^e0, frac in [0.5, 1)
  const auto m0 = static_cast<std::uint64_t>(std::ldexp(frac, 24));
  e0 -= 24;
  // y = m0 2^e0 (3/2 - n m0^2 2^(2 e0) / 2) = m0 (3 * 2^(-2e0) - n m0^2) 2^(3 e0 - 1)
  const U128 three = U128{3} << (-2 * e0);
  const U128 inner = three - U128{k * k} * U128{m0} * U128{m0};
  w.exact = -round_to_float(U128{k} * U128{m0} * inner, 3 * e0 - 1);
  return w;
}

std::uint64_t ulp_distance(float a, float b) {
  auto ord = [](float x) {
    const std::uint32_t u = bits(x);
    return (u & 0x80000000u) ? -static_cast<std::int64_t>(u & 0x7FFFFFFFu) : static_cast<std::int64_t>(u);
  };
  const std::int64_t d = ord(a) - ord(b);
  return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

// A scaled unit sphere k (x^2 + y^2 + z^2 - 1), as a vector line.
std::string sphere_line(const std::string& id, int k, const std::string& ray) {
  const std::string ks = std::to_string(k), mk = std::to_string(-k);
  return R"({"id":")" + id + R"(","num_quads":1,"ray":)" + ray + R"(,"quads":[[)" + ks + ",0,0,0," + ks +
         ",0,0," + ks + ",0," + mk + "]]}\n";
}

// The hand-made vectors and what each is, derived by hand:
//  empty        num_quads 0: a miss in every sense; words = out_init with word 0 = -1.
//  sphere-k1    k = 1, ray (-3,0,0)+t(1,0,0): A = 1, B = -6, C = 8, disc = 4, t0 = 2
//               exactly, point (-1,0,0), half-gradient (-1,0,0): only the normal
//               word can differ from (a) (normal_word(1)).
//  sphere-k3    k = 3: A = 3, B = -18, C = 24, disc = 36, t0 = 2, half-gradient (-3,0,0),
//               |n|^2 = 9: normal_word(3) differs by rounding -> rounding_only.
//  neg-sphere   k = -1 from (-3,0,0): A = -1, B = 6, C = -8, t0 = (-6-2)/-2 = 4 (the
//               larger root, taken), t1 = 2: the truth is 2 -> geom_negative_a_far_root.
//  plane-x2     2 d x + j with d = 1/2, j = -2 (x = 2), ray 0 + t(1,0,0): A = 0, the
//               kernel skips; truth B = 1, C = -2, t = 2 -> geom_linear_skipped.
//  disc-flip    unit sphere, ray (-3, 1+2^-23, 0)+t(1,0,0): float C = RN(9 + RN(py^2)) - 1 = 9
//               (2^-22 is below half an ulp of 10 or 9), disc = 0, t0 = t1 = 3: a hit;
//               exact C = 9 + 2^-22 + 2^-46, disc < 0: a miss -> flip_disc_sign.
//  count-neg    num_quads -1 -> domain_num_quads_negative.
std::string hand_vectors() {
  return std::string(R"({"id":"empty","num_quads":0,"ray":[0,0,0,1,0,0],"quads":[]})") + "\n" +
         sphere_line("sphere-k1", 1, "[-3,0,0,1,0,0]") + sphere_line("sphere-k3", 3, "[-3,0,0,1,0,0]") +
         sphere_line("neg-sphere", -1, "[-3,0,0,1,0,0]") +
         R"({"id":"plane-x2","num_quads":1,"ray":[0,0,0,1,0,0],"quads":[[0,0,0,0.5,0,0,0,0,0,-2]]})" "\n" +
         sphere_line("disc-flip", 1, R"([-3,"0x3F800001",0,1,0,0])") +
         R"({"id":"count-neg","num_quads":-1,"ray":[0,0,0,1,0,0],"quads":[]})" "\n";
}

std::string result_line(const std::string& id, const std::string& first_word = "0xBF800000") {
  return R"({"id":")" + id + R"(","words":[")" + first_word +
         R"(","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000"],)"
         R"("status":"ok","backend":"core","profile":"intended"})" "\n";
}

std::string empty_line(const std::string& id) {
  return R"({"id":")" + id + R"(","num_quads":0,"ray":[0,0,0,1,0,0],"quads":[]})" "\n";
}

}  // namespace

// J.jsonl -> J.summary.json
std::string qj_summary(const std::string& j) { return j.substr(0, j.size() - 6) + ".summary.json"; }

TEST(IndependentModel, InverseSqrtReadings) {
  // Cross-check of normal_word() against a second derivation (Python, exact
  // fractions and float32 rounding by struct): k = 1 agrees at 0xBF7F910F
  // (docs: -0.99830717), k = 3 differs: kernel 0xBF7FB544, exact 0xBF7FB543.
  EXPECT_EQ(bits(normal_word(1).kernel), 0xBF7F910Fu);
  EXPECT_EQ(bits(normal_word(1).exact), 0xBF7F910Fu);
  EXPECT_EQ(bits(normal_word(3).kernel), 0xBF7FB544u);
  EXPECT_EQ(bits(normal_word(3).exact), 0xBF7FB543u);
  EXPECT_EQ(bits(normal_word(5).kernel), 0xBF7F9A57u);
  EXPECT_EQ(bits(normal_word(5).exact), 0xBF7F9A58u);
}

TEST(Judge, HandMadeVectorsGetTheirClasses) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl"), j = dir.file("j.jsonl");
  write_file(v, hand_vectors());
  ASSERT_EQ(run_qc(dir, "eval -i '" + v + "' -o '" + r + "'").status, 0);
  const Proc p = run_qc(dir, "judge --in '" + v + "' --results '" + r + "' --out '" + j + "'");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(p.err, "");
  const auto js = judgements(j);
  ASSERT_EQ(js.size(), 7u);
  std::map<std::string, json> by_id;
  for (const auto& x : js) by_id[x["id"]] = x;
  for (const auto& x : js) {
    EXPECT_TRUE(x["backend_matches_model"].get<bool>()) << x.dump();
    EXPECT_NE(x["class"], "UNEXPLAINED") << x.dump();
    EXPECT_FALSE(x["explanation"].get<std::string>().empty());
  }

  EXPECT_EQ(by_id["empty"]["class"], "agrees_exactly");
  EXPECT_EQ(by_id["empty"]["kernel_index"], -1);

  const NormalWord k1 = normal_word(1), k3 = normal_word(3);
  {
    const json& x = by_id["sphere-k1"];
    EXPECT_EQ(x["class"], bits(k1.kernel) == bits(k1.exact) ? "agrees_exactly" : "rounding_only") << x.dump();
    EXPECT_EQ(x["geometry"], "agrees_exactly");
    EXPECT_EQ(x["vs_exact"]["ulps"][4], ulp_distance(k1.kernel, k1.exact));
  }
  {
    const json& x = by_id["sphere-k3"];
    ASSERT_NE(bits(k3.kernel), bits(k3.exact));
    EXPECT_EQ(x["class"], "rounding_only") << x.dump();
    EXPECT_EQ(x["rounding"], "rounding_only");
    EXPECT_EQ(x["geometry"], "agrees_exactly");
    EXPECT_TRUE(x["flip_quad"].is_null());
    EXPECT_EQ(x["kernel_index"], 0);
    EXPECT_EQ(x["exact_index"], 0);
    EXPECT_EQ(x["geometric_index"], 0);
    const json& m = x["vs_exact"];
    EXPECT_TRUE(m["hit_agrees"].get<bool>());
    EXPECT_TRUE(m["index_agrees"].get<bool>());
    const std::vector<std::uint64_t> want = {0, 0, 0, 0, ulp_distance(k3.kernel, k3.exact), 0, 0, 0};
    EXPECT_EQ(m["ulps"].get<std::vector<std::uint64_t>>(), want) << m.dump();
    EXPECT_DOUBLE_EQ(m["bits"][4].get<double>(), std::log2(1.0 + static_cast<double>(want[4])));
    EXPECT_EQ(m["max_bits"].get<double>(), 0.0);  // t and the point are exact
    // Against the unit normal (b) = (-1, 0, 0): the length error is the
    // kernel's |normal| - 1, here |k3.kernel| - 1 (the angle is 0).
    EXPECT_NEAR(x["vs_geometric"]["normal_length_error"].get<double>(), std::fabs(k3.kernel) - 1.0, 1e-12);
    EXPECT_EQ(x["vs_geometric"]["normal_angle"].get<double>(), 0.0);
  }
  {
    const json& x = by_id["neg-sphere"];
    EXPECT_EQ(x["class"], "geom_negative_a_far_root") << x.dump();
    EXPECT_EQ(x["geometry"], "geom_negative_a_far_root");
    // Its normal is -1 * invsqrt(1): the same words as sphere-k1's.
    EXPECT_EQ(x["rounding"], bits(k1.kernel) == bits(k1.exact) ? "agrees_exactly" : "rounding_only");
    EXPECT_EQ(x["geometry_quad"]["index"], 0);
    EXPECT_EQ(x["geometry_quad"]["kernel_takes"], "larger_root");
    EXPECT_EQ(x["geometry_quad"]["truth_takes"], "smaller_root");
    // t: kernel 4 (0x40800000) vs truth 2 (0x40000000): 2^23 ulps apart.
    EXPECT_EQ(x["vs_geometric"]["ulps"][0], 0x800000u);
    EXPECT_EQ(x["vs_exact"]["ulps"][0], 0u);
  }
  {
    const json& x = by_id["plane-x2"];
    EXPECT_EQ(x["class"], "geom_linear_skipped") << x.dump();
    EXPECT_EQ(x["rounding"], "agrees_exactly");
    EXPECT_EQ(x["geometry_quad"]["index"], 0);
    EXPECT_EQ(x["geometry_quad"]["kernel_takes"], "none");
    EXPECT_EQ(x["geometry_quad"]["truth_takes"], "linear_root");
    EXPECT_EQ(x["kernel_index"], -1);
    EXPECT_EQ(x["exact_index"], -1);
    EXPECT_EQ(x["geometric_index"], 0);
    EXPECT_FALSE(x["vs_geometric"]["hit_agrees"].get<bool>());
    EXPECT_TRUE(x["vs_exact"]["hit_agrees"].get<bool>());
  }
  {
    const json& x = by_id["disc-flip"];
    EXPECT_EQ(x["class"], "flip_disc_sign") << x.dump();
    EXPECT_EQ(x["geometry"], "agrees_exactly");
    EXPECT_EQ(x["flip_quad"]["index"], 0);
    EXPECT_EQ(x["flip_quad"]["kernel_branch"], "near_root");
    EXPECT_EQ(x["flip_quad"]["exact_branch"], "disc_negative");
    EXPECT_EQ(x["kernel_index"], 0);
    EXPECT_EQ(x["exact_index"], -1);
    EXPECT_FALSE(x["vs_exact"]["hit_agrees"].get<bool>());
  }
  EXPECT_EQ(by_id["count-neg"]["class"], "domain_num_quads_negative");

  // The summary: on stdout and in the sidecar, the same counts.
  const json s = json::parse(read_file(dir.file("j.summary.json")));
  EXPECT_EQ(s["vectors"], 7);
  EXPECT_EQ(s["unexplained"], 0);
  std::map<std::string, std::uint64_t> counts;
  for (const auto& c : s["classes"]) counts[c["class"]] = c["count"];
  EXPECT_EQ(counts["geom_linear_skipped"], 1u);
  EXPECT_EQ(counts["flip_disc_sign"], 1u);
  EXPECT_EQ(counts["domain_num_quads_negative"], 1u);
  for (const auto& c : s["classes"]) {
    EXPECT_NE(p.out.find(c["class"].get<std::string>()), std::string::npos) << p.out;
    if (c["class"] == "flip_disc_sign") {
      EXPECT_EQ(c["example"], "disc-flip");
    }
  }
  EXPECT_NE(p.out.find("unexplained: 0"), std::string::npos) << p.out;
  EXPECT_EQ(dir.list(), (std::vector<std::string>{"j.jsonl", "j.summary.json", "r.jsonl", "v.jsonl"}));
}

// The bound beside the error on the hand-made vectors (derived by hand, see
// hand_vectors()):
//  sphere-k1  t = 2, point (-1, 0, 0): every operation up to the point is
//             exact, so error 0 and bound 0 for t and the point, ratio 0; the
//             words agree with (a) but the normal's exact value is not a float
//             (error > 0, within its bound).
//  disc-flip  flip_disc_sign at quadric 0: at_risk names disc_sign at 0; the
//             kernel hits where (a) misses: no error beside the bound.
//  count-neg  outside the domain: "bound": null with a reason.
//  a backend_mismatch result (sphere-k1 with t = 3): "bound": null, reason.
TEST(Judge, BoundBesideErrorOnHandMadeVectors) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl"), j = dir.file("j.jsonl");
  write_file(v, hand_vectors());
  ASSERT_EQ(run_qc(dir, "eval -i '" + v + "' -o '" + r + "'").status, 0);
  const Proc p = run_qc(dir, "judge --in '" + v + "' --results '" + r + "' --out '" + j + "'");
  ASSERT_EQ(p.status, 0) << p.err;
  std::map<std::string, json> by_id;
  for (const auto& x : judgements(j)) by_id[x["id"]] = x;
  {
    const json& x = by_id["sphere-k1"];
    ASSERT_TRUE(x["bound"].is_object()) << x.dump();
    // The default (enclosure) bound: the enclosures' half widths, a few
    // 2^-50 of the values (t = 2, |point| <= 1), above the error 0.
    EXPECT_GT(x["bound"]["t"].get<double>(), 0.0);
    EXPECT_LE(x["bound"]["t"].get<double>(), 0x1p-40);
    EXPECT_EQ(x["error"]["t"].get<double>(), 0.0);
    EXPECT_EQ(x["error_to_bound"]["t"].get<double>(), 0.0);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_LE(x["bound"]["point"][c].get<double>(), 0x1p-40);
      EXPECT_EQ(x["error"]["point"][c].get<double>(), 0.0);
      EXPECT_EQ(x["error_to_bound"]["point"][c].get<double>(), 0.0);
    }
    // Normal (-y, 0, 0): y = the Newton step at y0 = estimate(1); its exact
    // value is not a float, the kernel word is (a)'s (k = 1 agrees).
    EXPECT_GT(x["error"]["normal"][0].get<double>(), 0.0);
    EXPECT_LE(x["error"]["normal"][0].get<double>(), x["bound"]["normal"][0].get<double>());
    EXPECT_EQ(x["error"]["normal"][1].get<double>(), 0.0);
    EXPECT_LE(x["error_to_bound"]["normal"][0].get<double>(), 1.0);
    EXPECT_TRUE(x["at_risk"].empty()) << x.dump();
    EXPECT_TRUE(x["bound_bug"].is_null());
  }
  {
    const json& x = by_id["disc-flip"];
    EXPECT_EQ(x["class"], "flip_disc_sign");
    bool named = false;
    for (const json& a : x["at_risk"]) named |= a["decision"] == "disc_sign" && a["quad"] == 0;
    EXPECT_TRUE(named) << x.dump();
    EXPECT_TRUE(x["error"].is_null()) << x.dump();
    EXPECT_TRUE(x["bound"]["t"].is_number()) << x.dump();  // the kernel's hit has its bound
    EXPECT_TRUE(x["bound_bug"].is_null());
  }
  {
    const json& x = by_id["count-neg"];
    EXPECT_TRUE(x["bound"].is_null());
    EXPECT_FALSE(x["bound_reason"].get<std::string>().empty());
  }
  const json s = json::parse(read_file(dir.file("j.summary.json")));
  EXPECT_EQ(s["bound_bugs"], 0);
  EXPECT_EQ(s["bound_method"], "enclosure");
  // The running analysis: every operation up to the point is exact, so its
  // bound on t and the point is exactly 0.
  const std::string j2 = dir.file("j2.jsonl");
  const Proc p2 = run_qc(dir, "judge --bound-method running --in '" + v + "' --results '" + r + "' --out '" + j2 + "'");
  ASSERT_EQ(p2.status, 0) << p2.err;
  for (const auto& x : judgements(j2)) {
    if (x["id"] != "sphere-k1") continue;
    EXPECT_EQ(x["bound"]["t"].get<double>(), 0.0);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(x["bound"]["point"][c].get<double>(), 0.0);
    EXPECT_LE(x["error"]["normal"][0].get<double>(), x["bound"]["normal"][0].get<double>());
  }
  EXPECT_EQ(json::parse(read_file(dir.file("j2.summary.json")))["bound_method"], "running");
  // A bad method: one line, exit 2, no output.
  const std::string j3 = dir.file("j3.jsonl");
  const Proc p3 = run_qc(dir, "judge --bound-method exact --in '" + v + "' --results '" + r + "' --out '" + j3 + "'");
  EXPECT_EQ(p3.status, 2);
  EXPECT_NE(p3.err.find("--bound-method"), std::string::npos) << p3.err;
  EXPECT_FALSE(std::filesystem::exists(j3));
  for (const auto& c : s["classes"]) {
    if (c["class"] == "flip_disc_sign") {
      EXPECT_EQ(c["at_risk"], 1);
    }
  }

  // A result whose words are not the core model's: no bound.
  const std::string v1 = dir.file("v1.jsonl"), r1 = dir.file("r1.jsonl"), j1 = dir.file("j1.jsonl");
  write_file(v1, sphere_line("sphere-k1", 1, "[-3,0,0,1,0,0]"));
  write_file(r1, result_line("sphere-k1", "0x40400000"));
  ASSERT_EQ(run_qc(dir, "judge -i '" + v1 + "' -r '" + r1 + "' -o '" + j1 + "'").status, 0);
  const auto jm = judgements(j1);
  ASSERT_EQ(jm.size(), 1u);
  EXPECT_EQ(jm[0]["class"], "backend_mismatch");
  EXPECT_TRUE(jm[0]["bound"].is_null());
  EXPECT_NE(jm[0]["bound_reason"].get<std::string>().find("backend_mismatch"), std::string::npos) << jm[0].dump();
  EXPECT_TRUE(jm[0]["error"].is_null());
}

TEST(Judge, DefaultSetEndToEndNothingUnexplained) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl");
  ASSERT_EQ(run_qc(dir, "gen --out '" + v + "'").status, 0);
  ASSERT_EQ(run_qc(dir, "eval -i '" + v + "' -o '" + r + "' --backend core").status, 0);
  const Proc p1 = run_qc(dir, "judge -i '" + v + "' -r '" + r + "' -o '" + dir.file("j1.jsonl") + "' --threads 1");
  ASSERT_EQ(p1.status, 0) << p1.err;
  // Two threads and small batches: the same bytes (input order, deterministic summary).
  const Proc p2 = run_qc(dir, "judge -i '" + v + "' -r '" + r + "' -o '" + dir.file("j2.jsonl") +
                                  "' --threads 2 --batch 37");
  ASSERT_EQ(p2.status, 0) << p2.err;
  EXPECT_EQ(read_file(dir.file("j1.jsonl")), read_file(dir.file("j2.jsonl")));
  json s1 = json::parse(read_file(dir.file("j1.summary.json")));
  json s2 = json::parse(read_file(dir.file("j2.summary.json")));
  EXPECT_EQ(s1["judgements_file"], dir.file("j1.jsonl"));
  s1.erase("judgements_file");
  s2.erase("judgements_file");
  EXPECT_EQ(s1, s2);
  auto table = [](const std::string& out) {  // stdout without its last line (the file names)
    return out.substr(0, out.rfind('\n', out.size() - 2));
  };
  EXPECT_EQ(table(p1.out), table(p2.out));

  const auto js = judgements(dir.file("j1.jsonl"));
  qv::VectorReader vin(v);
  qv::Vector vec;
  std::size_t k = 0, in_domain = 0;
  while (vin.next(vec)) {
    ASSERT_LT(k, js.size());
    const json& x = js[k++];
    ASSERT_EQ(x["id"], vec.id);
    EXPECT_NE(x["class"], "UNEXPLAINED") << x.dump();
    EXPECT_TRUE(x["backend_matches_model"].get<bool>()) << x.dump();
    // The domain, from docs/oracle.md's definition, decided here from the vector.
    bool ray_bad = false;
    for (float c : vec.ray.origin) ray_bad |= non_finite(c);
    for (float c : vec.ray.direction) ray_bad |= non_finite(c);
    if (vec.num_quads < 0) {
      EXPECT_EQ(x["class"], "domain_num_quads_negative") << vec.id;
    } else if (vec.num_quads > 50) {
      EXPECT_EQ(x["class"], "domain_num_quads_above_50") << vec.id;
    } else if (ray_bad) {
      EXPECT_EQ(x["class"], "domain_non_finite") << vec.id;
    } else if (!kDomainClasses.count(x["class"])) {
      ++in_domain;
      EXPECT_EQ(x["domain"], "ok");
    }
  }
  EXPECT_EQ(k, js.size());
  EXPECT_GT(in_domain, 2000u);
  const json s = json::parse(read_file(dir.file("j1.summary.json")));
  EXPECT_EQ(s["unexplained"], 0);

  // The rigorous bound beside the error (issue 4 section 3): every ratio <= 1,
  // consistent with its error and bound; every flip flagged at risk; the
  // summary's per-class worst ratio and at-risk count are those of the lines.
  EXPECT_EQ(s["bound_bugs"], 0);
  EXPECT_NE(p1.out.find("bound bugs: 0"), std::string::npos) << p1.out;
  std::map<std::string, double> worst;
  std::map<std::string, std::uint64_t> risky, bounded;
  std::size_t with_ratio = 0;
  for (const json& x : js) {
    const std::string cls = x["class"];
    ASSERT_TRUE(x.contains("bound") && x.contains("error") && x.contains("error_to_bound") && x.contains("at_risk"))
        << x.dump();
    EXPECT_TRUE(x["bound_bug"].is_null()) << x.dump();
    if (x["bound"].is_null()) {
      EXPECT_FALSE(x["bound_reason"].get<std::string>().empty()) << x.dump();
      EXPECT_TRUE(kDomainClasses.count(cls)) << x.dump();  // the core's own results: only the domain
      continue;
    }
    ++bounded[cls];
    if (!x["at_risk"].empty()) ++risky[cls];
    if (cls.rfind("flip_", 0) == 0) {
      std::set<std::string> want;
      if (cls == "flip_a_zero") want = {"a_zero"};
      if (cls == "flip_disc_sign") want = {"disc_sign"};
      if (cls == "flip_eps_t1") want = {"t1_eps"};
      if (cls == "flip_eps_t0") want = {"t0_eps"};
      if (cls == "flip_nearest") want = {"nearest", "cap"};
      if (cls == "flip_cap") want = {"cap"};
      bool named = false;
      for (const json& a : x["at_risk"]) named |= want.count(a["decision"].get<std::string>()) > 0;
      EXPECT_TRUE(named) << x.dump();
    }
    if (x["error"].is_null()) {
      EXPECT_TRUE(x["error_to_bound"].is_null());
      continue;
    }
    ++with_ratio;
    auto check = [&](const json& e, const json& b, const json& rj) {
      ASSERT_TRUE(rj.is_number()) << x.dump();
      const double ratio = rj.get<double>();
      EXPECT_GE(ratio, 0.0);
      EXPECT_LE(ratio, 1.0) << x.dump();
      worst[cls] = std::max(worst[cls], ratio);
      if (b.is_string()) {  // "inf": no finite bound
        EXPECT_EQ(b, "inf");
        EXPECT_EQ(ratio, 0.0);
        return;
      }
      const double ev = e.get<double>(), bv = b.get<double>();
      EXPECT_LE(ev, bv) << x.dump();
      if (ev == 0) {
        EXPECT_EQ(ratio, 0.0);
      } else {
        EXPECT_NEAR(ratio, ev / bv, 1e-12 * (ev / bv)) << x.dump();
      }
    };
    check(x["error"]["t"], x["bound"]["t"], x["error_to_bound"]["t"]);
    for (std::size_t c = 0; c < 3; ++c) {
      check(x["error"]["point"][c], x["bound"]["point"][c], x["error_to_bound"]["point"][c]);
      check(x["error"]["normal"][c], x["bound"]["normal"][c], x["error_to_bound"]["normal"][c]);
    }
  }
  EXPECT_GT(with_ratio, 1000u);
  for (const auto& c : s["classes"]) {
    const std::string cls = c["class"];
    EXPECT_EQ(c["at_risk"], risky[cls]) << cls;
    EXPECT_EQ(c["bounded"], bounded[cls]) << cls;
    EXPECT_EQ(c["bound_bugs"], 0) << cls;
    if (c["with_error_to_bound"].get<std::uint64_t>() > 0) {
      EXPECT_EQ(c["worst_error_to_bound"].get<double>(), worst[cls]) << cls;
      EXPECT_LE(c["worst_error_to_bound"].get<double>(), 1.0) << cls;
    }
  }
  EXPECT_EQ(s["vectors"], js.size());
  std::uint64_t total = 0;
  for (const auto& c : s["classes"]) total += c["count"].get<std::uint64_t>();
  EXPECT_EQ(total, js.size());
  EXPECT_NE(p1.out.find("unexplained: 0"), std::string::npos);
}

TEST(Judge, OracleResultsJudgeAsTheirOwnReference) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl"), j = dir.file("j.jsonl");
  ASSERT_EQ(run_qc(dir, "gen --out '" + v + "'").status, 0);
  // The hand-made vectors too (appended; ids do not collide with the default set's).
  { std::ofstream(v, std::ios::app) << hand_vectors(); }
  const Proc e = run_qc(dir, "eval -i '" + v + "' -o '" + r + "' --backend oracle");
  ASSERT_EQ(e.status, 0) << e.err;
  const Proc p = run_qc(dir, "judge -i '" + v + "' -r '" + r + "' -o '" + j + "'");
  ASSERT_EQ(p.status, 0) << p.err;
  std::size_t in_domain = 0;
  for (const auto& x : judgements(j)) {
    if (kDomainClasses.count(x["class"])) continue;
    ++in_domain;
    EXPECT_EQ(x["rounding"], "agrees_exactly") << x.dump();
    EXPECT_TRUE(x["backend_matches_model"].get<bool>()) << x.dump();
    const std::string c = x["class"];
    EXPECT_TRUE(c == "agrees_exactly" || c.starts_with("geom_")) << x.dump();
    for (int w = 0; w < 8; ++w) EXPECT_EQ(x["vs_exact"]["ulps"][w], 0) << x.dump();
  }
  EXPECT_GT(in_domain, 2000u);

  // The result file: backend oracle, the profile used, and reference (b) as
  // "geometric", read back by the ordinary reader.
  qv::ResultReader rin(r);
  qv::Result res;
  bool seen_plane = false;
  while (rin.next(res)) {
    EXPECT_EQ(res.backend, "oracle");
    EXPECT_EQ(res.profile, "intended");
    ASSERT_TRUE(res.geometric.has_value()) << res.id;
    if (res.id != "plane-x2") continue;
    seen_plane = true;
    // (a): A = 0, skipped: the miss encoding over out_init (zeros).
    EXPECT_EQ(bits(res.words[0]), 0xBF800000u);
    for (int w = 1; w < 8; ++w) EXPECT_EQ(bits(res.words[w]), 0u);
    // (b): t = 2, point (2, 0, 0), unit gradient (1, 0, 0) (half-gradient (1/2, 0, 0)), index 0.
    const std::uint32_t want[8] = {0x40000000u, 0x40000000u, 0, 0, 0x3F800000u, 0, 0, 0};
    for (int w = 0; w < 8; ++w) EXPECT_EQ(bits((*res.geometric)[w]), want[w]) << w;
  }
  EXPECT_TRUE(seen_plane);
  const std::string text = read_file(r);
  const std::size_t plane = text.find(R"({"id":"plane-x2",)");
  ASSERT_NE(plane, std::string::npos);
  const std::string from = R"("index":-1,"geometric":{"words":["0x40000000","0x40000000","0x00000000")";
  const std::size_t at = text.find(from, plane);
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(at, text.find('\n', plane));

  // A tampered geometric word is a backend mismatch.
  std::string bad = text;
  bad.replace(at + from.size() - 24, 10, "0x40000001");  // the point's x
  write_file(dir.file("bad.jsonl"), bad);
  const Proc q = run_qc(dir, "judge -i '" + v + "' -r '" + dir.file("bad.jsonl") + "' -o '" + j + "'");
  ASSERT_EQ(q.status, 0) << q.err;
  for (const auto& x : judgements(j))
    if (x["id"] == "plane-x2") {
      EXPECT_EQ(x["class"], "backend_mismatch") << x.dump();
    }
}

TEST(Judge, ResultFormatGeometricRoundTrips) {
  qv::Result r;
  r.id = "x";
  r.backend = "oracle";
  r.profile = "intended";
  r.words = {-1.0F, 0, 0, 0, 0, 0, 0, 0};
  r.geometric = quadcheck::core::Words8{2.0F, 2.0F, 0, from_bits(0x80000000u), 1.0F, 0, 0, from_bits(0x7FC12345u)};
  const std::string line = qv::format_result_line(r);
  qv::Result back;
  back.geometric = quadcheck::core::Words8{};
  qv::parse_result_line(line, back);
  ASSERT_TRUE(back.geometric.has_value());
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(bits((*back.geometric)[k]), bits((*r.geometric)[k])) << k;
  // Without the key, the optional is reset (the reader reuses its Result).
  r.geometric.reset();
  qv::parse_result_line(qv::format_result_line(r), back);
  EXPECT_FALSE(back.geometric.has_value());
  // A broken geometric word set is an error like a broken `words`.
  EXPECT_THROW(qv::parse_result_line(R"({"id":"x","words":["0xBF800000","0x00000000","0x00000000","0x00000000",)"
                                     R"("0x00000000","0x00000000","0x00000000","0x00000000"],"status":"ok",)"
                                     R"("backend":"oracle","profile":"","geometric":{"words":[1,2]}})",
                                     back),
               qv::InputError);
}

// Sharding: three `judge --shard K/3` runs merged by `quadcheck merge` give the
// summary of the unsharded run (every field but the file names).
TEST(Judge, ShardsMergeToTheUnshardedSummary) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl");
  ASSERT_EQ(run_qc(dir, "gen --out '" + v + "'").status, 0);
  ASSERT_EQ(run_qc(dir, "eval -i '" + v + "' -o '" + r + "' --backend core").status, 0);
  const std::string judge = "judge -i '" + v + "' -r '" + r + "' -o '";
  ASSERT_EQ(run_qc(dir, judge + dir.file("all.jsonl") + "'").status, 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string j = dir.file("s" + std::to_string(k) + ".jsonl");
    const Proc p = run_qc(dir, judge + j + "' --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(p.status, 0) << p.err;
    shards += " '" + qj_summary(j) + "'";
  }
  const Proc m = run_qc(dir, "merge" + shards + " --out '" + dir.file("merged.json") + "'");
  ASSERT_EQ(m.status, 0) << m.err;
  auto load = [&](const std::string& path) {
    auto j = nlohmann::json::parse(read_file(path));
    for (const char* k : {"vectors_file", "results_file", "judgements_file"}) j.erase(k);
    return j;
  };
  const auto all = load(qj_summary(dir.file("all.jsonl"))), merged = load(dir.file("merged.json"));
  EXPECT_GT(all.at("vectors").get<int>(), 1000);
  EXPECT_GT(all.at("classes").size(), 5u);
  EXPECT_EQ(merged, all) << merged.dump(1);
  // A shard holds about a third.
  const auto s1 = load(qj_summary(dir.file("s1.jsonl")));
  EXPECT_NEAR(s1.at("vectors").get<double>(), all.at("vectors").get<double>() / 3, 1.0);
  // Bad shards and mixed jobs are bad input.
  EXPECT_EQ(run_qc(dir, judge + dir.file("x.jsonl") + "' --shard 4/3").status, 2);
  EXPECT_EQ(run_qc(dir, judge + dir.file("x.jsonl") + "' --shard 0/3").status, 2);
  ASSERT_EQ(run_qc(dir, judge + dir.file("f.jsonl") + "' --profile hw-ftz --shard 1/3").status, 0);
  const Proc bad = run_qc(dir, "merge" + shards + " '" + qj_summary(dir.file("f.jsonl")) + "' --out '" +
                                   dir.file("bad.json") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("only runs of one job merge"), std::string::npos) << bad.err;
}

TEST(Judge, BadInputExitsTwoWithFileLineAndNoOutput) {
  TempDir dir;
  const std::string v = dir.file("v.jsonl"), r = dir.file("r.jsonl"), j = dir.file("j.jsonl");
  const std::string judge = "judge -i '" + v + "' -r '" + r + "' -o '" + j + "'";
  write_file(j, "old\n");  // an existing output is left untouched
  auto check_clean = [&] {
    EXPECT_EQ(read_file(j), "old\n");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"j.jsonl", "r.jsonl", "v.jsonl"}));
  };

  // Id mismatch on the second pair.
  write_file(v, empty_line("a") + empty_line("b"));
  write_file(r, result_line("a") + result_line("c"));
  Proc p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err, r + ":2: result id 'c' does not match vector 'b' (" + v + ":2)\n");
  EXPECT_EQ(p.out, "");
  check_clean();

  // Fewer results than vectors.
  write_file(v, empty_line("a") + empty_line("b") + empty_line("c"));
  write_file(r, result_line("a") + result_line("b"));
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err.rfind(r + ":2: ", 0), 0u) << p.err;
  EXPECT_NE(p.err.find("'c' (" + v + ":3)"), std::string::npos) << p.err;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1);
  check_clean();

  // More results than vectors.
  write_file(v, empty_line("a"));
  write_file(r, result_line("a") + "\n" + result_line("b"));
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err.rfind(r + ":3: result 'b' has no vector", 0), 0u) << p.err;
  check_clean();

  // Malformed result line.
  write_file(v, empty_line("a") + empty_line("b"));
  write_file(r, result_line("a") + "{\"id\":\"b\",\n");
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err.rfind(r + ":2: malformed JSON", 0), 0u) << p.err;
  check_clean();

  // Malformed vector line.
  write_file(v, empty_line("a") + R"({"id":"b","num_quads":0,"ray":[0,0,0,1,0],"quads":[]})" "\n");
  write_file(r, result_line("a") + result_line("b"));
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err, v + ":2: \"ray\" has 5 values, needs 6\n");
  check_clean();

  // A mismatch after several batches have been judged and written: still nothing.
  std::string vs, rs;
  for (int k = 0; k < 40; ++k) {
    vs += empty_line("v" + std::to_string(k));
    rs += result_line(k == 35 ? "zz" : "v" + std::to_string(k));
  }
  write_file(v, vs);
  write_file(r, rs);
  p = run_qc(dir, judge + " --batch 8 --threads 2");
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err, r + ":36: result id 'zz' does not match vector 'v35' (" + v + ":36)\n");
  check_clean();

  // A results file given as the vectors (header of the wrong kind).
  write_file(v, empty_line("a"));
  write_file(r, result_line("a"));
  ASSERT_EQ(run_qc(dir, "eval -i '" + v + "' -o '" + dir.file("e.jsonl") + "'").status, 0);
  p = run_qc(dir, "judge -i '" + dir.file("e.jsonl") + "' -r '" + r + "' -o '" + j + "'");
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err, dir.file("e.jsonl") + ":1: this is a file of \"results\", expected \"vectors\"\n");
  fs::remove(dir.file("e.jsonl"));
  check_clean();

  // A profile the core does not know, named by the results.
  write_file(r, result_line("a").replace(result_line("a").find("\"intended\""), 10, "\"board-x\""));
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err.rfind(r + ":1: result profile 'board-x' is not a core profile", 0), 0u) << p.err;
  check_clean();
  // ... which --profile overrides.
  p = run_qc(dir, judge + " --profile intended");
  EXPECT_EQ(p.status, 0) << p.err;
  fs::remove(j);
  fs::remove(qj_summary(j));
  write_file(j, "old\n");

  // Results that name no profile (a board's or C simulation's) are not judged
  // under a guessed one: exit 2 with the reason, unless --profile says which.
  write_file(r, result_line("a").replace(result_line("a").find("\"intended\""), 10, "\"\""));
  p = run_qc(dir, judge);
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.err.rfind(r + ":1: the results name no profile", 0), 0u) << p.err;
  EXPECT_NE(p.err.find("pass --profile"), std::string::npos) << p.err;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p.err;
  check_clean();
  p = run_qc(dir, judge + " --profile hw-ftz");
  EXPECT_EQ(p.status, 0) << p.err;
  EXPECT_NE(read_file(qj_summary(j)).find("\"profile\": \"hw-ftz\""), std::string::npos);
}
