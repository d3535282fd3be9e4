// quadcheck invsqrt: exhaustive check of the kernel's calcInvSqRoot on every
// binary32 input (issue 3, section 6). The computation is
// oracle::invsqrt::sweep; this file turns its result into JSON and a table.
//
// JSON schema "quadcheck.invsqrt/1" (documented in docs/invsqrt.md). A float
// is written as a value object {"hex": "0x3F800000", "dec": "1", "hexfloat":
// "0x1p+0"}; "dec" has 9 significant digits (enough to read the float back)
// or reads inf, -inf, nan.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/invsqrt.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/invsqrt_check.hpp"

namespace quadcheck::cli {
namespace {

namespace iv = oracle::invsqrt;
using nlohmann::json;

std::string hex32(std::uint32_t u) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIX32, u);
  return b;
}

std::string dec(float x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char b[48];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(x));
  return b;
}

std::string hexfloat(float x) {
  if (std::isnan(x)) return "nan";
  char b[48];
  std::snprintf(b, sizeof b, "%a", static_cast<double>(x));
  return b;
}

json value(std::uint32_t u) {
  const float x = core::from_bits(u);
  return {{"hex", hex32(u)}, {"dec", dec(x)}, {"hexfloat", hexfloat(x)}};
}

json extreme_json(const iv::Extreme& e) {
  if (!e.set) return nullptr;
  return {{"rel_err", e.rel_err},
          {"rel_err_exact", e.rel_err_exact},
          {"rel_err_double", e.rel_err_double},
          {"input", value(e.input)},
          {"output", value(e.output)},
          {"attained_by", e.attained_by},
          {"candidates_rechecked", e.candidates}};
}

json err_json(const iv::ErrStats& s) {
  return {{"results", s.count}, {"min", extreme_json(s.min)}, {"max", extreme_json(s.max)}};
}

json scale_json(const iv::ProfileResult& p) {
  json broken = json::array();
  std::uint64_t checked = 0;
  for (int e = 1; e < 255; ++e) {
    const iv::Binade& b = p.binades[e];
    if (b.inputs == 0) continue;
    ++checked;
    if (b.scale_mismatches == 0) continue;
    broken.push_back({{"biased_exponent", e},
                      {"inputs", b.inputs},
                      {"mismatches", b.scale_mismatches},
                      {"first_mismatch", value(b.first_mismatch)},
                      {"rel_err_min", b.min_rel_err},
                      {"rel_err_min_input", value(b.min_input)},
                      {"rel_err_max", b.max_rel_err},
                      {"rel_err_max_input", value(b.max_input)}});
  }
  return {{"reference_exponents", {iv::SweepResult::kRefEvenExp, iv::SweepResult::kRefOddExp}},
          {"binades_checked", checked},
          {"holds", broken.empty()},
          {"broken_binades", broken}};
}

json classes_json(const iv::ProfileResult& p) {
  json out = json::array();
  for (int c = 0; c < iv::kInClasses; ++c) {
    if (p.inputs[c] == 0) continue;
    json outs = json::array();
    for (int o = 0; o < iv::kOutClasses; ++o) {
      const iv::Cell& cell = p.cells[c][o];
      if (cell.count == 0) continue;
      outs.push_back({{"class", iv::out_class_name(static_cast<iv::OutClass>(o))},
                      {"count", cell.count},
                      {"first_input", value(cell.first_input)},
                      {"last_input", value(cell.last_input)},
                      {"min", {{"input", value(cell.min_output_input)}, {"output", value(cell.min_output)}}},
                      {"max", {{"input", value(cell.max_output_input)}, {"output", value(cell.max_output)}}}});
    }
    out.push_back({{"input_class", iv::in_class_name(static_cast<iv::InClass>(c))},
                   {"inputs", p.inputs[c]},
                   {"outputs", outs}});
  }
  return out;
}

json nan_json(const iv::ProfileResult& p, int mode) {
  json out = json::array();
  for (int c = 0; c < iv::kInClasses; ++c)
    for (int r = 0; r < iv::kNanRels; ++r) {
      const iv::NanCell& n = p.nan[mode][c][r];
      if (n.count == 0) continue;
      out.push_back({{"input_class", iv::in_class_name(static_cast<iv::InClass>(c))},
                     {"relation", iv::nan_rel_name(static_cast<iv::NanRel>(r))},
                     {"count", n.count},
                     {"example", {{"input", value(n.example_input)}, {"output", value(n.example_output)}}}});
    }
  return out;
}

json to_json(const iv::SweepResult& r, const std::string& command) {
  json profiles = json::array();
  for (const auto& per_read : r.profiles)
    for (const iv::ProfileResult& p : per_read) {
      profiles.push_back(
          {{"profile", iv::profile_label(p.id)},
           {"core_profile",
            {{"x86", core::to_spec(iv::to_core_profile(p.id, core::NanMode::kX86))},
             {"canonical", core::to_spec(iv::to_core_profile(p.id, core::NanMode::kCanonical))}}},
           {"positive_normal", err_json(p.pos_normal)},
           {"positive_subnormal", err_json(p.pos_subnormal)},
           {"scale_invariance", scale_json(p)},
           {"classes", classes_json(p)},
           {"nan_outputs", {{"x86", nan_json(p, 0)}, {"canonical", nan_json(p, 1)}}}});
    }
  json neg = json::object();
  for (int s = 0; s < 2; ++s) {
    const iv::NegationCheck& n = r.negation[s];
    neg[s ? "ftz" : "ieee"] = {{"negated", n.negated},
                               {"both_nan", n.both_nan},
                               {"both_nan_same_encoding", n.same_nan},
                               {"other", n.other},
                               {"first_other", n.other ? value(n.first_other) : json(nullptr)}};
  }
  return {{"schema", "quadcheck.invsqrt/1"},
          {"command", command},
          {"function", "calcInvSqRoot (core::inv_sqrt)"},
          {"magic", hex32(core::kInvSqrtMagic)},
          {"range", {{"begin", hex32(static_cast<std::uint32_t>(r.begin))},
                     {"end", r.end == 0x1'0000'0000ull ? std::string("0x100000000")
                                                       : hex32(static_cast<std::uint32_t>(r.end))},
                     {"inputs", r.inputs}}},
          {"threads", r.threads},
          {"odd_profiles", r.odd_evaluated ? "evaluated on every input"
                                           : "negation of lp64-even where that is not a NaN (proven "
                                             "identity), evaluated where it is"},
          {"seconds", r.seconds},
          {"checks",
           {{"int32_read_is_lp64_with_sign_as_beyond",
             {{"mismatches", r.int32_identity_mismatches},
              {"first_mismatch", r.int32_identity_mismatches ? value(r.first_int32_identity_mismatch)
                                                             : json(nullptr)}}},
            {"lp64_odd_negates_even", neg}}},
          {"profiles", profiles}};
}

std::string ext_cell(const iv::Extreme& e) {
  if (!e.set) return "-";
  char b[96];
  std::snprintf(b, sizeof b, "%+.6e at %s (%s)", e.rel_err, hex32(e.input).c_str(),
                dec(core::from_bits(e.input)).c_str());
  return b;
}

void print_table(const iv::SweepResult& r) {
  std::printf("calcInvSqRoot on %" PRIu64 " inputs [%s, %s), %u threads, row passes: %s, %.1f s\n", r.inputs,
              hex32(static_cast<std::uint32_t>(r.begin)).c_str(),
              r.end == 0x1'0000'0000ull ? "0x100000000" : hex32(static_cast<std::uint32_t>(r.end)).c_str(),
              r.threads, r.simd.c_str(), r.seconds);
  std::printf("\nRelative error y*sqrt(x)-1 over positive normal inputs (exact recheck):\n");
  std::printf("%-30s %-44s %-44s %s\n", "profile", "max", "min", "x4 scale invariance");
  for (const auto& per_read : r.profiles)
    for (const iv::ProfileResult& p : per_read) {
      std::string inv = "holds";
      int nb = 0;
      std::string where;
      for (int e = 1; e < 255; ++e)
        if (p.binades[e].scale_mismatches) {
          if (nb < 4) {
            if (!where.empty()) where += ',';
            where += std::to_string(e);
          }
          ++nb;
        }
      if (nb) inv = "breaks in " + std::to_string(nb) + " binade(s): E=" + where + (nb > 4 ? ",..." : "");
      std::printf("%-30s %-44s %-44s %s\n", iv::profile_label(p.id).c_str(),
                  ext_cell(p.pos_normal.max).c_str(), ext_cell(p.pos_normal.min).c_str(), inv.c_str());
    }

  std::printf("\nSpecial inputs (nan=x86; nan=canonical gives 0x7FC00000 for every NaN):\n");
  const std::uint32_t specials[] = {0x00000000u, 0x80000000u, 0x7F800000u, 0xFF800000u, 0x7FC00000u,
                                    0x00000001u, 0x3F800000u};
  std::printf("%-30s", "profile");
  for (std::uint32_t s : specials) std::printf(" %-24s", (dec(core::from_bits(s)) + " " + hex32(s)).c_str());
  std::printf("\n");
  for (const auto& per_read : r.profiles)
    for (const iv::ProfileResult& p : per_read) {
      std::printf("%-30s", iv::profile_label(p.id).c_str());
      for (std::uint32_t s : specials) {
        const float y = iv::eval(p.id, core::NanMode::kX86, core::from_bits(s));
        std::printf(" %-24s", (dec(y) + " " + hex32(core::bits(y))).c_str());
      }
      std::printf("\n");
    }

  std::printf("\nOutput classes (count, output range) for subnormal and negative inputs:\n");
  const iv::InClass shown[] = {iv::InClass::kPosSub, iv::InClass::kNegSub, iv::InClass::kNegNormal};
  for (const auto& per_read : r.profiles)
    for (const iv::ProfileResult& p : per_read)
      for (iv::InClass c : shown) {
        const int ci = static_cast<int>(c);
        if (p.inputs[ci] == 0) continue;
        std::printf("%-30s %-11s", iv::profile_label(p.id).c_str(), std::string(iv::in_class_name(c)).c_str());
        for (int o = 0; o < iv::kOutClasses; ++o) {
          const iv::Cell& cell = p.cells[ci][o];
          if (cell.count == 0) continue;
          const bool isnan = o == static_cast<int>(iv::OutClass::kNan);
          std::printf(" %s:%" PRIu64, std::string(iv::out_class_name(static_cast<iv::OutClass>(o))).c_str(),
                      cell.count);
          if (!isnan && cell.min_output != cell.max_output)
            std::printf("[%s,%s]", dec(core::from_bits(cell.min_output)).c_str(),
                        dec(core::from_bits(cell.max_output)).c_str());
          else if (!isnan)
            std::printf("[%s]", dec(core::from_bits(cell.min_output)).c_str());
        }
        std::printf("\n");
      }
  if (r.int32_identity_mismatches || r.negation[0].other || r.negation[1].other)
    std::printf("\nWARNING: structural checks failed (see JSON \"checks\")\n");
}

std::uint64_t parse_bound(const std::string& s, const char* what) {
  std::size_t pos = 0;
  std::uint64_t v = 0;
  try {
    v = std::stoull(s, &pos, 0);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != s.size() || v > 0x1'0000'0000ull)
    throw std::runtime_error(std::string("quadcheck invsqrt: ") + what + " '" + s +
                             "' is not an integer in [0, 0x100000000]");
  return v;
}

}  // namespace

void register_invsqrt(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "invsqrt",
      "Exhaustive check of the kernel's fast inverse square root (calcInvSqRoot, magic 0x5F3759DF, "
      "one Newton step) on every binary32 input, under read=int32 / lp64 with an even or odd word "
      "beyond y, each with sub=ieee and sub=ftz, against 1/sqrt(x). Prints a table; --out writes "
      "the full result as JSON (schema quadcheck.invsqrt/1, see docs/invsqrt.md).");
  struct Opts {
    std::string out;
    unsigned threads = 0;
    std::string begin = "0", end = "0x100000000";
    bool full = false;
    bool scalar = false;
    std::string simd_target;
    bool list_targets = false;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option("--out", opts->out, "Write the JSON result to FILE")->type_name("FILE.json");
  cmd->add_option("--threads", opts->threads, "Worker threads (default: all hardware threads)")
      ->check(CLI::Range(0u, 256u));
  cmd->add_option("--begin", opts->begin,
                  "First input encoding of the range (default 0; hex 0x... or decimal)");
  cmd->add_option("--end", opts->end, "End of the range, exclusive (default 0x100000000 = all inputs)");
  cmd->add_flag("--full", opts->full,
                "Run the model for the lp64-odd profiles on every input too, and check on each that "
                "it is the negation of lp64-even (by default that proven identity gives the odd "
                "results where the even one is not a NaN; about 1.4x the time)");
  cmd->add_flag("--scalar", opts->scalar,
                "Run the row passes as scalar loops instead of the SIMD kernels (the same output; "
                "for checking that, docs/invsqrt.md)");
  cmd->add_option("--simd-target", opts->simd_target,
                  "Highway target of the SIMD kernels (default: the best this CPU runs), e.g. AVX3, "
                  "AVX2, SSE4, EMU128; not recorded in the JSON, which does not depend on it")
      ->excludes("--scalar");
  cmd->add_flag("--simd-targets", opts->list_targets,
                "Print the SIMD targets this CPU runs (best first), one a line, and exit");
  cmd->callback([opts, &app]() {
    (void)app;
    run_job("invsqrt", [opts]() {
      if (opts->list_targets) {
        for (const std::string& t : iv::simd_targets()) std::printf("%s\n", t.c_str());
        return kExitOk;
      }
      iv::SweepOptions so;
      so.begin = parse_bound(opts->begin, "--begin");
      so.end = parse_bound(opts->end, "--end");
      if (so.begin >= so.end) throw std::runtime_error("quadcheck invsqrt: empty range (--begin >= --end)");
      so.threads = opts->threads;
      so.evaluate_odd = opts->full;
      so.simd = !opts->scalar;
      so.simd_target = opts->simd_target;
      const bool show = isatty(fileno(stderr)) != 0 && so.end - so.begin >= (1ull << 28);
      if (show)
        so.progress = [](std::uint64_t done, std::uint64_t total) {
          std::fprintf(stderr, "\rquadcheck invsqrt: %5.1f%%", 100.0 * static_cast<double>(done) /
                                                                    static_cast<double>(total));
          std::fflush(stderr);
        };
      // Open the output before the long run, so a bad path fails at once.
      std::ofstream out;
      if (!opts->out.empty()) {
        out.open(opts->out);
        if (!out) throw std::runtime_error("quadcheck invsqrt: cannot write " + opts->out);
      }
      const iv::SweepResult r = iv::sweep(so);
      if (show) std::fprintf(stderr, "\r%40s\r", "");
      std::string command = "quadcheck invsqrt";
      if (so.begin != 0) command += " --begin " + opts->begin;
      if (so.end != 0x1'0000'0000ull) command += " --end " + opts->end;
      if (opts->threads) command += " --threads " + std::to_string(opts->threads);
      if (opts->full) command += " --full";
      if (!opts->out.empty()) command += " --out " + opts->out;
      if (!opts->out.empty()) {
        out << to_json(r, command).dump(2) << '\n';
        out.close();
        if (!out) throw std::runtime_error("quadcheck invsqrt: error writing " + opts->out);
      }
      print_table(r);
      const bool ok = r.int32_identity_mismatches == 0 && r.negation[0].other == 0 &&
                      r.negation[1].other == 0;
      return ok ? kExitOk : kExitFailed;
    });
  });
}

}  // namespace quadcheck::cli
