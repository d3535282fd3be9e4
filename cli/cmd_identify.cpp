// quadcheck identify: which candidate profiles a result file matches (gate/identify.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "quadcheck/gate/identify.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

struct IdentifyArgs {
  std::string in, results, out;
};

int run_identify(const IdentifyArgs& a) {
  const gate::Identification id = gate::identify(a.in, a.results);
  if (!a.out.empty()) {
    vectors::AtomicWriter w(a.out);
    w.write(gate::to_json(id));
    w.commit();
  }
  if (!id.matches.empty()) {
    std::string names;
    for (const auto& m : id.matches) names += (names.empty() ? "" : ", ") + m;
    std::printf("identify: %zu vectors match %s\n", id.vectors, names.c_str());
    return kExitOk;
  }
  std::printf("identify: no candidate matches; nearest %s (%zu of %zu vectors differ)\n", id.nearest.c_str(),
              id.nearest_mismatches, id.vectors);
  for (const auto& e : id.options)
    std::printf("  %-5s %s vs %s: %zu separating vectors, results agree with %s on %zu, %s on %zu, neither on %zu\n",
                e.option.c_str(), e.nearest_value.c_str(), e.alternative_value.c_str(), e.separating,
                e.nearest_value.c_str(), e.agree_nearest, e.alternative_value.c_str(), e.agree_alternative,
                e.agree_neither);
  return kExitFailed;
}

}  // namespace

void register_identify(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  auto* cmd = app.add_subcommand("identify", "Which platform profiles a result file matches bit for bit");
  cmd->add_option("--in,-i", args->in, "Vector file (the gate set)")->required();
  cmd->add_option("--results,-r", args->results, "Result file of the backend (board, C simulation, ...)")->required();
  cmd->add_option("--out,-o", args->out, "Write the answer as JSON (matches, nearest, per-option evidence)");
  cmd->footer("Exit status 0 when some candidate matches, 1 when none does, 2 on bad input. "
              "docs/hardware.md, \"How to read identify\".");
  cmd->callback([args] { run_job("identify", [args] { return run_identify(*args); }); });
}

}  // namespace quadcheck::cli
