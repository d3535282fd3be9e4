// quadcheck judge: judge a result file (core, C simulation, board, oracle)
// against the oracle, one JSON line per vector, and summarise by class. The
// job is judge::judge_files (judge/); this file parses flags, prints the
// table and sets the exit status. Format and decisions: docs/oracle.md,
// "quadcheck judge".
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "judge_job.hpp"
#include "shard_flag.hpp"
#include "progress.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/judge/judge.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::cli {
namespace {

namespace qo = quadcheck::oracle;
namespace qj = quadcheck::judge;

std::string ulps_text(std::uint64_t u) {
  if (u == qo::kNanUlps) return "nan";
  return std::to_string(u);
}

}  // namespace

void print_judge_table(const qj::Summary& s) {
  const qo::Counters& c = s.counters;
  std::printf("quadcheck judge: %" PRIu64 " vectors, backend %s, profile %s\n", s.vectors, s.backend.c_str(),
              core::profile_name(s.profile).c_str());
  std::printf("%-32s %9s %9s %10s %8s %8s %9s %8s  %s\n", "class", "count", "t ulps", "point ulps", "bits(a)",
              "bits(b)", "err/bound", "at risk", "example");
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    const qj::ClassStats& cs = s.cls[k];
    if (cs.count == 0) continue;
    const std::string tu = cs.with_hit ? ulps_text(cs.worst_t_ulps) : "-";
    const std::string pu = cs.with_hit ? ulps_text(cs.worst_point_ulps) : "-";
    // Rounded down below 1 (0.9999 shows 0.999, never 1), so that "1" or more is a bound bug.
    char ratio[32] = "-";
    if (cs.with_ratio && cs.worst_ratio < 1)
      std::snprintf(ratio, sizeof ratio, "%.3f", std::floor(cs.worst_ratio * 1000) / 1000);
    else if (cs.with_ratio)
      std::snprintf(ratio, sizeof ratio, "%.3g!", cs.worst_ratio);
    char risk[32] = "-";
    if (cs.bounded) std::snprintf(risk, sizeof risk, "%" PRIu64, cs.at_risk);
    std::printf("%-32s %9" PRIu64 " %9s %10s %8.2f %8.2f %9s %8s  %s\n", qo::class_name(static_cast<qo::Class>(k)),
                cs.count, tu.c_str(), pu.c_str(), cs.worst_bits, cs.worst_bits_geometric, ratio, risk,
                cs.example.c_str());
  }
  auto share = [](std::uint64_t fast, std::uint64_t exact) {
    const std::uint64_t n = fast + exact;
    return n ? 100.0 * static_cast<double>(fast) / static_cast<double>(n) : 100.0;
  };
  std::printf("oracle paths: quadrics %" PRIu64 " fast / %" PRIu64 " exact (%.2f%% fast); compares %" PRIu64
              " / %" PRIu64 "; outputs %" PRIu64 " / %" PRIu64 "; exact midpoints %" PRIu64 "\n",
              c.quads_fast, c.quads_exact, share(c.quads_fast, c.quads_exact), c.compares_fast, c.compares_exact,
              c.outputs_fast, c.outputs_exact, c.midpoints_exact);
  if (s.unexplained())
    std::printf("UNEXPLAINED: %" PRIu64 " vectors (an oracle or core bug; first: %s)\n", s.unexplained(),
                s.cls[static_cast<std::size_t>(qo::Class::kUnexplained)].example.c_str());
  else
    std::printf("unexplained: 0\n");
  if (s.bound_bugs)
    std::printf("BOUND BUGS: %" PRIu64 " vectors (an error above its rigorous bound, or a flipped decision not "
                "flagged at risk; first: %s)\n",
                s.bound_bugs, s.first_bound_bug.c_str());
  else
    std::printf("bound bugs: 0 (every error <= its bound, every flip flagged at risk)\n");
  std::printf("judgements: %s; summary: %s\n", s.judgements_file.c_str(), qj::summary_path(s.judgements_file).c_str());
}


qj::Summary run_judge_job(const JudgeArgs& a) {
  qj::FileJob job;
  job.vectors_file = a.in;
  job.results_file = a.results;
  job.judgements_file = a.out;
  if (!a.profile.empty()) {
    job.profile = core::parse_profile(a.profile);
    if (!job.profile) throw std::runtime_error("quadcheck judge: bad --profile \"" + a.profile + "\" (see --help)");
  }
  if (!qo::parse_method(a.bound_method, &job.opt.bound_method))
    throw std::runtime_error("quadcheck judge: bad --bound-method \"" + a.bound_method +
                             "\" (enclosure or running)");
  job.opt.threads = a.threads;
  job.opt.batch = a.batch;
  job.shard = a.shard;
  auto progress = std::make_shared<Progress>("judge", "vectors");
  job.progress = [progress](std::uint64_t n, double f) { progress->update(n, f); };
  job.on_judgement = a.on_judgement;
  qj::Summary s = qj::judge_files(job);
  progress->finish();
  return s;
}

int judge_exit_status(const JudgeArgs& a, const qj::Summary& summary) {
  std::fflush(stdout);
  if (summary.unexplained()) {
    std::fprintf(stderr,
                 "quadcheck judge: WARNING: %" PRIu64
                 " vectors UNEXPLAINED: an oracle or core bug, please report (first: %s)\n",
                 summary.unexplained(), summary.of(qo::Class::kUnexplained).example.c_str());
    if (a.fail_on_unexplained) return kExitFailed;
  }
  if (summary.bound_bugs) {
    std::fprintf(stderr,
                 "quadcheck judge: WARNING: %" PRIu64
                 " vectors with a BOUND BUG (error above the rigorous bound, or a flip not flagged at risk): "
                 "an oracle bug, please report (first: %s)\n",
                 summary.bound_bugs, summary.first_bound_bug.c_str());
    if (a.fail_on_unexplained) return kExitFailed;
  }
  return kExitOk;
}

namespace {

int run_judge(const JudgeArgs& a) {
  const qj::Summary s = run_judge_job(a);
  if (a.print_table) print_judge_table(s);
  return judge_exit_status(a, s);
}

}  // namespace

void register_judge(CLI::App& app) {
  auto args = std::make_shared<JudgeArgs>();
  auto* cmd = app.add_subcommand("judge", "Judge a result file against the oracle's exact references");
  cmd->add_option("--in,-i", args->in, "Vector file (JSON Lines, see docs/vector-format.md)")->required();
  cmd->add_option("--results,-r", args->results,
                  "Result file of any backend (core, oracle, C simulation, board); result ids must be the "
                  "vector ids in the same order")
      ->required();
  cmd->add_option("--out,-o", args->out,
                  "Judgement file to write, one JSON line per vector; the summary goes beside it as "
                  "OUT.summary.json (J.jsonl -> J.summary.json). Both are written atomically")
      ->required();
  cmd->add_option("--profile,-p", args->profile,
                  "Core profile to judge under (as for eval); default: the profile the results name "
                  "(all must name the same); required for results that name none (board, C simulation)");
  cmd->add_option("--bound-method", args->bound_method,
                  "How the rigorous error bound is computed: enclosure (the exact values enclosed by the "
                  "certified double filter; within a few 2^-50 of the error) or running (running error "
                  "analysis of every float operation: what the operations could accumulate); "
                  "docs/error-analysis.md")
      ->capture_default_str();
  cmd->add_option("--threads,-t", args->threads, "Worker threads; 0 = one per hardware thread")
      ->capture_default_str();
  add_shard_flag(cmd, &args->shard,
                  "Judge only shard K of N (K/N): the vectors at positions p with p % N == K - 1; "
                  "`quadcheck merge` adds the shards' summaries");
  cmd->add_option("--batch", args->batch, "Vectors read and judged at a time (bounds memory)")
      ->capture_default_str();
  cmd->add_flag("--fail-on-unexplained", args->fail_on_unexplained,
                "Exit 1 when a vector is UNEXPLAINED or has a bound bug (default: exit 0 with a warning)");
  cmd->footer(
      "Prints a per-class summary table on stdout (count, worst ULPs of t and of the point and worst bits "
      "against the exact-arithmetic kernel (a), worst bits against the geometric truth (b), the worst ratio of "
      "the error to its rigorous bound (<= 1; above is a bound bug), the vectors with a decision at risk, one "
      "example id).\n"
      "Exit status 0 when it ran, whatever it found (an UNEXPLAINED vector, an oracle or core bug, is a "
      "warning on stderr and in the summary; --fail-on-unexplained makes it 1); 2 on bad input (one line "
      "FILE:LINE: what) with no output file written.");
  cmd->callback([args] { run_job("judge", [args] { return run_judge(*args); }); });
}

}  // namespace quadcheck::cli
