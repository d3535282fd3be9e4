// quadcheck gen: write a generated vector set.
#include <cmath>
#include <memory>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "quadcheck/gate/gate_set.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/shard.hpp"
#include "shard_flag.hpp"

namespace quadcheck::cli {
namespace {

struct GenArgs {
  std::string out;
  std::uint64_t seed = 1;
  std::string family = "default";
  std::string set;  // --set gate: the gate set (gate/gate_set.hpp)
  quadcheck::vectors::Shard shard;  // --shard K/N (vectors/shard.hpp); 1/1: all
  std::string rays = "camera";
  std::int64_t count = 400;
  int quads_per_vector = 1;
  double scale = 1.0;
  int width = 20, height = 20;
  bool surface_options_given = false;  // any of --rays ... --height on the command line
};

int run_gen(const GenArgs& a) {
  namespace qv = quadcheck::vectors;
  const qv::Shard shard = a.shard;
  std::uint64_t pos = 0;  // in the whole set
  if (!a.set.empty()) {
    if (a.set != "gate") throw std::runtime_error("quadcheck gen: unknown set \"" + a.set + "\" (known: gate)");
    if (a.surface_options_given || a.family != "default")
      throw std::runtime_error("quadcheck gen: --set gate takes only --out and --seed");
    const gate::GateSet set = gate::make_gate_set(a.seed);
    qv::VectorWriter w(a.out, qv::make_provenance("vectors", "gate", a.seed,
                                                  qv::with_shard(gate::gate_set_params_json(set, a.seed), shard)));
    for (const auto& v : set.vectors)
      if (shard.holds(pos++)) w.write(v);
    w.commit();
    return kExitOk;
  }
  const qv::Family* fam = qv::find_family(a.family);
  if (!fam) throw std::runtime_error("quadcheck gen: unknown family \"" + a.family + "\"");
  if (fam->name == "default" && a.surface_options_given)
    throw std::runtime_error(
        "quadcheck gen: --rays, --count, --quads-per-vector, --scale, --width and --height apply to the "
        "surface families, not to default");
  if (!qv::find_ray_kind(a.rays)) throw std::runtime_error("quadcheck gen: unknown ray kind \"" + a.rays + "\"");
  if (a.count < 1) throw std::runtime_error("quadcheck gen: --count must be at least 1");
  if (a.quads_per_vector < 1 || a.quads_per_vector > 50)
    throw std::runtime_error("quadcheck gen: --quads-per-vector must be in 1..50");
  if (!std::isfinite(a.scale) || a.scale == 0)
    throw std::runtime_error("quadcheck gen: --scale must be finite and nonzero");
  if (a.width < 1 || a.height < 1 || a.width > 4096 || a.height > 4096)
    throw std::runtime_error("quadcheck gen: --width and --height must be in 1..4096");
  qv::GenOptions opt;
  opt.seed = a.seed;
  opt.rays = a.rays;
  opt.count = a.count;
  opt.quads_per_vector = a.quads_per_vector;
  opt.scale = a.scale;
  opt.width = a.width;
  opt.height = a.height;
  const auto prov =
      qv::make_provenance("vectors", std::string(fam->name), a.seed, qv::with_shard(fam->params_json(opt), shard));
  qv::VectorWriter w(a.out, prov);
  Progress progress("gen", "vectors");
  fam->generate(opt, [&](const qv::Vector& v) {
    if (!shard.holds(pos++)) return;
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
  std::string rays;
  for (const auto& r : quadcheck::vectors::ray_kinds())
    rays += "\n  " + std::string(r.name) + ": " + std::string(r.what);
  auto* cmd = app.add_subcommand("gen", "Write a generated set of test vectors (JSON Lines)");
  cmd->footer("Families:" + fams + "\nRay kinds (--rays, for every family but default):" + rays +
              "\nThe output is written to a temporary file and renamed into place when complete. "
              "The header's date is now, or SOURCE_DATE_EPOCH when set (for byte-identical files).");
  cmd->add_option("--out,-o", args->out, "Vector file to write (replaced atomically)")->required();
  cmd->add_option("--seed", args->seed,
                  "Seed of the random parts (unsigned 64-bit); the same seed gives the same vectors")
      ->capture_default_str();
  cmd->add_option("--family", args->family, "Generator family (see below)")->capture_default_str();
  cmd->add_option("--set", args->set,
                  "gate: the release gate set (deterministic, seeded, at most 20000 vectors; docs/gate.md)");
  add_shard_flag(cmd, &args->shard,
                  "Write only shard K of N (K/N): the vectors at positions p with p % N == K - 1 of the "
                  "whole set, recorded in the header; eval and judge then know each vector's position "
                  "and `quadcheck merge` adds the shards' judge summaries");
  CLI::Option* opts[] = {
      cmd->add_option("--rays", args->rays, "Ray kind (see below)")->capture_default_str(),
      cmd->add_option("--count", args->count, "Number of vectors")->capture_default_str(),
      cmd->add_option("--quads-per-vector", args->quads_per_vector,
                      "Quadrics per vector (1-50): the target first, then others of the family")
          ->capture_default_str(),
      cmd->add_option("--scale", args->scale,
                      "Multiply every coefficient by this factor, sign included (e.g. 1e-20, -3), then round")
          ->capture_default_str(),
      cmd->add_option("--width", args->width, "Camera image width in pixels")->capture_default_str(),
      cmd->add_option("--height", args->height, "Camera image height in pixels")->capture_default_str(),
  };
  cmd->callback([args, opts] {
    for (const CLI::Option* o : opts)
      if (o->count() > 0) args->surface_options_given = true;
    run_job("gen", [args] { return run_gen(*args); });
  });
}

}  // namespace quadcheck::cli
