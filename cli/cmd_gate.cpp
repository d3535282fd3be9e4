// quadcheck gate: the release verdict (gate/verdict.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "quadcheck/gate/policy.hpp"
#include "quadcheck/gate/verdict.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

struct GateArgs {
  std::string in, results, profile, policy, junit, report;
};

int run_gate(const GateArgs& a) {
  gate::GateRequest req;
  req.vectors = a.in;
  req.results = a.results;
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck gate: bad --profile \"" + a.profile + "\" (see quadcheck eval --help)");
  req.profile = *prof;
  if (!a.policy.empty()) req.policy = gate::read_policy(a.policy);
  gate::Verdict v;
  try {
    v = gate::run_gate(req);
  } catch (const std::exception& e) {
    std::printf("gate: CANNOT JUDGE %s\n", e.what());
    std::fflush(stdout);
    throw;
  }
  // Both reports are complete before either appears.
  std::unique_ptr<vectors::AtomicWriter> junit, report;
  if (!a.junit.empty()) {
    junit = std::make_unique<vectors::AtomicWriter>(a.junit);
    junit->write(gate::junit_xml(v, req));
  }
  if (!a.report.empty()) {
    report = std::make_unique<vectors::AtomicWriter>(a.report);
    report->write(gate::markdown_summary(v, req));
  }
  if (junit) junit->commit();
  if (report) report->commit();
  std::printf("%s\n", v.line.c_str());
  return v.pass ? kExitOk : kExitFailed;
}

}  // namespace

void register_gate(CLI::App& app) {
  auto args = std::make_shared<GateArgs>();
  auto* cmd = app.add_subcommand("gate", "The release verdict: a backend's results against the model, per vector");
  cmd->add_option("--in,-i", args->in, "Vector file (the gate set: quadcheck gen --set gate)")->required();
  cmd->add_option("--results,-r", args->results, "The backend's result file for it (board, C simulation, ...)")
      ->required();
  cmd->add_option("--profile,-p", args->profile, "The model profile the results must match (preset or spec)")
      ->required();
  cmd->add_option("--policy", args->policy, "TOML policy file (default: bit for bit; see docs/gate.md)");
  cmd->add_option("--junit", args->junit, "Write JUnit XML: one testcase per purpose group");
  cmd->add_option("--report", args->report, "Write a Markdown summary for the release notes");
  cmd->footer(
      "Exit status 0 pass, 1 fail (the one-line verdict on stdout says what), 2 cannot judge (bad input: one "
      "line FILE:LINE: what on stderr, no report written). Fail-closed: missing, extra or reordered ids, results "
      "from another vector file (params.input_digest), any status or word other than the model's fail; a "
      "truncated line, a duplicate or unknown status, an empty file cannot be judged.");
  cmd->callback([args] { run_job("gate", [args] { return run_gate(*args); }); });
}

}  // namespace quadcheck::cli
