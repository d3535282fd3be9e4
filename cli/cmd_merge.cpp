// quadcheck merge: adds the summaries of judge shards (or of any judging runs
// of one profile) into one summary, as if one run had judged them all.
// The logic is judge::Summary::merge; this file reads, checks and writes.
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "quadcheck/judge/judge.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

namespace qj = quadcheck::judge;
namespace qv = quadcheck::vectors;

struct MergeArgs {
  std::vector<std::string> in;
  std::string out;
};

qj::Summary read_summary(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ":1: cannot open the summary");
  qj::json j;
  try {
    j = qj::json::parse(f);
  } catch (const qj::json::exception& e) {
    throw std::runtime_error(path + ":1: not JSON: " + e.what());
  }
  try {
    return qj::Summary::from_json(j);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ":1: " + e.what());
  }
}

int run_merge(const MergeArgs& a) {
  qj::Summary total = read_summary(a.in.front());
  for (std::size_t k = 1; k < a.in.size(); ++k) {
    const qj::Summary s = read_summary(a.in[k]);
    if (!(s.profile == total.profile) || s.bound_method != total.bound_method || s.backend != total.backend)
      throw std::runtime_error(a.in[k] + ":1: profile, bound method or backend differs from " + a.in.front() +
                               "'s: only runs of one job merge");
    total.merge(s);
  }
  qv::AtomicWriter w(a.out);
  w.write_line(total.to_json().dump(2));
  w.commit();
  std::printf("quadcheck merge: %zu summaries, %llu vectors, %llu unexplained, %llu bound bugs -> %s\n", a.in.size(),
              static_cast<unsigned long long>(total.vectors), static_cast<unsigned long long>(total.unexplained()),
              static_cast<unsigned long long>(total.bound_bugs), a.out.c_str());
  return kExitOk;
}

}  // namespace

void register_merge(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = app.add_subcommand("merge", "Add the summaries of judge shards (judge --shard K/N) into one");
  cmd->add_option("summaries", args->in, "Summary files (J.summary.json) of one profile, bound method and backend")
      ->required();
  cmd->add_option("--out,-o", args->out, "Merged summary to write (atomically)")->required();
  cmd->footer("The merged summary equals the summary of one unsharded run (class counts, worst errors and "
              "their ids, example ids by input position, oracle paths). Exit status 0; 2 on bad input.");
  cmd->callback([args] { run_job("merge", [args] { return run_merge(*args); }); });
}

}  // namespace quadcheck::cli
