// quadcheck gen: write a generated vector set.
#include <memory>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

struct GenArgs {
  std::string out;
  std::uint64_t seed = 1;
  std::string family = "default";
};

int run_gen(const GenArgs& a) {
  namespace qv = quadcheck::vectors;
  const qv::Family* fam = qv::find_family(a.family);
  if (!fam) throw std::runtime_error("quadcheck gen: unknown family \"" + a.family + "\"");
  qv::GenOptions opt;
  opt.seed = a.seed;
  const auto prov = qv::make_provenance("vectors", std::string(fam->name), a.seed, fam->params_json(opt));
  qv::VectorWriter w(a.out, prov);
  Progress progress("gen", "vectors");
  fam->generate(opt, [&](const qv::Vector& v) {
    w.write(v);
    progress.update(w.count());
  });
  w.commit();
  return kExitOk;
}

}  // namespace

void register_gen(CLI::App& app) {
  auto args = std::make_shared<GenArgs>();
  std::string fams;
  for (const auto& f : quadcheck::vectors::families())
    fams += "\n  " + std::string(f.name) + ": " + std::string(f.what);
  auto* cmd = app.add_subcommand("gen", "Write a generated set of test vectors (JSON Lines)");
  cmd->footer("Families:" + fams +
              "\nThe output is written to a temporary file and renamed into place when complete. "
              "The header's date is now, or SOURCE_DATE_EPOCH when set (for byte-identical files).");
  cmd->add_option("--out,-o", args->out, "Vector file to write (replaced atomically)")->required();
  cmd->add_option("--seed", args->seed,
                  "Seed of the random parts (unsigned 64-bit); the same seed gives the same vectors")
      ->capture_default_str();
  cmd->add_option("--family", args->family, "Generator family (see below)")->capture_default_str();
  cmd->callback([args] { run_job("gen", [args] { return run_gen(*args); }); });
}

}  // namespace quadcheck::cli
