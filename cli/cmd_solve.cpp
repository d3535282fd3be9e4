// quadcheck solve / quadcheck equiv: the solver's queries (solver/solve.hpp).
// Exit status: solve 0 found (replayed and checked, written to --out),
// 1 unsat (no vector of the template meets the goal), 3 unknown (time-out);
// equiv 0 equivalent (proved), 1 a distinguishing vector (written with --out),
// 3 unknown (never reported as equivalent); both 2 on bad input.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/solver/solve.hpp"
#include "quadcheck/solver/version.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

inline constexpr int kExitUnknown = 3;

core::Profile profile_arg(const std::string& flag, const std::string& spec) {
  const auto p = core::parse_profile(spec);
  if (!p) throw std::invalid_argument(flag + ": unknown profile '" + spec + "'");
  return *p;
}

const solver::Template& template_arg(const std::string& name) {
  const solver::Template* t = solver::find_template(name);
  if (!t) {
    std::string names;
    for (const auto& x : solver::templates()) names += std::string(names.empty() ? "" : ", ") + std::string(x.name);
    throw std::invalid_argument("--template: unknown template '" + name + "' (" + names + ")");
  }
  return *t;
}

std::uint32_t bits_arg(const std::string& flag, const std::string& s) {
  const auto u = vectors::parse_bits(s);
  if (!u) throw std::invalid_argument(flag + ": '" + s + "' is not a bit pattern 0xXXXXXXXX");
  return *u;
}

void write_vector(const std::string& out, const vectors::Vector& v, const std::string& generator,
                  const nlohmann::json& params) {
  vectors::VectorWriter w(out, vectors::make_provenance("vectors", generator, 0, params.dump()));
  w.write(v);
  w.commit();
}

struct SolveArgs {
  std::string goal, tmpl = "sphere", profile = "intended", other = "intended,eps=float", out, value = "0x3A51B717",
                    threshold = "0x0C000000";
  double timeout = 60;
};

int run_solve(const SolveArgs& a) {
  const auto goal = solver::find_goal(a.goal);
  if (!goal) throw std::invalid_argument("--goal: unknown goal '" + a.goal + "' (see quadcheck solve --help)");
  solver::GoalSpec g;
  g.goal = *goal;
  g.value = bits_arg("--value", a.value);
  g.threshold = bits_arg("--threshold", a.threshold);
  g.profile = profile_arg("--profile", a.profile);
  g.other = profile_arg("--other", a.other);
  const solver::Template& t = template_arg(a.tmpl);
  const solver::Found f = solver::solve(g, t, a.timeout);
  std::printf("goal %s template %s solver %s: %s in %.2f s%s%s\n", a.goal.c_str(), a.tmpl.c_str(),
              solver::solver_name().c_str(), solver::verdict_name(f.verdict), f.seconds,
              f.reason.empty() ? "" : " reason: ", f.reason.c_str());
  if (f.verdict == solver::Verdict::kUnsat) return kExitFailed;
  if (f.verdict == solver::Verdict::kUnknown) return kExitUnknown;
  nlohmann::json params{{"goal", a.goal},          {"template", a.tmpl},    {"solver", solver::solver_name()},
                        {"seconds", f.seconds},    {"timeout", a.timeout},  {"profile", core::to_spec(g.profile)},
                        {"replayed", "core model, goal met"}};
  if (g.goal == solver::Goal::kT0At || g.goal == solver::Goal::kT1At) params["value"] = a.value;
  if (g.goal == solver::Goal::kTinyAHit) params["threshold"] = a.threshold;
  if (g.goal == solver::Goal::kProfileDiff) params["other"] = core::to_spec(g.other);
  write_vector(a.out, *f.vector, "quadcheck solve", params);
  std::printf("wrote %s (vector %s, replayed through the model: goal met)\n", a.out.c_str(), f.vector->id.c_str());
  return kExitOk;
}

struct EquivArgs {
  std::string x, y, tmpl = "sphere", out, profile = "intended";
  double timeout = 60;
};

solver::Version version_arg(const std::string& flag, const std::string& text, const core::Profile& arith) {
  std::string error;
  const auto v = solver::parse_version(text, arith, &error);
  if (!v) throw std::invalid_argument(flag + ": " + error);
  return *v;
}

int run_equiv(const EquivArgs& a) {
  const core::Profile arith = profile_arg("--profile", a.profile);
  const solver::Version vx = version_arg("X", a.x, arith), vy = version_arg("Y", a.y, arith);
  const solver::Template& t = template_arg(a.tmpl);
  const solver::Equivalence e = solver::equiv(vx, vy, t, a.timeout);
  for (const auto& s : e.steps) std::printf("  %s\n", s.c_str());
  const char* word = e.verdict == solver::Verdict::kUnsat  ? "equivalent"
                     : e.verdict == solver::Verdict::kSat ? "different"
                                                           : "unknown";
  std::printf("%s vs %s on template %s: %s (%s, %s, %.2f s)\n", a.x.c_str(), a.y.c_str(), a.tmpl.c_str(), word,
              e.stage.c_str(), solver::solver_name().c_str(), e.seconds);
  if (e.verdict == solver::Verdict::kUnsat) return kExitOk;
  if (e.verdict == solver::Verdict::kUnknown) return kExitUnknown;
  if (!a.out.empty()) {
    write_vector(a.out, *e.vector, "quadcheck equiv",
                 {{"x", a.x}, {"y", a.y}, {"profile", core::to_spec(arith)}, {"template", a.tmpl},
                  {"solver", solver::solver_name()}, {"seconds", e.seconds}, {"timeout", a.timeout},
                  {"replayed", "words differ"}});
    std::printf("wrote %s (distinguishing vector, replayed: the words differ)\n", a.out.c_str());
  }
  return kExitFailed;
}

std::string goal_help() {
  std::string s = "Goal:";
  for (const auto& g : solver::goals()) s += "\n  " + std::string(g.name) + ": " + std::string(g.what);
  return s;
}
std::string version_help() {
  std::string s = "A version: a profile (name or spec: the model), a float variant (";
  bool first = true;
  for (const auto& v : variants::variants())
    if (v.spec.precision == variants::Precision::kFloat) {
      s += std::string(first ? "" : ", ") + std::string(v.name);
      first = false;
    }
  s += "; run under --profile), or mutant:ID, a mutant of gate/mutation/mutate.py:";
  for (const auto& m : solver::mutants()) s += "\n  mutant:" + std::string(m.id) + "  " + std::string(m.text);
  return s;
}
std::string template_help() {
  std::string s = "Template (structure fixed, a few words free):";
  for (const auto& t : solver::templates()) s += "\n  " + std::string(t.name) + ": " + std::string(t.what);
  return s;
}

}  // namespace

void register_solve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  auto* cmd = app.add_subcommand("solve", "Finds a vector meeting a goal with the SMT solver (z3, QF_FP), replays it "
                                          "through the model and writes it. Exit 0 found, 1 unsat, 3 unknown (time-out)");
  cmd->add_option("--goal", args->goal, goal_help())->required();
  cmd->add_option("--template", args->tmpl, template_help());
  cmd->add_option("--timeout", args->timeout, "Seconds per query (default 60)")->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", args->out, "Vector file to write when found (replaced atomically)")->required();
  cmd->add_option("--profile", args->profile, "Profile the goal is stated in (default intended)");
  cmd->add_option("--other", args->other, "Second profile, for profile-diff (default intended,eps=float)");
  cmd->add_option("--value", args->value, "t0-at/t1-at: the float, as 0xXXXXXXXX (default 0x3A51B717)");
  cmd->add_option("--threshold", args->threshold, "tiny-a-hit: |A| bound, as 0xXXXXXXXX (default 0x0C000000)");
  cmd->callback([args] { run_job("solve", [args] { return run_solve(*args); }); });
}

void register_equiv(CLI::App& app) {
  auto args = std::make_shared<EquivArgs>();
  auto* cmd = app.add_subcommand("equiv", "Proves two kernel versions (profiles, variants, mutants) give the same "
                                          "8 words on every input of a template (local sub-expressions first, then "
                                          "the path), or finds a vector where they differ. Exit 0 equivalent, "
                                          "1 different, 3 unknown (time-out)");
  cmd->add_option("X", args->x, version_help())->required();
  cmd->add_option("Y", args->y, "Second version (as X)")->required();
  cmd->add_option("--profile", args->profile, "Arithmetic of a variant or mutant (default intended)");
  cmd->add_option("--template", args->tmpl, template_help());
  cmd->add_option("--timeout", args->timeout, "Seconds per query (default 60)")->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", args->out, "Write the distinguishing vector here (replaced atomically)");
  cmd->callback([args] { run_job("equiv", [args] { return run_equiv(*args); }); });
}

}  // namespace quadcheck::cli
