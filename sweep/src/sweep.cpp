#include "quadcheck/sweep/sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/reports/conditioning.hpp"
#include "quadcheck/reports/tightness.hpp"
#include "quadcheck/vectors/random.hpp"
#include "quadcheck/vectors/stress.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::sweep {
namespace {

namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;
using V3 = std::array<double, 3>;

// The constructions shared with the bounds' conditioning tests live in
// vectors/stress.hpp (grazing, distance, double_root and their helpers).
using qv::stress::random_unit;
using qv::stress::single;
using qv::stress::sphere;

// The parameter of point i of n, per kind.
double parameter(Kind k, int i, int n) {
  const double f = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
  switch (k) {
    case Kind::kGrazing: return std::ldexp(1.0, -(1 + i));            // theta = 2^-1 ..
    case Kind::kDistance: return std::pow(10.0, 3.0 * f);             // D = 1 .. 1000
    case Kind::kScale: return std::exp2(-12.0 + 24.0 * f);            // s = 2^-12 .. 2^12
    case Kind::kDoubleRoot: return std::ldexp(1.0, -(2 + i));         // h = 2^-2 ..
    case Kind::kNearPlanar: return std::ldexp(1.0, -(4 + 2 * i));     // alpha = 2^-4 ..
    case Kind::kNearEps: return std::ldexp(1.0, -(2 + 2 * i));        // delta = 2^-2 ..
    case Kind::kNearCap: return std::ldexp(1.0, -(3 + 3 * i));        // delta = 2^-3 ..
  }
  return 0;
}

// One vector of kind k at parameter p.
qv::Vector make(Kind k, double p, qv::Rng& r) {
  switch (k) {
    case Kind::kGrazing: return qv::stress::grazing(p, r);
    case Kind::kDistance: return qv::stress::distance(p, r);
    case Kind::kScale: {
      // One scene (sphere of radius 1 near the origin, ray from 5 away)
      // with every length multiplied by p.
      const V3 cu = random_unit(r), wu = random_unit(r);
      std::array<float, 3> c{};
      for (std::size_t i = 0; i < 3; ++i) c[i] = static_cast<float>(p * cu[i]);
      V3 o{}, d{};
      for (std::size_t i = 0; i < 3; ++i) {
        o[i] = c[i] + p * 5 * wu[i];
        d[i] = -wu[i] + r.uniform(-0.1, 0.1);
      }
      return single(sphere(c, p), o, d);
    }
    case Kind::kDoubleRoot: return qv::stress::double_root(p, r);  // h jittered in [p, 2p)
    case Kind::kNearPlanar: {
      // p |x|^2 - x + 1 = 0: the plane x = 1 bent by p; ray from near the
      // origin along about +x. A = p |d|^2 -> 0: the near root cancels.
      const qv::Coeffs q{static_cast<float>(p), 0, 0, -0.5F, static_cast<float>(p), 0, 0,
                         static_cast<float>(p), 0, 1};
      const V3 o{r.uniform(-0.05, 0.05), r.uniform(-0.05, 0.05), r.uniform(-0.05, 0.05)};
      const V3 d{1, r.uniform(-0.1, 0.1), r.uniform(-0.1, 0.1)};
      return single(q, o, d);
    }
    case Kind::kNearEps: {
      // Unit sphere; origin outside it, the hit eps (1 +- p') ahead along the
      // ray, p' in [p/2, 3p/2], either sign.
      const V3 nv = random_unit(r);
      const double t = core::kEpsilon * (1 + (r.coin() ? 1 : -1) * p * r.uniform(0.5, 1.5));
      V3 o{}, d{};
      const V3 w = random_unit(r);
      for (std::size_t i = 0; i < 3; ++i) d[i] = -nv[i] + 0.3 * w[i];
      for (std::size_t i = 0; i < 3; ++i) o[i] = nv[i] - t * d[i];
      return single(sphere({0, 0, 0}, 1), o, d);
    }
    case Kind::kNearCap: {
      // Sphere of radius R = cap on the x axis (a radius comparable to the
      // distance keeps its float coefficients meaningful); ray from near the
      // origin along +x, the hit at cap (1 +- p'), p' in [p/2, 3p/2].
      const double t = qo::kCap * (1 + (r.coin() ? 1 : -1) * p * r.uniform(0.5, 1.5));
      return single(sphere({static_cast<float>(t + qo::kCap), 0, 0}, qo::kCap), {0, r.uniform(-0.1, 0.1), 0},
                 {1, 0, 0});
    }
  }
  return {};
}

// The fits docs/error-analysis.md makes claims about: field, the points, and
// the exponent of the growth.
std::vector<Fit> planned_fits(Kind k, const std::vector<Point>& pts) {
  const int n = static_cast<int>(pts.size());
  auto first_at_least = [&](double x) {
    int i = 0;
    while (i < n && pts[static_cast<std::size_t>(i)].parameter < x) ++i;
    return i;
  };
  auto last_at_least = [&](double x) {
    int i = n - 1;
    while (i >= 0 && pts[static_cast<std::size_t>(i)].parameter < x) --i;
    return i;
  };
  switch (k) {
    case Kind::kGrazing: return {{"t", 0, 1, std::min(n - 1, 7), -1.0}};
    case Kind::kDistance: {
      const int from = first_at_least(10.0 - 1e-9);
      return {{"t", 0, from, n - 1, 2.0}, {"normal", 0, from, n - 1, 2.0}};
    }
    case Kind::kScale: return {{"t", 0, 0, n - 1, 0.0}};
    case Kind::kDoubleRoot: return {{"t", 0, std::min(n - 1, 2), last_at_least(std::ldexp(1.0, -10)), -0.5}};
    case Kind::kNearPlanar: return {{"t", 0, 0, last_at_least(std::ldexp(1.0, -16)), -1.0}};
    case Kind::kNearEps:
    case Kind::kNearCap: return {};
  }
  return {};
}

double slope(const std::vector<Point>& pts, const Fit& f, Kind k) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int i = f.from; i <= f.to; ++i) {
    const Point& p = pts[static_cast<std::size_t>(i)];
    const double y = f.field == "t" ? p.t_error : p.normal_error;
    const double x = k == Kind::kGrazing ? p.measure : p.parameter;
    if (!(x > 0) || !(y > 0)) continue;
    const double lx = std::log10(x), ly = std::log10(y);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  const double den = n * sxx - sx * sx;
  return n >= 2 && den > 0 ? (n * sxy - sx * sy) / den : std::nan("");
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kGrazing: return "grazing";
    case Kind::kDistance: return "distance";
    case Kind::kScale: return "scale";
    case Kind::kDoubleRoot: return "double-root";
    case Kind::kNearPlanar: return "near-planar";
    case Kind::kNearEps: return "near-eps";
    case Kind::kNearCap: return "near-cap";
  }
  return "?";
}

std::optional<Kind> parse_kind(std::string_view name) {
  for (Kind k : kKinds)
    if (name == kind_name(k)) return k;
  return std::nullopt;
}

const char* parameter_name(Kind k) {
  switch (k) {
    case Kind::kGrazing: return "sin(theta), angle to the tangent plane";
    case Kind::kDistance: return "D, distance of the sphere from the origin";
    case Kind::kScale: return "s, scale of the whole scene";
    case Kind::kDoubleRoot: return "h, 1 - height of the ray above the centre (disc ~ 8h)";
    case Kind::kNearPlanar: return "alpha, the quadratic coefficient (|A| ~ alpha)";
    case Kind::kNearEps: return "delta, |t / eps - 1|";
    case Kind::kNearCap: return "delta, |t / cap - 1|";
  }
  return "?";
}

Result run(const Options& opt, const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  Result res;
  res.options = opt;
  qv::Rng rng(opt.seed);
  qo::Options oo;
  oo.profile = opt.profile;
  const std::uint64_t total = static_cast<std::uint64_t>(opt.points) * static_cast<std::uint64_t>(opt.per_point);
  std::uint64_t done = 0;
  for (int i = 0; i < opt.points; ++i) {
    Point pt;
    pt.parameter = parameter(opt.kind, i, opt.points);
    std::vector<double> te, tb, ne, nb, ms;
    std::uint64_t flips = 0, risk = 0;
    for (int s = 0; s < opt.per_point; ++s) {
      qv::Vector v = make(opt.kind, pt.parameter, rng);
      v.id = std::string(kind_name(opt.kind)) + "/" + std::to_string(i) + "/" + std::to_string(s);
      const core::Output out = core::evaluate(v.input(), opt.profile);
      const qo::Judgement j = qo::judge(v, qv::core_result(v.id, out), oo);
      ++pt.vectors;
      flips += qo::is_flip(j.rounding);
      risk += j.bound_applies && j.bounds.any_at_risk();
      pt.bound_bugs += j.bound_bug;
      if (opt.kind == Kind::kGrazing) {
        const auto c = reports::conditioning(v.ray, v.quads[0].data());
        if (c.hit) ms.push_back(c.sin_grazing);
      }
      if (j.bound_applies && j.hit_errors.same_hit && j.hit_errors.t.defined && j.hit_errors.t.exact != 0) {
        ++pt.hits;
        const double ax = std::fabs(j.hit_errors.t.exact);
        te.push_back(j.hit_errors.t.observed / ax);
        tb.push_back(j.bounds.t / ax);
        double n2 = 0, b2 = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          n2 += j.hit_errors.normal[k].observed * j.hit_errors.normal[k].observed;
          b2 += j.bounds.normal[k] * j.bounds.normal[k];
        }
        ne.push_back(std::sqrt(n2));
        nb.push_back(std::sqrt(b2));
      }
      if (progress) progress(++done, total);
    }
    pt.measure = opt.kind == Kind::kGrazing ? reports::quantile(ms, 0.5) : pt.parameter;
    pt.t_error = reports::quantile(te, 0.5);
    pt.t_bound = reports::quantile(tb, 0.5);
    pt.t_error_max = reports::quantile(te, 1.0);
    pt.normal_error = reports::quantile(ne, 0.5);
    pt.normal_bound = reports::quantile(nb, 0.5);
    pt.normal_error_max = reports::quantile(ne, 1.0);
    pt.flip_rate = pt.vectors ? static_cast<double>(flips) / pt.vectors : 0.0;
    pt.at_risk_rate = pt.vectors ? static_cast<double>(risk) / pt.vectors : 0.0;
    res.points.push_back(pt);
  }
  res.fits = planned_fits(opt.kind, res.points);
  for (Fit& f : res.fits) f.slope = slope(res.points, f, opt.kind);
  return res;
}

std::string json(const Result& r) {
  using J = nlohmann::ordered_json;
  auto num = [](double x) { return std::isfinite(x) ? J(x) : J(nullptr); };
  J o;
  o["kind"] = kind_name(r.options.kind);
  o["parameter"] = parameter_name(r.options.kind);
  o["points"] = r.options.points;
  o["per_point"] = r.options.per_point;
  o["seed"] = r.options.seed;
  o["profile"] = core::to_spec(r.options.profile);
  J pts = J::array();
  for (const Point& p : r.points)
    pts.push_back({{"parameter", p.parameter},
                   {"measure", num(p.measure)},
                   {"vectors", p.vectors},
                   {"hits", p.hits},
                   {"t_error_median", num(p.t_error)},
                   {"t_bound_median", num(p.t_bound)},
                   {"t_error_max", num(p.t_error_max)},
                   {"normal_error_median", num(p.normal_error)},
                   {"normal_bound_median", num(p.normal_bound)},
                   {"normal_error_max", num(p.normal_error_max)},
                   {"flip_rate", p.flip_rate},
                   {"at_risk_rate", p.at_risk_rate},
                   {"bound_bugs", p.bound_bugs}});
  o["results"] = pts;
  J fits = J::array();
  for (const Fit& f : r.fits)
    fits.push_back({{"field", f.field},
                    {"slope", num(f.slope)},
                    {"expected", f.expected},
                    {"from", f.from},
                    {"to", f.to}});
  o["fits"] = fits;
  return o.dump(2);
}

std::string table(const Result& r) {
  std::string s;
  char b[512];
  std::snprintf(b, sizeof b, "sweep %s: %s, %d vectors per point\n%12s %12s %6s %12s %12s %12s %12s %8s %8s\n",
                kind_name(r.options.kind), parameter_name(r.options.kind), r.options.per_point, "parameter",
                "measure", "hits", "med rel t", "bound t", "med |dn|", "bound n", "flips", "at risk");
  s += b;
  for (const Point& p : r.points) {
    std::snprintf(b, sizeof b, "%12.4g %12.4g %6d %12.3g %12.3g %12.3g %12.3g %7.1f%% %7.1f%%\n", p.parameter,
                  p.measure, p.hits, p.t_error, p.t_bound, p.normal_error, p.normal_bound, 100 * p.flip_rate,
                  100 * p.at_risk_rate);
    s += b;
  }
  for (const Fit& f : r.fits) {
    std::snprintf(b, sizeof b, "fitted slope of log10(median %s error), points %d..%d: %.3f (error analysis: %.1f)\n",
                  f.field.c_str(), f.from, f.to, f.slope, f.expected);
    s += b;
  }
  return s;
}

}  // namespace quadcheck::sweep
