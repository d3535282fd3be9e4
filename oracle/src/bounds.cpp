// quadcheck oracle: rigorous per-vector bounds on the kernel's rounding error
// (bounds.hpp; derivation in docs/error-analysis.md).
//
// Method kEnclosure (quad_enclosure, hit_enclosure, below): the certified
// filter's outward-rounded enclosures of the exact values (fast.hpp) against
// the trace's floats; bound = the farthest point of the enclosure, rounded up
// with up(). Method kRunning (Ops, quad_running, AOps):
//
// Running error analysis. Every float operation of the listing is replayed
// under the profile's arithmetic (core::Arith, so flushing and overflow are
// the kernel's) on pairs Fv{v, e}: v the kernel's float, e >= |v - x| with x
// the exact value of the same expression at the exact inputs (reference (a)).
// For z = fl(x op y):
//   |z - x op y| <= |z - (x^ op y^)|  (local: the operation's own rounding)
//                 + |x^ op y^ - x op y|  (propagated)
// and the local error is computed EXACTLY in double, not bounded by u|z|:
//  * mul: d = x^ y^ is exact in double (24 x 24 bits); |z - d| is exact (the
//    difference is < 2^-150 or < half an ulp of z and a multiple of d's
//    last bit, which is >= |d| 2^-47: at most 48 significant bits).
//  * add/sub: s = x^ + y^ in double and its exact error err (Fast2Sum: the
//    operands are floats, no overflow); w = z - s is exact (both multiples of
//    s's last bit, |w| < 2^30 of them), local = |w - err| (one rounding, up).
//  * div: z q^ is exact in double; local = |p^ - z q^| / |q^| (rounded up).
//  * sqrt: z^2 - x^ is exact (Sterbenz); local = |z^2 - x^| / (z + sqrt x^)
//    with the denominator rounded down.
// Under FTZ a flushed result has local error |x^ op y^| < 2^-126 and the same
// formulas give it (z = 0); a flushed input word has error |x| (ld()).
// Propagation:
//   mul: |x^| ey + |y^| ex + ex ey
//   add: ex + ey
//   div: (ep + |p^| eq / |q^|) / L,  L = |q^| - eq > 0 (else no bound)
//   sqrt: min(sqrt(ex), ex / (sqrt(x^) + sqrt(max(0, x^ - ex))))
// Every double operation on the (nonnegative) bounds is rounded to nearest
// (no directed rounding, no branches); soundness comes from one safety factor
// applied where a bound is stored or consumed (fix(), below):
//  * RN of a sum, quotient or square root of nonnegative doubles is >= the
//    exact result times (1 - 2^-53) (sums never underflow: a subnormal sum is
//    exact);
//  * products and quotients may underflow, so umul/udiv add
//    min(operands, 2^-1074): 0 when an operand is exactly 0 (an exact zero
//    stays exactly zero), else 2^-1074, which covers the at most 2^-1075 lost
//    to underflow (and is absorbed by rounding when the result is normal);
//    Ops::mul's three products share one floor 2 min(ex + ey, 2^-1074);
//  * so a value computed through at most D roundings is >= the real-number
//    bound times (1 - 2^-53)^D, and fix(e) = RN(e (1 + 2^-40)) + min(e, 2^-1074)
//    is >= the real-number bound for D < 2^12 (every chain here is a few
//    hundred roundings long: one quadric, then the hit from its fixed t bound);
//  * a NaN (0 * inf) becomes +inf in fix(); every threshold test, lower bound
//    (|q^| - eq, x^ - ex) and output uses fixed values. The few lower bounds
//    are rounded down with next_down.
// The local errors stay exact (mul) or one rounding (add's Fast2Sum residual,
// div's numerator), counted in D. The previous version moved every result up
// one ulp with a branch for exact zeros (2.2-2.7x slower; docs/error-analysis.md,
// "Cost").
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "fast.hpp"
#include "internal.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle {

const char* decision_name(Decision d) {
  switch (d) {
    case Decision::kAZero: return "a_zero";
    case Decision::kDiscSign: return "disc_sign";
    case Decision::kEpsT1: return "t1_eps";
    case Decision::kEpsT0: return "t0_eps";
    case Decision::kNearest: return "nearest";
    case Decision::kCapBound: return "cap";
  }
  return "?";
}

const char* method_name(BoundMethod m) {
  switch (m) {
    case BoundMethod::kEnclosure: return "enclosure";
    case BoundMethod::kRunning: return "running";
  }
  return "?";
}

bool parse_method(const std::string& s, BoundMethod* out) {
  for (BoundMethod m : {BoundMethod::kEnclosure, BoundMethod::kRunning})
    if (s == method_name(m)) return *out = m, true;
  return false;
}

const char* field_name(Field f) {
  switch (f) {
    case Field::kA: return "A";
    case Field::kB: return "B";
    case Field::kC: return "C";
    case Field::kDisc: return "disc";
    case Field::kDs: return "ds";
    case Field::kT0: return "t0";
    case Field::kT1: return "t1";
    case Field::kT: return "t";
    case Field::kPoint: return "point";
    case Field::kNormal: return "normal";
  }
  return "?";
}

std::vector<std::string> field_names() {
  std::vector<std::string> v;
  for (std::size_t f = 0; f < kFieldCount; ++f) v.emplace_back(field_name(static_cast<Field>(f)));
  return v;
}

bool VectorBounds::at_risk_of(Decision d) const {
  for (const AtRisk& r : at_risk)
    if (r.decision == d) return true;
  return false;
}

std::string VectorBounds::describe() const {
  if (!defined) return "no bound (outside the domain)";
  if (at_risk.empty()) return "no decision at risk";
  std::string s = "decisions at risk:";
  char buf[64];
  for (const AtRisk& r : at_risk) {
    std::snprintf(buf, sizeof buf, " %s@%d", decision_name(r.decision), static_cast<int>(r.quad));
    s += buf;
  }
  return s;
}

namespace {

using detail::next_down;
using detail::next_up;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Round-to-nearest operations on nonnegative bounds (inf allowed), branch
// free (see the header: each is >= the exact result times (1 - 2^-53); fix()
// makes a chain of them an upper bound). min() as a < b ? a : b (minsd).
constexpr double kTiny = 0x1p-1074;
using detail::dmin;
inline double uadd(double a, double b) { return a + b; }
inline double umul(double a, double b) { return a * b + dmin(dmin(a, b), kTiny); }
inline double udiv(double a, double b) { return a / b + dmin(a, kTiny); }  // b > 0, a lower bound of the divisor
inline double usqrt(double a) { return std::sqrt(a); }
// The safety factor: >= the real-number bound for a chain of < 2^12 roundings;
// NaN (0 * inf) -> +inf.
constexpr double kSafety = 1 + 0x1p-40;
inline double fix(double e) {
  const double r = e * kSafety + dmin(e, kTiny);
  return r == r ? r : std::numeric_limits<double>::infinity();
}

// Rounding a bound up without branches or bit operations: every bound below
// is a nonnegative double from at most three round-to-nearest operations on
// exact data, each >= the exact result times (1 - 2^-53) (a subnormal
// difference or sum is exact), and (1 - 2^-53)^4 (1 + 2^-50) > 1; a zero
// stays zero. NaN (an infinite operand) becomes +inf.
inline double up(double e) {
  const double r = e * (1 + 0x1p-50);
  return r < kInf ? r : kInf;
}

// Enclosure of the exact value x with |x^ - x| <= e.
inline double lo_of(double x, double e) { return e == 0 ? x : next_down(x - e); }
inline double hi_of(double x, double e) { return e == 0 ? x : next_up(x + e); }

bool same_float(float a, float b) { return core::bits(a) == core::bits(b) || (a != a && b != b); }

// A kernel float and a bound on its distance to the exact value.
struct Fv {
  float v;
  double e;
};

template <typename A>
struct Ops {
  // mul, add and sub do not test their result: a non-finite operand makes a
  // non-finite result, and e is meaningful only while v is finite; fixv()
  // (at every stored or consumed bound) turns a non-finite v into +inf. div
  // and sqrt test (x / inf is finite).
  static double fixv(const Fv& f) { return std::isfinite(f.v) ? fix(f.e) : kInf; }

  // A buffer word as the operator cores see it (FTZ: subnormals flushed; the
  // exact value is the unflushed word).
  static Fv load(float x) {
    const float l = A::load(x);
    return {l, core::bits(l) == core::bits(x) ? 0.0 : std::fabs(static_cast<double>(x))};
  }
  static Fv constant(float c) { return {c, 0.0}; }

  [[gnu::always_inline]] static Fv mul(Fv x, Fv y) {
    const float z = A::mul(x.v, y.v);
    const double d = static_cast<double>(x.v) * static_cast<double>(y.v);  // exact
    const double loc = std::fabs(static_cast<double>(z) - d);              // exact local error
    if (x.e == 0 && y.e == 0) return {z, loc};  // exact operands (the usual inputs)
    // The three products may underflow (each loses < 2^-1075): one floor
    // 2 min(ex + ey, 2^-1074) = 2^-1073 covers them (ex + ey > 0 here).
    const double e = loc + (((std::fabs(static_cast<double>(x.v)) * y.e + std::fabs(static_cast<double>(y.v)) * x.e) +
                             x.e * y.e) +
                            2 * dmin(x.e + y.e, kTiny));
    return {z, e};
  }

  // z = fl(a + b) for the float operands a, b (b already negated for a subtraction).
  [[gnu::always_inline]] static Fv sum(float z, float a, float b, double ea, double eb) {
    const double x = a, y = b;
    const double s = x + y;
    const bool xbig = std::fabs(x) >= std::fabs(y);
    const double big = xbig ? x : y, small = xbig ? y : x;
    const double err = small - (s - big);  // x + y = s + err exactly (Fast2Sum)
    const double w = static_cast<double>(z) - s;  // exact
    const double loc = std::fabs(w - err);        // one rounding (0 when exact)
    return {z, loc + (ea + eb)};
  }
  [[gnu::always_inline]] static Fv add(Fv x, Fv y) { return sum(A::add(x.v, y.v), x.v, y.v, x.e, y.e); }
  [[gnu::always_inline]] static Fv sub(Fv x, Fv y) { return sum(A::sub(x.v, y.v), x.v, core::negate(y.v), x.e, y.e); }

  static Fv div(Fv p, Fv q) {
    const float z = A::div(p.v, q.v);
    if (!std::isfinite(z) || !std::isfinite(q.v)) return {z, kInf};
    const double qa = std::fabs(static_cast<double>(q.v));
    if (!(qa > 0)) return {z, kInf};
    const double r = static_cast<double>(z) * static_cast<double>(q.v);  // exact
    const double num = std::fabs(static_cast<double>(p.v) - r);            // one rounding
    double e = udiv(num, qa);
    if (p.e != 0 || q.e != 0) {
      const double qe = fix(q.e);
      const double L = qe == 0 ? qa : next_down(qa - qe);  // <= |q|
      if (!(L > 0)) return {z, kInf};
      e = e + udiv(p.e + udiv(umul(std::fabs(static_cast<double>(p.v)), q.e), qa), L);
    }
    return {z, e};
  }

  static Fv sqrt(Fv x) {
    const float z = A::sqrt(x.v);
    if (!std::isfinite(z)) return {z, kInf};
    const double xv = x.v;
    if (!(xv > 0)) return {z, usqrt(fix(x.e))};  // +-0
    const double zz = static_cast<double>(z) * static_cast<double>(z) - xv;  // exact (Sterbenz)
    const double sq_lo = next_down(std::sqrt(xv));                           // <= sqrt(x^)
    double e = zz == 0 ? 0.0 : udiv(std::fabs(zz), next_down(static_cast<double>(z) + sq_lo));
    // |sqrt x^ - sqrt x| = |x^ - x| / (sqrt x^ + sqrt x), sqrt x >= sqrt(max(0, x^ - ex)).
    if (x.e != 0) {
      const double xe = fix(x.e);
      const double rest = lo_of(xv, xe);
      const double den = rest > 0 ? next_down(sq_lo + next_down(std::sqrt(rest))) : sq_lo;
      e = e + std::fmin(usqrt(xe), udiv(xe, den));
    }
    return {z, e};
  }
};

// The hit's quantities all depend on the one rounded t. Av carries the error
// of a kernel float as c * eps + rho with eps = t^ - t (|eps| <= E, the t
// bound), c a coefficient computed in double, |rho| <= r: first-order affine
// arithmetic with one noise symbol. The error along the ray (all three point
// components move with eps) and its part along the gradient, which the
// normalisation cancels, are then not added up in absolute value. Each
// coefficient's own rounding (at most 2^-51 of its terms, plus 2^-1073 for
// underflow) goes into r, times E.
struct Av {
  float v;
  double c, r;
};
inline double av_bound(const Av& a, double E) { return fix(umul(std::fabs(a.c), E) + a.r); }

template <typename A>
struct AOps {
  using O = Ops<A>;
  double E;  // the bound on |eps|
  Av ld(float x) const {
    const Fv f = O::load(x);
    return {f.v, 0.0, f.e};
  }
  static Av k(float c) { return {c, 0.0, 0.0}; }
  double coef_err(double c1, double c2, double scale) const {
    if (c1 == 0 && c2 == 0) return 0.0;
    return umul(uadd(umul(uadd(std::fabs(c1), std::fabs(c2)), scale), 0x1p-1073), E);
  }
  Av mul(const Av& x, const Av& y) const {
    const float z = A::mul(x.v, y.v);
    if (!std::isfinite(z)) return {z, 0.0, kInf};
    const double xv = x.v, yv = y.v;
    const double loc = std::fabs(static_cast<double>(z) - xv * yv);  // exact, as in Ops::mul
    const double c1 = xv * y.c, c2 = yv * x.c;
    const double bx = av_bound(x, E), by = av_bound(y, E);
    double r = uadd(loc, uadd(umul(std::fabs(xv), y.r), umul(std::fabs(yv), x.r)));
    r = uadd(r, uadd(umul(bx, by), coef_err(c1, c2, 0x1p-51)));
    return {z, c1 + c2, r};
  }
  Av sum(float z, float a, float b, const Av& x, double cy, double ry) const {
    const Fv f = O::sum(z, a, b, 0.0, 0.0);  // the local error alone
    if (!std::isfinite(z) || !(f.e < kInf)) return {z, 0.0, kInf};
    return {z, x.c + cy, uadd(uadd(f.e, uadd(x.r, ry)), coef_err(x.c, cy, 0x1p-52))};
  }
  Av add(const Av& x, const Av& y) const { return sum(A::add(x.v, y.v), x.v, y.v, x, y.c, y.r); }
  Av sub(const Av& x, const Av& y) const { return sum(A::sub(x.v, y.v), x.v, core::negate(y.v), x, -y.c, y.r); }
};

// Risk of "x < k" (strict) flipping between the kernel float x^ and the exact x.
// Risk of "x < k" (strict) flipping between the kernel float x^ and the
// exact x, |x^ - x| <= e: x^ < k and x^ + e >= k, or x^ >= k and x^ - e < k.
// Both are e >= |x^ - k| (the second strictly); the test below flags at
// least those (up(e) >= RN(|x^ - k|) whenever e >= |x^ - k|, since RN is
// at most (1 + 2^-53) above), and never when e == 0 (then x = x^).
bool near_threshold(float xf, double e, double k) {
  if (!std::isfinite(xf) || !(e < kInf)) return true;
  const double d = static_cast<double>(xf) - k;
  return e > 0 && up(e) >= (d < 0 ? -d : d);
}
inline bool risk_lt(float xf, double e, double k) { return near_threshold(xf, e, k); }
// Risk of "x > k" flipping: the same test.
inline bool risk_gt(float xf, double e, double k) { return near_threshold(xf, e, k); }

struct QuadOut {
  QuadBounds b;
  bool has_cand = false;
  Fv cand{0, 0};
  bool cand_enclosed = false;  // kEnclosure: cand_x encloses the candidate's exact value
  detail::Iv cand_x{0, 0};
};

[[noreturn]] void mismatch(const char* what) {
  throw std::invalid_argument(std::string("oracle::bound: the trace does not match the vector under this profile (") +
                              what + ")");
}

// One quadric's seven kernel floats with their (fixed) bounds.
// Every field is set by quad_enclosure / quad_running (no zero fill: this
// is the per-quadric hot path); a step the kernel did not reach has the
// trace's float and an infinite bound, and decide() does not read it.
struct QuadVals {
  Fv A, B, C, disc, ds, t0, t1;
  bool roots_enclosed;  // kEnclosure: t0x, t1x enclose the exact roots
  detail::Iv t0x, t1x;
};

// The tests of the listing on the kernel's floats (under the profile's
// comparisons), the decisions at risk, and the candidate. The floats must
// take the trace's branch.
template <typename A>
QuadOut decide(const QuadVals& qv, double eps, core::EpsCompare epsmode, const core::QuadTrace& tr) {
  QuadOut out;
  QuadBounds& qb = out.b;
  qb.branch = tr.branch;
  qb.A = qv.A.e, qb.B = qv.B.e, qb.C = qv.C.e;
  qb.disc = qb.ds = qb.t0 = qb.t1 = kNaN;
  qb.candidate_bound = kNaN;
  // A == 0 (a NaN A goes on).
  const Fv& Aq = qv.A;
  qb.at_risk_a_zero = !std::isfinite(Aq.v) || !(Aq.e < kInf) ||
                      (Aq.v == 0 ? Aq.e > 0 : std::fabs(static_cast<double>(Aq.v)) <= Aq.e);
  if (A::eq(Aq.v, 0.0F)) {
    if (tr.branch != core::Branch::kAZero) mismatch("branch");
    return out;
  }
  qb.disc = qv.disc.e;
  qb.at_risk_disc_sign = risk_lt(qv.disc.v, qv.disc.e, 0.0);
  if (A::lt(qv.disc.v, 0.0F)) {
    if (tr.branch != core::Branch::kDiscNegative) mismatch("branch");
    return out;
  }
  qb.ds = qv.ds.e, qb.t0 = qv.t0.e, qb.t1 = qv.t1.e;
  qb.at_risk_t1_eps = risk_lt(qv.t1.v, qv.t1.e, eps);
  core::Branch br;
  if (core::below_epsilon<A>(qv.t1.v, epsmode)) {
    br = core::Branch::kBehind;
  } else {
    qb.at_risk_t0_eps = risk_gt(qv.t0.v, qv.t0.e, eps);
    br = core::above_epsilon<A>(qv.t0.v, epsmode) ? core::Branch::kNearRoot : core::Branch::kFarRoot;
  }
  if (br != tr.branch) mismatch("branch");
  if (br != core::Branch::kBehind) {
    out.has_cand = true;
    out.cand = br == core::Branch::kNearRoot ? qv.t0 : qv.t1;
    out.cand_enclosed = qv.roots_enclosed;
    out.cand_x = br == core::Branch::kNearRoot ? qv.t0x : qv.t1x;
    qb.candidate = out.cand.v;
    qb.candidate_bound = out.cand.e;
    qb.at_risk_cap = risk_lt(out.cand.v, out.cand.e, kCap);
  }
  return out;
}

// ---- Method kEnclosure: the exact values enclosed in double ------------------

// |k - x| for every x with |x - m| <= e: |k - m| + e (two roundings).
inline double dist_around(float k, double m, double e) {
  const double d = static_cast<double>(k) - m;
  return up((d < 0 ? -d : d) + e);
}
// |k - x| for every x in the enclosure (one rounding).
inline double dist(float k, const detail::Iv& x) {
  const double kd = k;
  const double a = kd - x.lo, b = x.hi - kd;
  return up(a > b ? a : b);
}

// The trace's floats against the certified filter's enclosures of the exact
// values (fast.hpp: stage 1 for A, B, C, disc; stage 2 for the roots).
// s1: the quadric's stage 1 (run() computes every quadric's at once on SIMD
// lanes, detail::stage1_lanes: the same bits as detail::stage1<double>).
QuadVals quad_enclosure(const detail::Stage1<double>& s1, const core::QuadTrace& tr) {
  const detail::FastCoeffs fc = detail::fast_coeffs_of(s1);
  QuadVals qv;
  qv.A = {tr.A, dist_around(tr.A, fc.A, fc.eA)};
  qv.B = {tr.B, dist_around(tr.B, fc.B, fc.eB)};
  qv.C = {tr.C, dist_around(tr.C, fc.C, fc.eC)};
  qv.ds = {tr.ds, kInf}, qv.t0 = {tr.t0, kInf}, qv.t1 = {tr.t1, kInf};
  qv.roots_enclosed = false;
  qv.t0x = qv.t1x = {0, 0};
  if (tr.branch == core::Branch::kAZero) {
    qv.disc = {tr.disc, kInf};
    return qv;
  }
  qv.disc = {tr.disc, dist_around(tr.disc, fc.D, fc.eD)};
  if (tr.branch == core::Branch::kDiscNegative) return qv;
  detail::RootEnclosure re;
  if (detail::enclose_roots(fc, &re)) {
    qv.ds.e = dist(tr.ds, re.ds);
    qv.t0.e = dist(tr.t0, re.t0);
    qv.t1.e = dist(tr.t1, re.t1);
    qv.roots_enclosed = true;
    qv.t0x = re.t0, qv.t1x = re.t1;
  }
  return qv;
}

// ---- Method kRunning: running error analysis, operation by operation ---------

template <typename A>
QuadVals quad_running(const float* q, const core::Ray& ray, const core::QuadTrace& tr) {
  using O = Ops<A>;
  // The listing's order, operation for operation: the model's own code
  // (core::quadratic) run on values that carry their error bound.
  auto [Aq, Bq, Cq] = core::quadratic<O>(q, ray);
  const Fv two = O::constant(2.0F), four = O::constant(4.0F);
  auto mul3 = [](Fv x, Fv y, Fv z) __attribute__((always_inline)) { return O::mul(O::mul(x, y), z); };
  // Stored, tested and used from here on: the safe (fixed) bounds.
  Aq.e = O::fixv(Aq), Bq.e = O::fixv(Bq), Cq.e = O::fixv(Cq);
  if (!same_float(Aq.v, tr.A) || !same_float(Bq.v, tr.B) || !same_float(Cq.v, tr.C)) mismatch("A, B, C");
  QuadVals qv;
  qv.A = Aq, qv.B = Bq, qv.C = Cq;
  qv.disc = {tr.disc, kInf}, qv.ds = {tr.ds, kInf}, qv.t0 = {tr.t0, kInf}, qv.t1 = {tr.t1, kInf};
  qv.roots_enclosed = false;
  qv.t0x = qv.t1x = {0, 0};
  if (A::eq(Aq.v, 0.0F)) return qv;
  Fv disc = O::sub(O::mul(Bq, Bq), mul3(four, Aq, Cq));
  disc.e = O::fixv(disc);
  if (!same_float(disc.v, tr.disc)) mismatch("disc");
  qv.disc = disc;
  if (A::lt(disc.v, 0.0F)) return qv;
  Fv ds = O::sqrt(disc);
  ds.e = O::fixv(ds);
  const Fv two_a = O::mul(two, Aq);
  const Fv minus_b{core::negate(Bq.v), Bq.e};
  Fv t0 = O::div(O::sub(minus_b, ds), two_a);
  Fv t1 = O::div(O::add(minus_b, ds), two_a);
  t0.e = O::fixv(t0), t1.e = O::fixv(t1);
  if (!same_float(ds.v, tr.ds) || !same_float(t0.v, tr.t0) || !same_float(t1.v, tr.t1)) mismatch("roots");
  qv.ds = ds, qv.t0 = t0, qv.t1 = t1;
  return qv;
}

// |estimate| for a nonnegative float input: the bit trick with the sign bit cleared.
float estimate_magnitude(float n, const core::Profile& p) {
  return core::from_bits(core::invsqrt_estimate_bits(core::bits(n), p.read, p.beyond) & ~core::kSignBit);
}

// kEnclosure's hit: the exact hit enclosed in double from the winner's root
// enclosure (fast.hpp, enclose_hit), then (a)'s inverse square root: the
// bit trick on N_f, the float nearest the exact |n|^2, whose range is that
// of the floats of the |n|^2 enclosure (RN is monotone, so is the estimate:
// docs/invsqrt.md), and the Newton step exact at the exact |n|^2. Each bound
// is the farthest point of the enclosure from the trace's float (the normal's
// float is the kernel's n * y under the profile).
template <typename A>
void hit_enclosure(VectorBounds& vb, const float* q, const core::Ray& ray, const core::Trace& tr,
                   const core::Profile& prof, bool enclosed, const detail::Iv& tx) {
  using namespace detail;
  vb.invsqrt_estimate_certain = false;
  if (!enclosed) {
    vb.t = kInf, vb.norm2 = kInf, vb.invsqrt = kInf;
    vb.point = vb.normal = vb.gradient = {kInf, kInf, kInf};
    return;
  }
  const HitEnclosure h = enclose_hit(q, ray, tx);
  for (std::size_t k = 0; k < 3; ++k) {
    vb.point[k] = dist(tr.point[k], h.p[k]);
    vb.gradient[k] = dist(tr.gradient[k], h.n[k]);
  }
  vb.norm2 = dist(tr.norm2, h.norm2);
  Iv y{0, 0};
  bool have_y = false;
  if (iv_finite(h.norm2)) {
    // |n|^2 >= 0, and RN of an exact 0 is +0 (a lower end -2^-1074 would
    // give -0, whose estimate is not on the positive floats' monotone line).
    const float flo = static_cast<float>(std::fmax(0.0, h.norm2.lo)), fhi = static_cast<float>(h.norm2.hi);
    if (std::isfinite(fhi)) {
      const float ea = core::from_bits(core::invsqrt_estimate_bits(core::bits(flo), prof.read, prof.beyond));
      const float eb = core::from_bits(core::invsqrt_estimate_bits(core::bits(fhi), prof.read, prof.beyond));
      if (std::signbit(ea) == std::signbit(eb) && std::isfinite(ea) && std::isfinite(eb)) {
        // The estimates of the floats between flo and fhi lie between ea and eb.
        const double a = ea, b = eb;
        const Iv y0{a < b ? a : b, a < b ? b : a};
        vb.invsqrt_estimate_certain = core::bits(ea) == core::bits(eb);
        y = iv_mul(y0, iv_sub(iv_point(1.5), iv_mul(iv_scale(h.norm2, 0.5), iv_sqr(y0))));
        have_y = iv_finite(y);
      }
    }
  }
  if (!have_y) {
    vb.invsqrt = kInf;
    vb.normal = {kInf, kInf, kInf};
    return;
  }
  vb.invsqrt = dist(tr.mod.result, y);
  for (std::size_t r = 0; r < 3; ++r) vb.normal[r] = dist(A::mul(tr.gradient[r], tr.mod.result), iv_mul(h.n[r], y));
}

template <typename A>
VectorBounds run(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof, BoundMethod method) {
  VectorBounds vb;
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  if (tr.evaluated != v.num_quads) mismatch("quadric count");
  const double eps = epsilon(prof);
  // The winner must be one of the evaluated quadrics (cand and has below
  // are read at the index).
  if (tr.index < -1 || tr.index >= static_cast<std::int32_t>(n)) mismatch("winner");
  vb.defined = true;
  vb.quads.reserve(n);
  vb.index = tr.index;
  // Entries 0 .. n-1 are set by the loop below and only those are read (no
  // zero fill of 50 entries per vector).
  std::array<Fv, core::layout::kMaxQuads> cand;
  std::array<char, core::layout::kMaxQuads> has;
  bool win_enclosed = false;
  detail::Iv win_x{0, 0};
  detail::Stage1Lanes lanes;  // uninitialised: filled for the enclosure method
  if (method == BoundMethod::kEnclosure && n > 0) detail::stage1_lanes(v.quads.front().data(), n, v.ray, &lanes);
  for (std::size_t x = 0; x < n; ++x) {
    const float* q = v.quads[x].data();
    const core::QuadTrace& qt = tr.quads[x];
    const QuadVals qv =
        method == BoundMethod::kEnclosure ? quad_enclosure(lanes.at(x), qt) : quad_running<A>(q, v.ray, qt);
    const QuadOut qo = decide<A>(qv, eps, prof.eps, qt);
    has[x] = qo.has_cand;
    cand[x] = qo.cand;
    if (static_cast<std::int32_t>(x) == tr.index) win_enclosed = qo.cand_enclosed, win_x = qo.cand_x;
    const QuadBounds& qb = qo.b;
    const auto xi = static_cast<std::int32_t>(x);
    if (qb.at_risk_a_zero) vb.at_risk.push_back({Decision::kAZero, xi});
    if (qb.at_risk_disc_sign) vb.at_risk.push_back({Decision::kDiscSign, xi});
    if (qb.at_risk_t1_eps) vb.at_risk.push_back({Decision::kEpsT1, xi});
    if (qb.at_risk_t0_eps) vb.at_risk.push_back({Decision::kEpsT0, xi});
    if (qb.at_risk_cap) vb.at_risk_cap = true;
    vb.quads.push_back(qb);
  }
  // The scan. Enclosures of the candidates' exact values; another candidate
  // whose enclosure meets the winner's (and may be below the cap) may be the
  // exact nearest (ties included: the first index wins).
  // Two enclosures meet when |c_x - c_w| <= e_x + e_w (tested as near_threshold
  // does, flagging at least those); c_x may be below the cap when c_x - e_x < kCap.
  auto finite = [&](std::size_t x) { return std::isfinite(cand[x].v) && cand[x].e < kInf; };
  const int w = tr.index;
  if (w >= 0) {
    const auto wu = static_cast<std::size_t>(w);
    if (!has[wu]) mismatch("winner");
    const bool fw = finite(wu);
    const double cw = cand[wu].v, ew = cand[wu].e;
    for (std::size_t x = 0; x < n; ++x) {
      if (x == wu || !has[x]) continue;
      if (!fw || !finite(x)) {
        vb.at_risk_nearest = true;
        continue;
      }
      const double cx = cand[x].v, ex = cand[x].e;
      const bool below_cap = cx < kCap || (ex > 0 && up(ex) >= cx - kCap);
      const double d = cx - cw;
      if (below_cap && up(ex + ew) >= (d < 0 ? -d : d)) vb.at_risk_nearest = true;
    }
    if (vb.at_risk_nearest) vb.at_risk.push_back({Decision::kNearest, w});
  }
  for (std::size_t x = 0; x < n; ++x)
    if (has[x] && vb.quads[x].at_risk_cap) vb.at_risk.push_back({Decision::kCapBound, static_cast<std::int32_t>(x)});

  if (w < 0) {
    vb.t = kNaN, vb.norm2 = kNaN, vb.invsqrt = kNaN;
    vb.point = vb.normal = vb.gradient = {kNaN, kNaN, kNaN};
    return vb;
  }
  // The hit: the listing's order (core/kernel.hpp, evaluate_with).
  const Fv t = cand[static_cast<std::size_t>(w)];
  if (!same_float(t.v, tr.t_final)) mismatch("t_final");
  vb.t = t.e;
  const float* q = v.quads[static_cast<std::size_t>(w)].data();
  if (method == BoundMethod::kEnclosure) {
    hit_enclosure<A>(vb, q, v.ray, tr, prof, win_enclosed, win_x);
    return vb;
  }
  const AOps<A> X{t.e};
  const Av ta{t.v, 1.0, 0.0};
  Av p[3], nv[3];
  for (std::size_t k = 0; k < 3; ++k) {
    p[k] = X.add(X.ld(v.ray.origin[k]), X.mul(ta, X.ld(v.ray.direction[k])));
    vb.point[k] = av_bound(p[k], X.E);
  }
  for (std::size_t r = 0; r < 3; ++r) {
    nv[r] = X.add(X.add(X.add(X.mul(X.ld(q[core::layout::kGradientRows[r][0]]), p[0]), X.mul(X.ld(q[core::layout::kGradientRows[r][1]]), p[1])),
                        X.mul(X.ld(q[core::layout::kGradientRows[r][2]]), p[2])),
                  X.ld(q[core::layout::kGradientRows[r][3]]));
    vb.gradient[r] = av_bound(nv[r], X.E);
  }
  const Av N = X.add(X.add(X.mul(nv[0], nv[0]), X.mul(nv[1], nv[1])), X.mul(nv[2], nv[2]));
  const double EN = av_bound(N, X.E);
  vb.norm2 = EN;
  for (std::size_t k = 0; k < 3; ++k)
    if (!same_float(p[k].v, tr.point[k]) || !same_float(nv[k].v, tr.gradient[k])) mismatch("hit");
  if (!same_float(N.v, tr.norm2)) mismatch("norm2");

  // calcInvSqRoot. (a) applies the bit trick to N_f = the float nearest the
  // exact |n|^2 and the Newton step h(y0) = y0 (3/2 - |n|^2 y0^2 / 2) exactly;
  // the kernel to its own float N^. Split
  //   y_k - y_a = [y_k - h(y0_k)] + [h(y0_k) - h(y0_a)],  h at the exact |n|^2:
  // the first is the running error of the kernel's four Newton operations with
  // y0_k an exact constant; the second is at most max|h'| |y0_k - y0_a|, with
  // |h'(y)| = 1.5 |1 - |n|^2 y^2| and y0_a confined by N_f's range.
  const float y0 = core::from_bits(core::invsqrt_estimate_bits(core::bits(N.v), prof.read, prof.beyond));
  if (!same_float(y0, tr.mod.estimate)) mismatch("invsqrt estimate");
  const Av Y0 = X.k(y0);
  const Av hn = X.mul(N, X.k(0.5F));
  Av y = X.mul(Y0, X.sub(X.k(1.5F), X.mul(X.mul(hn, Y0), Y0)));
  if (!same_float(y.v, tr.mod.result)) mismatch("invsqrt result");
  bool certain = false;
  if (std::isfinite(N.v) && EN < kInf && std::isfinite(y0)) {
    const double nlo = std::fmax(0.0, lo_of(N.v, EN)), nhi = hi_of(N.v, EN);
    const float flo = static_cast<float>(nlo), fhi = static_cast<float>(nhi);  // RN is monotone
    if (std::isfinite(fhi)) {
      const double ymax = estimate_magnitude(flo, prof), ymin = estimate_magnitude(fhi, prof);
      const double yk = std::fabs(static_cast<double>(y0));
      certain = ymax == ymin;
      if (!certain) {
        const double d1 = ymax - yk, d2 = yk - ymin;  // >= 0 (monotone estimate)
        const double dy0 = next_up(std::fmax(d1, d2));
        const double wlo = next_down(ymin * ymin * nlo);  // ymin^2 exact
        const double whi = next_up(ymax * ymax * nhi);
        const double m = std::fmax(std::fmax(next_up(whi - 1.0), next_up(1.0 - wlo)), 0.0);
        y.r = uadd(y.r, umul(next_up(1.5 * m), dy0));
      }
    } else {
      y.r = kInf;
    }
  } else {
    y.r = kInf;
  }
  vb.invsqrt = av_bound(y, X.E);
  vb.invsqrt_estimate_certain = certain;
  for (std::size_t r = 0; r < 3; ++r) vb.normal[r] = av_bound(X.mul(nv[r], y), X.E);
  return vb;
}

}  // namespace

VectorBounds bound(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                   BoundMethod method) {
  if (detail::domain_of(v) != Domain::kOk) return VectorBounds{};
  return core::with_arith(profile, [&]<typename A>() { return run<A>(v, trace, profile, method); });
}

VectorBounds bound(const vectors::Vector& v, const core::Profile& profile, BoundMethod method) {
  if (detail::domain_of(v) != Domain::kOk) return VectorBounds{};
  core::Trace tr;
  core::evaluate(v.input(), profile, &tr);
  return bound(v, tr, profile, method);
}

}  // namespace quadcheck::oracle
