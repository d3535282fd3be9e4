// tests/judge: the judge library in process (judge/judge.hpp), no files: the
// summary of judge_pairs is the tally of oracle::judge over the pairs, the
// same for any thread count and batch size, merges of parts equal the whole
// (threads now, shards later), and to_json/from_json round-trips.
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/judge/judge.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace {

namespace qj = quadcheck::judge;
namespace qo = quadcheck::oracle;
namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;

struct Set {
  std::vector<qv::Vector> vectors;
  std::vector<qv::Result> results;
};

// Every 7th vector of the default set (about 480, all of its kinds), and the
// core model's results under `intended`.
const Set& set() {
  static const Set s = [] {
    Set out;
    std::size_t k = 0;
    qv::families().front().generate(qv::GenOptions{}, [&](const qv::Vector& v) {
      if (k++ % 7 == 0) out.vectors.push_back(v);
    });
    for (const auto& v : out.vectors) out.results.push_back(qv::core_result(v.id, core::evaluate(v.input()), "intended"));
    return out;
  }();
  return s;
}

qj::Options options(unsigned threads, std::size_t batch) {
  qj::Options o;
  o.threads = threads;
  o.batch = batch;
  return o;
}

TEST(JudgeLibrary, SummaryIsTheTallyOfTheJudgements) {
  const Set& s = set();
  std::array<std::uint64_t, qo::kClassCount> want{};
  for (std::size_t i = 0; i < s.vectors.size(); ++i) {
    qo::Options o;
    ++want[static_cast<std::size_t>(qo::judge(s.vectors[i], s.results[i], o).cls)];
  }
  std::vector<std::uint64_t> seen;
  const qj::Summary sum = qj::judge_pairs(s.vectors, s.results, options(2, 64),
                                          [&](std::uint64_t pos, const qv::Vector& v, const qo::Judgement& j) {
                                            EXPECT_EQ(v.id, s.vectors[pos].id);
                                            EXPECT_NE(j.cls, qo::Class::kUnexplained) << v.id;
                                            seen.push_back(pos);
                                          });
  EXPECT_EQ(sum.vectors, s.vectors.size());
  std::size_t classes = 0;
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    EXPECT_EQ(sum.cls[k].count, want[k]) << qo::class_name(static_cast<qo::Class>(k));
    classes += want[k] > 0;
  }
  EXPECT_GE(classes, 5u);  // the set reaches several classes, so the tally says something
  ASSERT_EQ(seen.size(), s.vectors.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);  // in input order
  EXPECT_EQ(sum.unexplained(), 0u);
  EXPECT_GT(sum.counters.quads_fast, 0u);
  // The example of a class is its first vector.
  for (std::size_t k = 0; k < qo::kClassCount; ++k)
    if (sum.cls[k].count) {
      EXPECT_EQ(sum.cls[k].example, s.vectors[sum.cls[k].example_pos].id);
    }
}

TEST(JudgeLibrary, ThreadsBatchesAndMergesGiveTheSameSummary) {
  const Set& s = set();
  const qj::Summary one = qj::judge_pairs(s.vectors, s.results, options(1, 4096));
  EXPECT_EQ(qj::judge_pairs(s.vectors, s.results, options(3, 17)), one);
  // Three parts merged, in either order, equal the whole once positions are global.
  const std::size_t n = s.vectors.size(), a = n / 3, b = 2 * n / 3;
  std::vector<qj::Summary> parts;
  for (auto [lo, hi] : {std::pair{std::size_t{0}, a}, std::pair{a, b}, std::pair{b, n}}) {
    std::vector<qv::Vector> vs(s.vectors.begin() + static_cast<std::ptrdiff_t>(lo),
                               s.vectors.begin() + static_cast<std::ptrdiff_t>(hi));
    std::vector<qv::Result> rs(s.results.begin() + static_cast<std::ptrdiff_t>(lo),
                               s.results.begin() + static_cast<std::ptrdiff_t>(hi));
    qj::Summary part;
    qo::Options o;
    for (std::size_t i = 0; i < vs.size(); ++i) part.add(lo + i, vs[i].id, qo::judge(vs[i], rs[i], o));
    part.counters = {};
    parts.push_back(part);
  }
  qj::Summary fwd = parts[0], back = parts[2];
  fwd.merge(parts[1]);
  fwd.merge(parts[2]);
  back.merge(parts[1]);
  back.merge(parts[0]);
  qj::Summary whole = one;
  whole.counters = {};
  whole.backend.clear();
  EXPECT_EQ(fwd, whole);
  EXPECT_EQ(back, whole);
}

TEST(JudgeLibrary, SummaryJsonRoundTrips) {
  const Set& s = set();
  qj::Summary sum = qj::judge_pairs(s.vectors, s.results, options(2, 100));
  sum.vectors_file = "v.jsonl";
  sum.judgements_file = "j.jsonl";
  const qj::Summary back = qj::Summary::from_json(sum.to_json());
  EXPECT_EQ(back, sum);
  EXPECT_EQ(back.to_json().dump(), sum.to_json().dump());
  qj::json broken = sum.to_json();
  broken.erase("classes");
  EXPECT_THROW(qj::Summary::from_json(broken), std::runtime_error);
}

TEST(JudgeLibrary, MismatchedPairsAreRefused) {
  const Set& s = set();
  std::vector<qv::Result> rs(s.results.begin(), s.results.begin() + 3);
  EXPECT_THROW(qj::judge_pairs(std::span(s.vectors).first(2), rs, options(1, 8)), std::invalid_argument);
  std::swap(rs[0], rs[1]);
  EXPECT_THROW(qj::judge_pairs(std::span(s.vectors).first(3), rs, options(1, 8)), std::invalid_argument);
}

}  // namespace
