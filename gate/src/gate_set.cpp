// The gate vector set (gate_set.hpp). Each section builds candidates for one
// purpose and states the claim each must meet; the model replays every
// candidate and only those whose claim holds are kept.
#include "quadcheck/gate/gate_set.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/gate/candidates.hpp"
#include "quadcheck/gate/order.hpp"
#include "quadcheck/solver/goal.hpp"
#include "solver_vectors.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/random.hpp"

namespace quadcheck::gate {

std::string purpose_of(std::string_view id) {
  constexpr std::string_view kPrefix = "gate/";
  if (id.substr(0, kPrefix.size()) != kPrefix) return "other";
  id.remove_prefix(kPrefix.size());
  const auto slash = id.find('/');
  if (slash == std::string_view::npos || slash == 0) return "other";
  return std::string(id.substr(0, slash));
}

namespace {

namespace qv = quadcheck::vectors;
using core::bits;
using core::from_bits;
using qv::Coeffs;
using core::step_ulps;
using qv::Vector;

const core::Profile kIntended{};

core::Output run(const Vector& v, const core::Profile& p = kIntended) { return core::evaluate(v.input(), p); }

core::Trace trace_of(const Vector& v, const core::Profile& p = kIntended) {
  core::Trace t{};
  core::evaluate(v.input(), p, &t);
  return t;
}

bool same(const core::Output& a, const core::Output& b) {
  if (a.status != b.status) return false;
  for (std::size_t k = 0; k < core::layout::kOutWords; ++k)
    if (bits(a.words[k]) != bits(b.words[k])) return false;
  return true;
}

int index_of(const core::Output& o) { return o.hit() ? static_cast<int>(o.words[core::layout::kOutIndex]) : -1; }

std::string hex(float x) { return qv::format_bits(bits(x)); }

Vector make(core::Ray ray, std::vector<Coeffs> quads) {
  Vector v;
  v.ray = ray;
  v.num_quads = static_cast<std::int32_t>(quads.size());
  v.quads = std::move(quads);
  return v;
}

core::Ray ray_of(float px, float py, float pz, float dx, float dy, float dz) {
  core::Ray r;
  r.origin = {px, py, pz};
  r.direction = {dx, dy, dz};
  return r;
}

// The ray of most constructions: from the origin along +z, so that
// A = h, B = 2 i, C = j for a quadric whose only non-zero words are h, i, j.
const core::Ray kAxis = ray_of(0, 0, 0, 0, 0, 1);

Coeffs hij(float h, float i, float j) {
  Coeffs c{};
  c[core::layout::kH] = h;
  c[core::layout::kI] = i;
  c[core::layout::kJ] = j;
  return c;
}

// A unit-ish sphere hit from (0, 0, -5) along +z: t = 4 for radius 1.
const core::Ray kFront = ray_of(0, 0, -5, 0, 0, 1);

// Finds the float x' = x0 stepped by k ulps, |k| <= range, with bits(value(x'))
// == bits(target), assuming value is monotone in k over the range (up to
// rounding noise, which the final scan of +-64 ulps absorbs).
std::optional<float> solve_ulps(float x0, const std::function<float(float)>& value, float target,
                                std::int64_t range) {
  auto f = [&](std::int64_t k) { return static_cast<double>(value(step_ulps(x0, k))); };
  const double tgt = target;
  std::int64_t lo = -range, hi = range;
  const double flo = f(lo), fhi = f(hi);
  if (!(std::isfinite(flo) && std::isfinite(fhi))) return std::nullopt;
  const bool up = fhi > flo;
  if (up ? (tgt < flo || tgt > fhi) : (tgt > flo || tgt < fhi)) return std::nullopt;
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    const double fm = f(mid);
    if (!std::isfinite(fm)) return std::nullopt;
    if ((fm < tgt) == up) lo = mid;
    else hi = mid;
  }
  for (std::int64_t d = 0; d <= 64; ++d)
    for (std::int64_t k : {lo - d, hi + d}) {
      const float x = step_ulps(x0, k);
      if (bits(value(x)) == bits(target)) return x;
    }
  return std::nullopt;
}

class Builder {
 public:
  explicit Builder(std::uint64_t seed) : rng_(seed) {}

  // Keeps v as gate/<purpose>/<detail> when `claim` holds for it.
  bool add(const std::string& purpose, const std::string& detail, Vector v, bool claim) {
    if (!claim) {
      ++set_.dropped;
      return false;
    }
    v.id = "gate/" + purpose + "/" + detail;
    if (!ids_.insert(v.id).second) throw std::logic_error("gate set: duplicate id " + v.id);
    set_.vectors.push_back(std::move(v));
    ++set_.per_purpose[purpose];
    return true;
  }
  qv::Rng& rng() { return rng_; }
  GateSet& set() { return set_; }

 private:
  qv::Rng rng_;
  GateSet set_;
  std::set<std::string> ids_;
};

// ---- The count, the slots, the scan ------------------------------------------

// n spheres of radius 0.5 on the z axis at z = 20 + k (slot k), except slot
// `nearest`, which sits at z = 2: the ray from (0,0,-5) hits it first.
Vector row_of_spheres(int n, int nearest) {
  std::vector<Coeffs> q;
  for (int k = 0; k < n; ++k) q.push_back(qv::sphere(0, 0, k == nearest ? 2.0 : 20.0 + k, 0.5));
  return make(kFront, q);
}

void section_count(Builder& b) {
  {
    Vector v = make(kFront, {});
    for (std::size_t k = 0; k < 8; ++k) v.out_init[k] = static_cast<float>(k + 1);
    const auto o = run(v);
    b.add("num_quads", "0", v, o.status == core::Status::kOk && !o.hit() && bits(o.words[1]) == bits(2.0F));
  }
  for (int n : {1, 49, 50}) {
    Vector v = row_of_spheres(n, n - 1);
    b.add("num_quads", std::to_string(n), v, index_of(run(v)) == n - 1);
  }
  {
    Vector v = row_of_spheres(51, 0);
    v.out_init[3] = 7.0F;
    b.add("num_quads", "51", v, run(v).status == core::Status::kCountTooLarge);
  }
  for (std::int32_t n : {-1, -50, std::numeric_limits<std::int32_t>::min()}) {
    Vector v = make(kFront, {});
    v.num_quads = n;
    v.out_init[5] = 3.0F;
    b.add("num_quads", "neg" + std::to_string(-static_cast<std::int64_t>(n)), v,
          run(v).status == core::Status::kCountNegative);
  }
  for (int s : {0, 1, 48, 49}) {
    Vector v = row_of_spheres(50, s);
    b.add("slot", "nearest" + std::to_string(s) + "of50", v, index_of(run(v)) == s);
  }
  {  // only slot 49 is hit; every other slot is a plane (A = 0, skipped)
    Vector v = row_of_spheres(50, 49);
    for (int k = 0; k < 49; ++k) {
      Coeffs plane{};
      plane[core::layout::kD] = 0.5F;  // x = -1: A = 0 on this ray
      plane[core::layout::kJ] = 1.0F;
      v.quads[static_cast<std::size_t>(k)] = plane;
    }
    b.add("slot", "only49", v, index_of(run(v)) == 49);
  }
  {  // slot 0 only: the rest miss (disc < 0)
    Vector v = row_of_spheres(50, 0);
    for (int k = 1; k < 50; ++k) v.quads[static_cast<std::size_t>(k)] = qv::sphere(3, 0, 0, 0.5);
    b.add("slot", "only0", v, index_of(run(v)) == 0);
  }
}

// Candidates equal to 0 (a skipped quadric leaves t_finals[x] = 0) before the hit.
void section_zero_candidates(Builder& b) {
  Coeffs plane{};
  plane[core::layout::kD] = 0.5F;
  plane[core::layout::kJ] = 1.0F;
  const Coeffs behind = qv::sphere(0, 0, -8, 1);  // both roots negative: t1 < eps
  const Coeffs miss = qv::sphere(5, 0, 0, 1);     // disc < 0
  const Coeffs target = qv::sphere(0, 0, 0, 1);
  const std::pair<const char*, Coeffs> firsts[] = {{"a_zero", plane}, {"behind", behind}, {"disc_negative", miss}};
  for (const auto& [name, first] : firsts) {
    Vector v = make(kFront, {first, target});
    const auto t = trace_of(v);
    b.add("zero_candidate", std::string(name) + "_then_hit", v,
          index_of(run(v)) == 1 && bits(t.quads[0].t_final) == 0u);
  }
  {  // all three skipped: a miss although every t_finals[x] is 0 < 1000000.125
    Vector v = make(kFront, {plane, behind, miss});
    v.out_init = {9, 8, 7, 6, 5, 4, 3, 2};
    b.add("zero_candidate", "all_zero", v, !run(v).hit());
  }
}

// Ties: equal t at adjacent slots (the first wins), and one ulp apart.
void section_ties(Builder& b) {
  for (int first : {0, 48}) {
    const int n = first == 0 ? 2 : 50;
    Vector v = row_of_spheres(n, first);
    v.quads[static_cast<std::size_t>(first + 1)] = v.quads[static_cast<std::size_t>(first)];
    {
      const auto t = trace_of(v);
      b.add("tie", "equal_at" + std::to_string(first), v,
            index_of(run(v)) == first &&
                bits(t.quads[first].t_final) == bits(t.quads[first + 1].t_final));
    }
    const float t_first = trace_of(v).quads[first].t_final;
    for (int dir : {-1, 1}) {
      const float target = step_ulps(t_first, dir);
      Vector w = v;
      auto value = [&](float j) {
        Vector x = w;
        x.quads[static_cast<std::size_t>(first + 1)][core::layout::kJ] = j;
        return trace_of(x).quads[first + 1].t_final;
      };
      std::optional<float> j;
      const float h0 = v.quads[static_cast<std::size_t>(first + 1)][core::layout::kH];
      for (int m = 0; m < 40 && !j; ++m) {
        w.quads[static_cast<std::size_t>(first + 1)][core::layout::kH] = step_ulps(h0, 7 * m);
        j = solve_ulps(v.quads[static_cast<std::size_t>(first + 1)][core::layout::kJ], value, target, 1 << 16);
      }
      if (!j) {
        ++b.set().dropped;
        continue;
      }
      w.quads[static_cast<std::size_t>(first + 1)][core::layout::kJ] = *j;
      const int expect = dir < 0 ? first + 1 : first;
      b.add("tie", std::string(dir < 0 ? "second_1ulp_nearer_at" : "second_1ulp_farther_at") + std::to_string(first), w,
            index_of(run(w)) == expect && bits(trace_of(w).quads[first + 1].t_final) == bits(target));
    }
  }
}

// ---- Decisions at their boundaries ---------------------------------------------

void section_a_zero(Builder& b) {
  // A = h exactly on the axis ray. For a non-zero A = s the quadric is
  // h = s, i = -3 s, j = 0: B*B and 4*A*C underflow to 0, so disc = 0 and
  // t = -B / 2A = 3 (a hit) unless A == 0 (skipped: a miss).
  struct Case {
    const char* name;
    std::uint32_t h;
  };
  const Case cases[] = {
      {"plus_zero", 0x00000000u},     {"minus_zero", 0x80000000u},    {"min_subnormal", 0x00000001u},
      {"minus_min_subnormal", 0x80000001u}, {"mid_subnormal", 0x00200000u}, {"max_subnormal", 0x007FFFFFu},
      {"minus_max_subnormal", 0x807FFFFFu}, {"min_normal", 0x00800000u},   {"minus_min_normal", 0x80800000u},
  };
  for (const auto& c : cases) {
    const float h = from_bits(c.h);
    Coeffs q = hij(h, -3.0F * h, 0.0F);
    if (c.h == 0x80000000u) {  // every term of A must be -0 for A = -0
      for (auto k : {core::layout::kA, core::layout::kB, core::layout::kC, core::layout::kE, core::layout::kF})
        q[k] = -1.0F;
      q[core::layout::kI] = -1.0F;
    }
    if (c.h == 0u) q[core::layout::kI] = -1.0F;
    Vector v = make(kAxis, {q});
    const auto t = trace_of(v);
    const bool zero = (c.h & ~core::kSignBit) == 0;
    const bool claim = bits(t.quads[0].A) == c.h && (t.quads[0].branch == core::Branch::kAZero) == zero &&
                       (zero || index_of(run(v)) == 0);
    b.add("a_zero", c.name, v, claim);
  }
  // A from exact cancellation: a dx^2 + e dy^2 with dx = dy = 1, a = 1, e = -1;
  // then e one ulp either side (A = +-2^-24). A second quadric, a sphere at
  // t = 10, is hit when the first is skipped.
  for (int k : {0, -1, 1}) {
    Coeffs q{};
    q[core::layout::kA] = 1.0F;
    q[core::layout::kE] = step_ulps(-1.0F, k);
    q[core::layout::kD] = 1.0F;  // a linear term: B != 0
    q[core::layout::kJ] = -1.0F;
    Vector v = make(ray_of(0, 0, 0, 1, 1, 0), {q, qv::sphere(10, 10, 0, 1)});
    const auto t = trace_of(v);
    const bool claim = k == 0 ? bits(t.quads[0].A) == 0u && t.quads[0].branch == core::Branch::kAZero
                              : bits(t.quads[0].A) != 0u && t.quads[0].branch != core::Branch::kAZero;
    b.add("a_zero", std::string("cancellation") + (k == 0 ? "" : k < 0 ? "_e_down1" : "_e_up1"), v, claim);
  }
}

void section_disc(Builder& b) {
  // h = s, i = -s, j = s: A = s, B = -2s, C = s, disc = 4s^2 - 4s^2 = 0, t = 1.
  for (int e : {0, -40, 30}) {
    const float s = std::ldexp(1.0F, e);
    for (int k : {0, -1, 1, -2, 2}) {
      Vector v = make(kAxis, {hij(s, -s, step_ulps(s, k))});
      const float d = trace_of(v).quads[0].disc;
      const bool claim = k == 0 ? bits(d) == 0u : (k > 0 ? d < 0 : d > 0);
      b.add("disc_zero", "s2^" + std::to_string(e) + (k == 0 ? "" : "_j" + std::to_string(k) + "ulp"), v, claim);
    }
  }
}

bool boundary_root_once(Builder& b, const std::string& purpose, const std::string& detail, float target,
                        bool far_root, double ratio, float h);

// A quadric on the axis ray with roots near r0 < r1: h, i = -h (r0 + r1) / 2,
// j = h r0 r1, the last stepped by ulps until the model's root lands on target.
void boundary_root(Builder& b, const std::string& purpose, const std::string& detail, float target, bool far_root,
                   double ratio, float h) {
  for (int m = 0; m < 60; ++m)
    if (boundary_root_once(b, purpose, detail, target, far_root, ratio, step_ulps(h, 13 * m))) return;
  ++b.set().dropped;
}

bool boundary_root_once(Builder& b, const std::string& purpose, const std::string& detail, float target,
                        bool far_root, double ratio, float h) {
  const double r0 = far_root ? target / ratio : target;
  const double r1 = far_root ? target : target * ratio;
  const float i = static_cast<float>(-h * (r0 + r1) / 2);
  const float j0 = static_cast<float>(h * r0 * r1);
  auto root = [&](const core::QuadTrace& q) { return far_root ? q.t1 : q.t0; };
  auto value = [&](float j) { return root(trace_of(make(kAxis, {hij(h, i, j)})).quads[0]); };
  const auto j = solve_ulps(j0, value, target, 1 << 20);
  if (!j) return false;
  Vector v = make(kAxis, {hij(h, i, *j)});
  return b.add(purpose, detail, v, bits(root(trace_of(v).quads[0])) == bits(target));
}

void section_eps_cap(Builder& b) {
  const float f = core::kEpsilonAsFloat;  // 0x3A51B717
  for (int k = -2; k <= 2; ++k) {
    const float target = step_ulps(f, k);
    const std::string d = "t=" + hex(target);
    boundary_root(b, "eps_t0", d, target, false, 3.0, 1.0F);
    boundary_root(b, "eps_t0", d + "_h", target, false, 1.75, 0.7F);
    boundary_root(b, "eps_t1", d, target, true, 4.0, 1.0F);
    boundary_root(b, "eps_t1", d + "_h", target, true, 2.5, 1.3F);
  }
  // Roots exactly at float(0.0008) (below the double 0.0008: the t1 test is where
  // eps=double and eps=float part), more often.
  const std::pair<float, double> more[] = {{1.9F, 2.5}, {0.45F, 5.0}, {3.3F, 8.0}, {0.031F, 3.5}};
  for (const auto& [h, ratio] : more) {
    boundary_root(b, "eps_t0", "t=" + hex(f) + "_h" + hex(h), f, false, ratio, h);
    boundary_root(b, "eps_t1", "t=" + hex(f) + "_h" + hex(h), f, true, ratio, h);
  }
  const float cap = core::kInitialTFinal;  // 1000000.125
  for (int k = -2; k <= 2; ++k) {
    const float target = step_ulps(cap, k);
    boundary_root(b, "cap", "t0=" + hex(target), target, false, 2.0, 1.0F);
    boundary_root(b, "cap", "t0=" + hex(target) + "_h", target, false, 1.5, 0.37F);
    boundary_root(b, "cap", "t1=" + hex(target), target, true, 4.0, 1.0F);
  }
}

// ---- Every input word observably used ------------------------------------------

// A general quadric (every coefficient non-zero) hit by a general ray.
Coeffs general_quadric(double dz) {
  qv::ShapeParams p;
  p.centre = {0.11, -0.07, dz};
  p.semi_axes = {1.1, 0.8, 0.9};
  p.axis = {0.3, 0.5, 0.8};
  p.angle = 0.7;
  return qv::make_shape(qv::QuadricKind::kEllipsoidRotated, p).coeffs;
}

// Changes one word of v (by `touch`) until the model's output changes; keeps
// the changed vector. The tries: +1, -1, +16, +4096 ulps, then * 1.5.
void flip_word(Builder& b, const std::string& purpose, const std::string& detail, const Vector& base,
               const std::function<float&(Vector&)>& word) {
  const auto o0 = run(base);
  for (std::int64_t k : {1, -1, 16, 4096, 1 << 20}) {
    Vector v = base;
    word(v) = step_ulps(word(v), k);
    if (!same(run(v), o0)) {
      b.add(purpose, detail + "_" + (k > 0 ? "up" : "down") + std::to_string(k > 0 ? k : -k) + "ulp", v, true);
      return;
    }
  }
  Vector v = base;
  word(v) = word(v) * 1.5F + 0.25F;
  b.add(purpose, detail + "_scaled", v, !same(run(v), o0));
}

void section_words(Builder& b) {
  static constexpr const char* kRay[6] = {"px", "py", "pz", "dx", "dy", "dz"};
  static constexpr const char* kCoef[10] = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"};
  const core::Ray ray = ray_of(0.3F, -0.2F, -5.0F, 0.05F, 0.03F, 0.998F);
  // Bases: one quadric (slot 0); two (slot 1 the nearest); fifty (slot 49 the nearest).
  std::vector<std::pair<int, Vector>> bases;
  bases.push_back({0, make(ray, {general_quadric(0)})});
  bases.push_back({1, make(ray, {general_quadric(3), general_quadric(0)})});
  {
    std::vector<Coeffs> q;
    for (int k = 0; k < 49; ++k) q.push_back(general_quadric(6 + k));
    q.push_back(general_quadric(0));
    bases.push_back({49, make(ray, q)});
  }
  for (const auto& [slot, base] : bases) {
    b.add("word_coef", "base_s" + std::to_string(slot), base, index_of(run(base)) == slot);
    for (std::size_t k = 0; k < 10; ++k) {
      const std::size_t s = static_cast<std::size_t>(slot);
      flip_word(b, "word_coef", "s" + std::to_string(slot) + "." + kCoef[k], base,
                [s, k](Vector& v) -> float& { return v.quads[s][k]; });
    }
  }
  const Vector& base = bases.front().second;
  for (std::size_t k = 0; k < 3; ++k) {
    flip_word(b, "word_ray", kRay[k], base, [k](Vector& v) -> float& { return v.ray.origin[k]; });
    flip_word(b, "word_ray", kRay[k + 3], base, [k](Vector& v) -> float& { return v.ray.direction[k]; });
  }
  // out_init words 1-7 are kept on a miss (word 0 is always written).
  Vector miss = make(ray, {qv::sphere(9, 9, 0, 1)});
  miss.out_init = {11, 12, 13, 14, 15, 16, 17, 18};
  b.add("word_out", "base_miss", miss, !run(miss).hit());
  for (std::size_t k = 1; k < 8; ++k)
    flip_word(b, "word_out", "out_init" + std::to_string(k), miss, [k](Vector& v) -> float& { return v.out_init[k]; });
}

// ---- Hard cases of the existing families -----------------------------------------

void section_hard(Builder& b, std::uint64_t seed) {
  struct Pick {
    const char* family;
    const char* rays;
  };
  const Pick picks[] = {{"ellipsoid-rotated", "grazing"}, {"cone", "grazing"}, {"sphere", "grazing"},
                        {"parabolic-cylinder", "asymptotic"}, {"hyperbolic-paraboloid", "asymptotic"},
                        {"sphere", "scaled"}, {"ellipsoid", "epsilon"}, {"mixed", "secondary"},
                        {"planes-coincident", "camera"}, {"mixed", "specials"}};
  for (const auto& pk : picks) {
    const qv::Family* fam = qv::find_family(pk.family);
    if (!fam) throw std::logic_error(std::string("gate set: no family ") + pk.family);
    qv::GenOptions opt;
    opt.seed = seed;
    opt.rays = pk.rays;
    opt.count = 60;
    opt.quads_per_vector = 2;
    opt.width = opt.height = 8;
    fam->generate(opt, [&](const Vector& v0) {
      Vector v = v0;
      const std::string detail = std::string(pk.family) + "-" + pk.rays + "/" + v0.id;
      b.add("hard", detail, v, v.num_quads >= 0);
    });
  }
}

// ---- Platform options told apart -------------------------------------------------

struct PairKey {
  std::size_t p, q;
  Option option;
};

std::vector<PairKey> one_option_pairs() {
  const auto& c = candidates();
  std::vector<PairKey> pairs;
  for (std::size_t p = 0; p < 24; ++p)
    for (std::size_t q = p + 1; q < 24; ++q)
      if (options_apart(c[p].profile, c[q].profile) == 1)
        for (Option o : kOptions)
          if (differs_in(c[p].profile, c[q].profile, o)) pairs.push_back({p, q, o});
  return pairs;
}

// read=int32 and read=lp64 with an even word beyond y differ only when the
// norm^2 has its sign bit set, i.e. is a negative NaN; the Newton step then
// returns that NaN whatever the estimate (core/invsqrt.hpp): no vector can
// tell them apart, so they are not counted as unseparated.
bool read_even_pair(const PairKey& k) {
  const auto& c = candidates();
  return k.option == Option::kRead && c[k.p].profile.beyond == 0 && c[k.q].profile.beyond == 0;
}

std::vector<core::Output> signature(const Vector& v) {
  std::vector<core::Output> s;
  for (std::size_t k = 0; k < 24; ++k) s.push_back(run(v, candidates()[k].profile));
  return s;
}

// A random candidate for the separation search: a sphere hit, scaled, with
// words replaced by special values, at random.
Vector random_probe(qv::Rng& rng) {
  const double r = rng.uniform(0.3, 2.0);
  const double cz = rng.uniform(-1, 1);
  // One draw per statement: the order of a call's arguments is the compiler's.
  const double cy = rng.uniform(-0.3, 0.3);
  const double cx = rng.uniform(-0.3, 0.3);
  Coeffs q = qv::sphere(cx, cy, cz, r);
  const int scale_exp = static_cast<int>(rng.between(-150, 130));
  const int ray_exp = static_cast<int>(rng.between(-70, 60));
  const int mode = static_cast<int>(rng.below(6));
  for (auto& x : q)
    if (mode != 0) x = static_cast<float>(std::ldexp(static_cast<double>(x), mode == 1 ? scale_exp : scale_exp / 2));
  const auto dy = static_cast<float>(rng.uniform(-0.1, 0.1));
  const auto dx = static_cast<float>(rng.uniform(-0.1, 0.1));
  const auto oz = static_cast<float>(-5 - rng.uniform(0, 2));
  const auto oy = static_cast<float>(rng.uniform(-0.2, 0.2));
  const auto ox = static_cast<float>(rng.uniform(-0.2, 0.2));
  core::Ray ray = ray_of(ox, oy, oz, dx, dy, 1.0F);
  if (mode >= 3)
    for (auto& d : ray.direction) d = static_cast<float>(std::ldexp(static_cast<double>(d), ray_exp));
  if (mode >= 4 || rng.coin(0.3)) {
    const auto specials = core::float_class_specials();
    const float s = from_bits(specials[rng.below(specials.size())].bits);
    const std::size_t w = rng.below(16);
    if (w < 6) (w < 3 ? ray.origin[w] : ray.direction[w - 3]) = s;
    else q[w - 6] = s;
  }
  if (mode == 5) {  // the near root at the float epsilon, scaled
    const float t = step_ulps(core::kEpsilonAsFloat, rng.between(-1, 1));
    const float h = static_cast<float>(std::ldexp(1.0, static_cast<int>(rng.between(-60, 60))));
    q = hij(h, -2.0F * t * h, 3.0F * t * t * h);
    ray = kAxis;
  }
  Vector v = make(ray, {q});
  if (rng.coin(0.2)) v.quads.push_back(qv::sphere(0, 0, 1, 0.5)), v.num_quads = 2;
  return v;
}

// NaN encodings: a unit sphere with every coefficient times s (1e20 ..) hit
// along a short direction: disc stays finite, but the gradient's norm^2
// overflows, the inverse square root is -inf and the normal's zero
// components become 0 * -inf, an invalid operation: 0xFFC00000 on x86,
// 0x7FC00000 canonical.
void section_nan(Builder& b) {
  const core::Profile x86{}, canonical{core::InvSqrtRead::kInt32, 0, core::Subnormals::kIeee,
                                       core::NanMode::kCanonical, core::EpsCompare::kDouble};
  int k = 0;
  for (double s : {1e20, 3e20, 2e21}) {
    for (float dz : {0.01F, 0.003F}) {
      for (float px : {0.0F, 0.3F}) {
        Coeffs q = qv::sphere(0, 0, 0, 1);
        for (auto& x : q) x = static_cast<float>(static_cast<double>(x) * s);
        Vector v = make(ray_of(px, 0, -5, 0, 0, dz), {q});
        b.add("sep_nan", "invalid_normal" + std::to_string(k++), v, !same(run(v, x86), run(v, canonical)));
      }
    }
  }
}

void section_separation(Builder& b, std::size_t want) {
  const auto pairs = one_option_pairs();
  std::vector<std::size_t> have(pairs.size(), 0);
  auto tally = [&](const std::vector<core::Output>& sig) {
    std::vector<std::size_t> hit;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (!same(sig[pairs[k].p], sig[pairs[k].q])) hit.push_back(k);
    return hit;
  };
  for (const auto& v : b.set().vectors)
    for (std::size_t k : tally(signature(v))) ++have[k];
  std::size_t found = 0;
  for (std::size_t tries = 0; tries < 40000; ++tries) {
    bool done = true;
    for (std::size_t k = 0; k < pairs.size(); ++k) done = done && have[k] >= want;
    if (done) break;
    Vector v = random_probe(b.rng());
    const auto sig = signature(v);
    const auto hit = tally(sig);
    std::size_t useful = pairs.size();
    for (std::size_t k : hit)
      if (have[k] < want && (useful == pairs.size() || pairs[k].option < pairs[useful].option)) useful = k;
    if (useful == pairs.size()) continue;
    const auto& pk = pairs[useful];
    const auto& c = candidates();
    const std::string purpose = std::string("sep_") + option_name(pk.option);
    const std::string detail = std::to_string(found++) + "_" + c[pk.p].name + "_vs_" + c[pk.q].name;
    if (b.add(purpose, detail, v, !same(run(v, c[pk.p].profile), run(v, c[pk.q].profile))))
      for (std::size_t k : hit) ++have[k];
  }
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (have[k] == 0 && !read_even_pair(pairs[k]))
      b.set().unseparated.push_back(candidates()[pairs[k].p].name + " / " + candidates()[pairs[k].q].name);
}

// sub=ieee against sub=ftz in each operation where it matters: random probes
// whose outputs differ, kept by the first traced value (in the listing's
// order) whose encoding differs, up to 3 per value.
void section_sub_fields(Builder& b) {
  core::Profile ftz{};
  ftz.sub = core::Subnormals::kFlushToZero;
  std::map<std::string, int> have;
  int n = 0;
  for (int tries = 0; tries < 30000; ++tries) {
    Vector v = random_probe(b.rng());
    if (same(run(v), run(v, ftz))) continue;
    const auto ti = trace_of(v), tf = trace_of(v, ftz);
    std::string field = "words";
    auto diff = [](float x, float y) { return bits(x) != bits(y); };
    for (std::int32_t q = 0; q < ti.evaluated && field == "words"; ++q) {
      const auto &x = ti.quads[q], &y = tf.quads[q];
      const std::pair<const char*, bool> order[] = {
          {"A", diff(x.A, y.A)},   {"B", diff(x.B, y.B)},   {"C", diff(x.C, y.C)},
          {"disc", diff(x.disc, y.disc)}, {"sqrt", diff(x.ds, y.ds)}, {"t0", diff(x.t0, y.t0)},
          {"t1", diff(x.t1, y.t1)}, {"t_final", diff(x.t_final, y.t_final)}};
      for (const auto& [name, d] : order)
        if (d) {
          field = name;
          break;
        }
    }
    if (field == "words") {
      for (std::size_t k = 0; k < 3 && field == "words"; ++k)
        if (diff(ti.point[k], tf.point[k])) field = "point";
      for (std::size_t k = 0; k < 3 && field == "words"; ++k)
        if (diff(ti.gradient[k], tf.gradient[k])) field = "gradient";
      if (field == "words" && diff(ti.norm2, tf.norm2)) field = "norm2";
      if (field == "words" && diff(ti.mod.result, tf.mod.result)) field = "invsqrt";
    }
    if (have[field] >= 3) continue;
    ++have[field];
    b.add("sep_sub", field + "_" + std::to_string(n++), v, true);
  }
}

// ---- Order sensitivity -------------------------------------------------------------
//
// Random probes and the order variants of their values (order.hpp): a probe
// is kept when running the model with a variant's value in place changes an
// output word or the status, up to 3 per variant name.

Vector random_general(qv::Rng& rng) {
  const qv::QuadricKind kinds[] = {qv::QuadricKind::kEllipsoidRotated, qv::QuadricKind::kHyperboloidOneSheet,
                                   qv::QuadricKind::kEllipticParaboloid, qv::QuadricKind::kCone};
  const auto kind = kinds[rng.below(4)];
  const qv::Shape shape = qv::make_shape(kind, qv::random_shape_params(kind, rng, -1, 1));
  // One draw per statement (argument order is the compiler's), last argument first.
  const auto dz = static_cast<float>(rng.uniform(0.5, 1.5));
  const auto dy = static_cast<float>(rng.uniform(-0.2, 0.2));
  const auto dx = static_cast<float>(rng.uniform(-0.2, 0.2));
  const auto oz = static_cast<float>(-4 - rng.uniform(0, 2));
  const auto oy = static_cast<float>(rng.uniform(-0.5, 0.5));
  const auto ox = static_cast<float>(rng.uniform(-0.5, 0.5));
  const core::Ray ray = ray_of(ox, oy, oz, dx, dy, dz);
  return make(ray, {shape.coeffs});
}

// The listing multiplies by the int 2 first: (2 * b) * px * py. With b near
// FLT_MAX that product overflows, where 2 * ((b * px) * py) would not: a
// unit sphere hit at t = 4 and 6 (A = 1, B = -10, C = 24) that the
// listing's order turns into a miss (C or A infinite). The ray makes the
// coefficient's other terms in A, B and C exactly 0. Kept when the model
// with the 2 applied last (order.hpp: A_product, C_product) gives other words.
bool product_variant_changes_output(const Vector& v, const std::string& name) {
  for (const auto& x : order_variants(v))
    if (x.name == name) return changes_output(v, x);
  return false;
}

void section_order_overflow(Builder& b) {
  using namespace core::layout;
  const float big = 3e38F, tiny = 1e-19F, tiny2 = 1e-38F;
  struct Case {
    const char* name;
    std::size_t coef;
    core::Ray ray;
  };
  const Case cases[] = {
      {"C_2bpxpy", kB, ray_of(tiny, tiny, -5, 0, 0, 1)}, {"C_2cpxpz", kC, ray_of(tiny, -5, tiny, 0, 1, 0)},
      {"C_2dpx", kD, ray_of(tiny2, 0, -5, 0, 0, 1)},     {"C_2fpypz", kF, ray_of(-5, tiny, tiny, 1, 0, 0)},
      {"C_2gpy", kG, ray_of(0, tiny2, -5, 0, 0, 1)},     {"C_2ipz", kI, ray_of(-5, 0, tiny2, 1, 0, 0)},
  };
  for (const auto& c : cases) {
    Coeffs q{};
    q[kA] = q[kE] = q[kH] = 1.0F;
    q[kJ] = -7.0F;  // C = 25 + 2 * 3 - 7 = 24 in exact arithmetic
    q[c.coef] = big;
    Vector v = make(c.ray, {q});
    const float other = c.coef == kD || c.coef == kG || c.coef == kI ? tiny2 : tiny * tiny;
    const bool overflows = std::isinf(2.0F * big) && std::isfinite(2.0F * (big * other));
    b.add("order", std::string("overflow_") + c.name, v,
          overflows && !run(v).hit() && product_variant_changes_output(v, "C_product"));
  }
  {  // A: (2 * b) * dx * dy with dx * dy = 1e-38
    Coeffs q{};
    q[kA] = q[kE] = q[kH] = 1.0F;
    q[kJ] = -22.0F;  // C = 3
    q[kB] = big;
    Vector v = make(ray_of(0, 0, -5, tiny, tiny, 1), {q});
    b.add("order", "overflow_A_2bdxdy", v, !run(v).hit() && product_variant_changes_output(v, "A_product"));
  }
}

void section_order(Builder& b) {
  std::map<std::string, int> have;
  int n = 0;
  for (int tries = 0; tries < 4000; ++tries) {
    const Vector v = random_general(b.rng());
    for (const auto& x : order_variants(v)) {
      if (core::is_nan(x.model) || have[x.name] >= 3) continue;
      if (b.add("order", x.name + "_" + std::to_string(n), v, changes_output(v, x))) ++have[x.name], ++n;
    }
  }
}

// ---- The solver's vectors -------------------------------------------------------

// gate/solver-vectors/*.jsonl: vectors `quadcheck solve` found for a goal on a
// template (the provenance header names goal, template, solver, seconds). Each
// is replayed and kept when it still meets its goal.
void section_solver(Builder& b) {
  for (const SolverVector& sv : solver_vectors()) b.add("solver", sv.detail, sv.vector, solver::meets(sv.goal, sv.vector));
}

}  // namespace

std::vector<SolverVector> solver_vectors() {
  std::vector<SolverVector> out;
  for (const detail::SolverFile& f : detail::solver_files()) {
    const std::string file = "gate/solver-vectors/" + std::string(f.name);
    qv::VectorReader r(qv::InputBuffer{f.text, file});
    auto bad = [&](const std::string& what) { return std::runtime_error(file + ":1: " + what); };
    if (!r.provenance()) throw bad("no provenance header");
    const nlohmann::json p = nlohmann::json::parse(r.provenance()->params, nullptr, false);
    if (!p.is_object()) throw bad("params is not a JSON object");
    for (const char* k : {"goal", "template", "solver", "seconds", "profile"})
      if (!p.contains(k)) throw bad(std::string("params lack \"") + k + "\"");
    SolverVector sv;
    sv.params = r.provenance()->params;
    const auto goal = solver::find_goal(p["goal"].get<std::string>());
    if (!goal) throw bad("unknown goal " + p["goal"].dump());
    sv.goal.goal = *goal;
    auto profile = [&](const char* k) {
      const auto pr = core::parse_profile(p[k].get<std::string>());
      if (!pr) throw bad(std::string("bad profile in \"") + k + "\"");
      return *pr;
    };
    auto word = [&](const char* k, std::uint32_t dflt) {
      if (!p.contains(k)) return dflt;
      const auto u = qv::parse_bits(p[k].get<std::string>());
      if (!u) throw bad(std::string("bad word in \"") + k + "\"");
      return *u;
    };
    sv.goal.profile = profile("profile");
    if (p.contains("other")) sv.goal.other = profile("other");
    sv.goal.value = word("value", sv.goal.value);
    sv.goal.threshold = word("threshold", sv.goal.threshold);
    std::string stem(f.name);
    stem = stem.substr(0, stem.size() - std::string_view(".jsonl").size());
    std::size_t n = 0;
    qv::Vector v;
    while (r.next(v)) {
      sv.detail = n++ == 0 ? stem : stem + "_" + std::to_string(n - 1);
      sv.vector = v;
      out.push_back(sv);
    }
  }
  return out;
}

GateSet make_gate_set(std::uint64_t seed) {
  Builder b(seed);
  section_count(b);
  section_zero_candidates(b);
  section_ties(b);
  section_a_zero(b);
  section_disc(b);
  section_eps_cap(b);
  section_words(b);
  section_hard(b, seed);
  section_nan(b);
  section_sub_fields(b);
  section_order(b);
  section_order_overflow(b);
  section_separation(b, 3);
  section_solver(b);
  if (b.set().vectors.size() > kGateSetMax) throw std::logic_error("gate set: more than 20000 vectors");
  return std::move(b.set());
}

std::string gate_set_params_json(const GateSet& set, std::uint64_t seed) {
  nlohmann::ordered_json p;
  p["set"] = "gate";
  p["seed"] = seed;
  p["purpose"] = "the second component of the id, gate/<purpose>/<detail> (docs/gate.md)";
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (const auto& [k, n] : set.per_purpose) counts[k] = n;
  p["purposes"] = counts;
  p["dropped"] = set.dropped;
  p["unseparated"] = set.unseparated;
  return p.dump();
}

}  // namespace quadcheck::gate
