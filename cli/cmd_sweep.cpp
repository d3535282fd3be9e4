// quadcheck sweep: error, bound, flip rate and decisions at risk along one
// conditioning parameter (sweep/sweep.hpp), as a table, JSON and a plot.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "quadcheck/reports/plot.hpp"
#include "quadcheck/sweep/sweep.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string kind;
  int points = 8;
  int per_point = 200;
  std::uint64_t seed = 1;
  std::string profile = "intended";
  std::string out_dir;
};

int run_sweep(const SweepArgs& a) {
  const auto kind = sweep::parse_kind(a.kind);
  if (!kind) throw std::runtime_error("quadcheck sweep: --kind " + a.kind + ": not a kind (see --help)");
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck sweep: --profile " + a.profile + ": not a profile");
  if (a.points < 2 || a.per_point < 1)
    throw std::runtime_error("quadcheck sweep: --points must be >= 2 and --per-point >= 1");
  sweep::Options o;
  o.kind = *kind;
  o.points = a.points;
  o.per_point = a.per_point;
  o.seed = a.seed;
  o.profile = *prof;
  Progress progress("sweep", "vectors");
  const sweep::Result r =
      sweep::run(o, [&](std::uint64_t done, std::uint64_t total) {
        progress.update(done, static_cast<double>(done) / static_cast<double>(total));
      });
  progress.finish();
  std::fputs(sweep::table(r).c_str(), stdout);
  if (!a.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(a.out_dir, ec);
    if (ec) throw std::runtime_error(a.out_dir + ": cannot create the output folder: " + ec.message());
    const std::string path = (fs::path(a.out_dir) / ("sweep-" + a.kind + ".json")).string();
    vectors::AtomicWriter w(path);
    w.write_line(sweep::json(r));
    w.commit();
    const auto plots = reports::run_plot("sweep", path, a.out_dir);
    std::printf("sweep: %s", path.c_str());
    for (const auto& p : plots) std::printf(", %s", (fs::path(a.out_dir) / p).string().c_str());
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep", "Stability sweep: per value of one conditioning parameter, the exact error of t and of the normal, "
               "their bound, the flip rate and the decisions at risk");
  cmd->add_option("--kind,-k", args->kind,
                  "grazing | distance | scale | double-root | near-planar | near-eps | near-cap")
      ->required();
  cmd->add_option("--points,-n", args->points, "Parameter values")->capture_default_str();
  cmd->add_option("--per-point,-K", args->per_point, "Vectors per value")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the constructed vectors")->capture_default_str();
  cmd->add_option("--profile,-p", args->profile, "Core profile (as for eval)")->capture_default_str();
  cmd->add_option("--out-dir,-o", args->out_dir, "Also write sweep-KIND.json and its plot sweep-KIND.png here");
  cmd->footer("Families and the growth each should show: docs/reports.md, \"Sweeps\". Exit status 0; 2 on bad "
              "flags or a missing plotting library.");
  cmd->callback([args] { run_job("sweep", [args] { return run_sweep(*args); }); });
}

}  // namespace quadcheck::cli
