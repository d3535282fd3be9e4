// quadcheck bounds: the error-bound report. Generates vectors of each family,
// runs the model with its trace, bounds its rounding error (oracle::bound)
// and measures the error exactly (oracle::check), then tallies bound /
// observed per family and field (reports/tightness.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/reports/tightness.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;

struct BoundsArgs {
  std::vector<std::string> families;  // empty: every family
  std::string rays = "camera";
  std::int64_t count = 200;
  int quads_per_vector = 1;
  std::uint64_t seed = 1;
  std::string profile = "intended";
  std::string method = "enclosure";
  std::string out;  // JSON report; empty: none
};

// Columns: the seven per-quadric fields, then the hit's.
const std::vector<std::string> kFields = qo::field_names();

int run_bounds(const BoundsArgs& a) {
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck bounds: bad --profile \"" + a.profile + "\" (see --help)");
  qo::BoundMethod method{};
  if (!qo::parse_method(a.method, &method))
    throw std::runtime_error("quadcheck bounds: bad --bound-method \"" + a.method + "\" (enclosure or running)");
  if (!qv::find_ray_kind(a.rays)) throw std::runtime_error("quadcheck bounds: unknown ray kind \"" + a.rays + "\"");
  if (a.count < 1) throw std::runtime_error("quadcheck bounds: --count must be at least 1");
  if (a.quads_per_vector < 1 || a.quads_per_vector > 50)
    throw std::runtime_error("quadcheck bounds: --quads-per-vector must be in 1..50");
  std::vector<const qv::Family*> fams;
  if (a.families.empty()) {
    for (const qv::Family& f : qv::families()) fams.push_back(&f);
  } else {
    for (const std::string& name : a.families) {
      const qv::Family* f = qv::find_family(name);
      if (!f) throw std::runtime_error("quadcheck bounds: unknown family \"" + name + "\"");
      fams.push_back(f);
    }
  }
  // Opened first, so that an unwritable path fails before the work.
  std::unique_ptr<qv::AtomicWriter> out;
  if (!a.out.empty()) out = std::make_unique<qv::AtomicWriter>(a.out);

  qv::GenOptions opt;
  opt.seed = a.seed;
  opt.rays = a.rays;
  opt.count = a.count;
  opt.quads_per_vector = a.quads_per_vector;
  reports::TightnessReport rep(kFields);
  Progress progress("bounds", "vectors");
  std::uint64_t done = 0, undefined = 0;
  for (const qv::Family* fam : fams) {
    const std::string name(fam->name);
    fam->generate(opt, [&](const qv::Vector& v) {
      core::Trace tr;
      core::evaluate(v.input(), *prof, &tr);
      const qo::VectorBounds b = qo::bound(v, tr, *prof, method);
      progress.update(++done);
      if (!b.defined) {
        ++undefined;
        return;
      }
      rep.add_vector(name, b.any_at_risk());
      const qo::BoundsCheck c = qo::check(v, tr, *prof, b);
      auto add = [&](std::size_t field, const qo::FieldCheck& f) {
        if (f.defined) rep.add(name, field, f.bound, f.observed, f.within);
      };
      for (const auto& q : c.quads)
        for (std::size_t k = 0; k < qo::kQuadFields; ++k) add(k, q[k]);
      if (c.same_hit) {
        add(7, c.t);
        for (std::size_t k = 0; k < 3; ++k) add(8, c.point[k]), add(9, c.normal[k]);
      }
    });
  }
  progress.finish();
  std::printf("quadcheck bounds: %llu vectors (%llu outside the kernel's domain), profile %s, method %s\n",
              static_cast<unsigned long long>(done), static_cast<unsigned long long>(undefined),
              core::profile_name(*prof).c_str(), qo::method_name(method));
  std::printf("bound / observed error per family and field; n = samples with observed > 0; exact = observed 0;\n"
              "inf = no finite bound; violated = observed > bound (a bound bug)\n\n%s",
              rep.table().c_str());
  const std::uint64_t bad = rep.violations();
  std::printf("\nviolations: %llu\n", static_cast<unsigned long long>(bad));
  if (out) {
    out->write(rep.json());
    out->commit();
  }
  if (bad > 0) {
    std::fprintf(stderr, "quadcheck bounds: %llu bound violations: an oracle bug, please report\n",
                 static_cast<unsigned long long>(bad));
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

void register_bounds(CLI::App& app) {
  auto args = std::make_shared<BoundsArgs>();
  auto* cmd = app.add_subcommand(
      "bounds", "Error-bound report: the rigorous bound against the exact error, per family and output field");
  cmd->add_option("--family", args->families,
                  "Generator family (repeatable; see `quadcheck gen --help`); default: every family");
  cmd->add_option("--rays", args->rays, "Ray kind for the surface families")->capture_default_str();
  cmd->add_option("--count", args->count, "Vectors per surface family (default ignores it)")->capture_default_str();
  cmd->add_option("--quads-per-vector", args->quads_per_vector, "Quadrics per vector, 1..50")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the generators")->capture_default_str();
  cmd->add_option("--profile,-p", args->profile, "Core profile (as for eval)")->capture_default_str();
  cmd->add_option("--bound-method", args->method,
                  "enclosure or running (docs/error-analysis.md, \"Two methods\")")
      ->capture_default_str();
  cmd->add_option("--out,-o", args->out, "Also write the report as JSON (replaced atomically)");
  cmd->footer(
      "Prints one row per family and field: samples, the median, 99th percentile and maximum of bound / "
      "observed error, fields computed exactly, fields without a finite bound, violations. Exit status 0 "
      "when every bound held, 1 on a violation (an oracle bug), 2 on bad input.");
  cmd->callback([args] { run_job("bounds", [args] { return run_bounds(*args); }); });
}

}  // namespace quadcheck::cli
