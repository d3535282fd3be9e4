// quadcheck campaign: the main job. Generates the default vector set (or takes
// one), evaluates it on the core model under every preset profile, writes one
// result file per profile and a summary, and prints the summary: hits,
// misses, branches taken, and where the profiles disagree. Then judges each
// profile's results against the oracle (the same job as `quadcheck judge`)
// and prints the default profile's class table and every profile's count of
// unexplained vectors.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "judge_job.hpp"
#include "progress.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/judge/judge.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/reports/picture.hpp"
#include "quadcheck/reports/plot.hpp"
#include "quadcheck/reports/profiles.hpp"
#include "quadcheck/reports/report.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

namespace qv = quadcheck::vectors;
namespace fs = std::filesystem;

struct CampaignArgs {
  std::string out_dir = "out/campaign";
  std::string in;  // empty: generate the default set
  std::uint64_t seed = 1;
};

// Writes the default family's vectors to `path`.
void generate_default(const std::string& path, std::uint64_t seed) {
  const qv::Family& fam = qv::families().front();
  qv::GenOptions opt;
  opt.seed = seed;
  qv::VectorWriter w(path, qv::make_provenance("vectors", std::string(fam.name), seed, fam.params_json(opt)));
  fam.generate(opt, [&](const qv::Vector& v) { w.write(v); });
  w.commit();
}

// One SVG per camera scene of the vector set: class and t error per pixel,
// drawn by reports/plot/picture.py from the pixels gathered while judging.
// Returns the files written, comma-separated.
std::string draw_pictures(const reports::ImagePicture& pic, const std::string& dir, const std::string& profile) {
  if (pic.scenes().empty()) return {};
  const std::string data = (fs::path(dir) / ("pictures-" + profile + ".json")).string();
  qv::AtomicWriter w(data);
  w.write_line(pic.json("picture-", "-" + profile + ".svg", "quadcheck campaign: ", ", core model under " + profile));
  w.commit();
  std::string written;
  for (const auto& f : reports::run_plot("picture", data, dir)) written += (written.empty() ? "" : ", ") + f;
  return written;
}

int run_campaign(const CampaignArgs& a) {
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec) throw std::runtime_error(a.out_dir + ": cannot create the output folder: " + ec.message());

  std::string vectors_path = a.in;
  if (vectors_path.empty()) {
    vectors_path = (fs::path(a.out_dir) / "vectors.jsonl").string();
    generate_default(vectors_path, a.seed);
  }

  std::vector<std::string> names;
  std::vector<core::Profile> profiles;
  for (const auto& p : core::kPresets) {
    names.emplace_back(p.name);
    profiles.push_back(p.profile);
  }

  qv::VectorReader reader(vectors_path);
  std::vector<std::unique_ptr<qv::ResultWriter>> writers;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    nlohmann::ordered_json params{{"input", vectors_path}, {"backend", "core"}, {"profile", names[k]},
                                  {"profile_spec", core::to_spec(profiles[k])}};
    writers.push_back(std::make_unique<qv::ResultWriter>(
        (fs::path(a.out_dir) / ("results-" + names[k] + ".jsonl")).string(),
        qv::make_provenance("results", "quadcheck campaign", a.seed, params.dump())));
  }

  reports::ProfileComparison cmp(names);
  std::vector<core::Output> outs(profiles.size());
  std::vector<core::Trace> traces(profiles.size());
  Progress progress("campaign", "vectors");
  qv::Vector v;
  qv::Result r;
  r.backend = "core";
  while (reader.next(v)) {
    r.id = v.id;
    for (std::size_t k = 0; k < profiles.size(); ++k) {
      traces[k] = core::Trace{};
      outs[k] = core::evaluate(v.input(), profiles[k], &traces[k]);
      r.words = outs[k].words;
      r.status = outs[k].status;
      r.profile = names[k];
      writers[k]->write(r);
    }
    cmp.add(v.id, outs, traces);
    progress.update(reader.count());
  }
  progress.finish();
  for (auto& w : writers) w->commit();

  qv::AtomicWriter summary((fs::path(a.out_dir) / "summary.json").string());
  summary.write_line(cmp.json());
  summary.commit();

  std::printf("quadcheck campaign: %llu vectors from %s, core model under %zu profiles\n\n",
              static_cast<unsigned long long>(reader.count()), vectors_path.c_str(), profiles.size());
  std::fputs(cmp.table().c_str(), stdout);

  // Judge every profile's results; the default profile's table in full.
  std::printf("\n");
  std::fflush(stdout);
  std::uint64_t unexplained = 0;
  reports::ImagePicture pic;  // of the first profile's judgements
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    JudgeArgs j;
    j.in = vectors_path;
    j.results = (fs::path(a.out_dir) / ("results-" + names[k] + ".jsonl")).string();
    j.out = (fs::path(a.out_dir) / ("judgements-" + names[k] + ".jsonl")).string();
    if (k == 0)
      j.on_judgement = [&pic](std::uint64_t, const qv::Vector& vec, const oracle::Judgement& jd) {
        if (const auto pix = reports::parse_pixel_id(vec.id)) {
          pic.add(*pix, oracle::class_name(jd.cls), jd.vs_exact.words[0].bits);
        }
      };
    const judge::Summary sj = run_judge_job(j);
    if (k == 0) print_judge_table(sj);
    std::fflush(stdout);
    unexplained += sj.unexplained();
    if (k == 0) std::printf("\n%-18s %10s  %s\n", "profile", "unexplained", "classes (count)");
    std::string classes;
    for (std::size_t c = 0; c < oracle::kClassCount; ++c)
      if (sj.cls[c].count)
        classes += std::string(oracle::class_name(static_cast<oracle::Class>(c))) + " " +
                   std::to_string(sj.cls[c].count) + ", ";
    if (!classes.empty()) classes.resize(classes.size() - 2);
    std::printf("%-18s %10llu  %s\n", names[k].c_str(), static_cast<unsigned long long>(sj.unexplained()),
                classes.c_str());
  }
  const auto pictures = draw_pictures(pic, a.out_dir, names.front());
  std::printf("\nResults, judgements and summaries are in %s/", a.out_dir.c_str());
  if (!pictures.empty()) std::printf("; pictures: %s", pictures.c_str());
  std::printf("\n");
  // Last step: the report of the whole folder (reports/report.hpp).
  const std::string report_dir = (fs::path(a.out_dir) / "report").string();
  reports::write_report(reports::campaign_report_inputs(a.out_dir), report_dir);
  std::printf("Report: %s/index.html\n", report_dir.c_str());
  if (unexplained)
    std::fprintf(stderr, "quadcheck campaign: WARNING: %llu unexplained judgements (an oracle or core bug)\n",
                 static_cast<unsigned long long>(unexplained));
  return kExitOk;
}

}  // namespace

void register_campaign(CLI::App& app) {
  auto args = std::make_shared<CampaignArgs>();
  auto* cmd = app.add_subcommand(
      "campaign", "The main job: generate the default vector set, evaluate it on the core model under "
                  "every profile, summarise hits, misses, branches and profile disagreements, and judge "
                  "each profile's results against the oracle");
  cmd->add_option("--out-dir,-o", args->out_dir, "Folder for vectors.jsonl, results-PROFILE.jsonl, judgements-PROFILE.jsonl (+ .summary.json), summary.json, report/ (quadcheck report)")
      ->capture_default_str();
  cmd->add_option("--in,-i", args->in, "Use this vector file instead of generating the default set");
  cmd->add_option("--seed", args->seed, "Seed of the generated default set")->capture_default_str();
  cmd->footer("Exit status 0 when it ran; 2 on bad input (one line FILE:LINE: what), with no result files left.");
  cmd->callback([args] { run_job("campaign", [args] { return run_campaign(*args); }); });
}

}  // namespace quadcheck::cli
