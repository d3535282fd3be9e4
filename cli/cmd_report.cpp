// quadcheck report: the report a designer reads, from a campaign folder or
// from a vector file and its judgement files (reports/report.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "quadcheck/reports/report.hpp"

namespace quadcheck::cli {
namespace {

struct ReportArgs {
  std::string campaign;
  std::string vectors;
  std::vector<std::string> judgements;
  std::string summary;
  std::string out_dir;
  std::size_t worst = 10;
  std::string variants;
};

int run_report(const ReportArgs& a) {
  reports::ReportInputs in;
  if (!a.campaign.empty()) {
    if (!a.vectors.empty() || !a.judgements.empty())
      throw std::runtime_error("quadcheck report: give --campaign DIR, or --vectors and --judgements, not both");
    in = reports::campaign_report_inputs(a.campaign);
  } else {
    if (a.vectors.empty() || a.judgements.empty())
      throw std::runtime_error("quadcheck report: give --campaign DIR, or --vectors V and --judgements J...");
    in.vectors = a.vectors;
    in.judgements = a.judgements;
    in.profile_summary = a.summary;
  }
  in.worst = a.worst;
  in.variants = a.variants;
  const auto files = reports::write_report(in, a.out_dir);
  std::printf("quadcheck report: %s/index.html (and report.md, report.json, %zu plots)\n", a.out_dir.c_str(),
              files.size() - 4);
  return kExitOk;
}

}  // namespace

void register_report(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand(
      "report", "The report a designer reads: provenance, classes per profile, error distributions, error "
                "against bound and against conditioning, the inverse square root, profile differences and the "
                "worst vectors, as index.html (plots beside it), report.md and report.json");
  cmd->add_option("--campaign,-c", args->campaign, "A campaign folder (quadcheck campaign --out-dir)");
  cmd->add_option("--vectors,-i", args->vectors, "The vector file (instead of --campaign)");
  cmd->add_option("--judgements,-j", args->judgements,
                  "Judgement files of `quadcheck judge` on that vector file; the first is the primary profile");
  cmd->add_option("--summary", args->summary, "Optional campaign summary.json (word differences per profile)");
  cmd->add_option("--out-dir,-o", args->out_dir, "Folder to write")->required();
  cmd->add_option("--worst", args->worst, "Worst vectors to list")->capture_default_str();
  cmd->add_option("--variants", args->variants,
                  "A folder written by quadcheck variants --out-dir: its table and Pareto plots join the report");
  cmd->footer("Plots need python3 with matplotlib (Debian python3-matplotlib). Exit status 0 when written; "
              "2 on bad input (one line FILE:LINE: what) or a missing plotting library, with no report written.");
  cmd->callback([args] { run_job("report", [args] { return run_report(*args); }); });
}

}  // namespace quadcheck::cli
