// quadcheck vectors: ray kinds and the single-family vector sets.
//
// All geometry is in double (GLM); origin, direction and coefficients are
// rounded once to float. Random choices come from Rng (raw 64-bit outputs),
// never from the standard distributions.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/random.hpp"

namespace quadcheck::vectors {
namespace {

using glm::dvec3;

constexpr double kPi = 3.14159265358979323846;

constexpr RayKindInfo kRayKinds[] = {
    {RayKind::kCamera, "camera", "a pinhole camera's rays, one per pixel centre of a width x height image, at the target"},
    {RayKind::kGrazing, "grazing", "through a surface point at an angle to the tangent plane of pi/2 down to 1e-7 and 0 (tangent)"},
    {RayKind::kSecondary, "secondary", "starting on or just off the surface (offsets 0, +-2^-4 .. 2^-40), leaving or entering"},
    {RayKind::kAsymptotic, "asymptotic", "along an asymptotic direction (d^T B d = 0, so A near 0), exact or perturbed by 2^-24 .. 1e-2"},
    {RayKind::kEpsilon, "epsilon", "through a surface point from a distance 0.0008 (1 + k 2^-14), |k| <= 16: the near root at the epsilon"},
    {RayKind::kScaled, "scaled", "direction scaled by 2^-100 .. 2^100 or 10^-30 .. 10^30, or the origin up to 1e30 away"},
    {RayKind::kSpecials, "specials", "a grazing ray with one ray word or coefficient replaced by a special float or moved 1-8 ulps"},
};

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
std::uint64_t hash_name(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return h;
}

dvec3 g(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 a3(const dvec3& v) { return {v.x, v.y, v.z}; }

dvec3 random_unit(Rng& rng) {
  for (;;) {
    const dvec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l = glm::length(v);
    if (l > 1e-3 && l <= 1.0) return v / l;
  }
}

// Any unit vector perpendicular to n (|n| = 1), rotated by phi about n.
dvec3 tangent(const dvec3& n, double phi) {
  const dvec3 helper = std::fabs(n.x) < 0.6 ? dvec3{1, 0, 0} : dvec3{0, 1, 0};
  const dvec3 t1 = glm::normalize(glm::cross(n, helper));
  const dvec3 t2 = glm::cross(n, t1);
  return std::cos(phi) * t1 + std::sin(phi) * t2;
}

double size_of(const Shape& s) {
  const auto& a = s.params.semi_axes;
  return std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])}) * std::fabs(s.params.scale);
}

Vector make_vector(std::string id, const RayD& r, const std::vector<Shape>& shapes) {
  Vector v;
  v.id = std::move(id);
  v.ray = to_float(r);
  for (const auto& s : shapes) v.quads.push_back(s.coeffs);
  v.num_quads = static_cast<std::int32_t>(v.quads.size());
  return v;
}

std::string fmt(const char* f, double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

}  // namespace

std::span<const RayKindInfo> ray_kinds() { return kRayKinds; }

const RayKindInfo* find_ray_kind(std::string_view name) {
  for (const auto& k : kRayKinds)
    if (k.name == name) return &k;
  return nullptr;
}

core::Ray to_float(const RayD& r) {
  core::Ray out;
  for (std::size_t k = 0; k < 3; ++k) {
    out.origin[k] = static_cast<float>(r.origin[k]);
    out.direction[k] = static_cast<float>(r.direction[k]);
  }
  return out;
}

RayD camera_ray(const Camera& cam, int row, int col) {
  const dvec3 eye = g(cam.eye);
  const dvec3 fwd = glm::normalize(g(cam.target) - eye);
  const dvec3 right = glm::normalize(glm::cross(g(cam.up), fwd));  // +x when up = +y, forward = +z
  const dvec3 up = glm::cross(fwd, right);
  const double half_h = std::tan(cam.fov_y / 2);
  const double half_w = half_h * cam.width / cam.height;
  const double sx = (2.0 * (col + 0.5) / cam.width - 1.0) * half_w;
  const double sy = (1.0 - 2.0 * (row + 0.5) / cam.height) * half_h;
  dvec3 d = fwd + sx * right + sy * up;
  if (cam.normalise) d = glm::normalize(d);
  return {cam.eye, a3(d)};
}

Vec3 unit_normal(const Shape& s, const Vec3& p) {
  const dvec3 n = g(half_gradient(s.world, p));
  const double l = glm::length(n);
  if (!(l > 0) || !std::isfinite(l)) return {0.5773502691896258, 0.5773502691896258, 0.5773502691896258};
  return a3(n / l);
}

RayD grazing_ray(const Shape& s, const Vec3& p, double angle, double phi, double dist) {
  const dvec3 n = g(unit_normal(s, p));
  const dvec3 d = std::cos(angle) * tangent(n, phi) - std::sin(angle) * n;
  return {a3(g(p) - dist * d), a3(d)};
}

Vec3 asymptotic_direction(const Mat4& m, bool& exists) {
  Mat4 vecs{};
  const auto e = symmetric_eigen(m, 3, &vecs);
  const auto col = [&](std::size_t k) { return dvec3{vecs[0][k], vecs[1][k], vecs[2][k]}; };
  const double big = std::max({std::fabs(e[0]), std::fabs(e[1]), std::fabs(e[2])});
  std::size_t small = 0;
  for (std::size_t k = 1; k < 3; ++k)
    if (std::fabs(e[k]) < std::fabs(e[small])) small = k;
  exists = true;
  if (!(big > 0) || std::fabs(e[small]) <= 1e-12 * big) return a3(glm::normalize(col(small)));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      if (e[i] > 0 && e[j] < 0)
        return a3(glm::normalize(std::sqrt(-e[j]) * col(i) + std::sqrt(e[i]) * col(j)));
  exists = false;
  return a3(glm::normalize(col(small)));
}

void generate_surfaces(const QuadricKind* kind, const GenOptions& opt, const VectorSink& sink) {
  const RayKindInfo* rk = find_ray_kind(opt.rays);
  if (!rk) return;
  const auto kinds = quadric_kinds();
  const std::string fam = kind ? std::string(kinds[static_cast<std::size_t>(*kind)].name) : "mixed";
  Rng rng(splitmix(opt.seed ^ hash_name(fam) ^ (hash_name(rk->name) << 1)));
  const int nq = std::clamp(opt.quads_per_vector, 1, 50);

  auto pick_kind = [&]() {
    return kind ? *kind : static_cast<QuadricKind>(rng.below(kinds.size()));
  };
  auto scene = [&](QuadricKind target_kind) {
    std::vector<Shape> shapes;
    ShapeParams p = random_shape_params(target_kind, rng, -1, 1);
    p.factor = opt.scale;
    shapes.push_back(make_shape(target_kind, p));
    for (int q = 1; q < nq; ++q) {
      const QuadricKind k = kind ? *kind : pick_kind();
      ShapeParams o = random_shape_params(k, rng, -4, 4);
      o.factor = opt.scale;
      shapes.push_back(make_shape(k, o));
    }
    return shapes;
  };
  // A point of the target and its unit normal (the centre and a random
  // normal when the surface is empty).
  auto target_point = [&](const Shape& s, Vec3& p) {
    const double u = rng.unit(), v = rng.unit();
    if (!surface_point(s, u, v, p)) p = s.params.centre;
  };

  const std::int64_t count = std::max<std::int64_t>(opt.count, 0);
  if (rk->kind == RayKind::kCamera) {
    Camera cam;
    cam.width = std::max(opt.width, 1);
    cam.height = std::max(opt.height, 1);
    std::int64_t written = 0;
    for (int image = 0; written < count; ++image) {
      const auto shapes = scene(pick_kind());
      const Shape& t = shapes.front();
      cam.target = t.params.centre;
      const dvec3 dir = random_unit(rng);
      cam.eye = a3(g(t.params.centre) - (6.0 * std::max(size_of(t), 0.5)) * dir);
      cam.up = a3(std::fabs(dir.y) < 0.9 ? dvec3{0, 1, 0} : dvec3{1, 0, 0});
      for (int row = 0; row < cam.height && written < count; ++row)
        for (int c = 0; c < cam.width && written < count; ++c, ++written) {
          char id[48];
          std::snprintf(id, sizeof id, "camera/i%04d/r%02dc%02d", image, row, c);
          sink(make_vector(id, camera_ray(cam, row, c), shapes));
        }
    }
    return;
  }

  static constexpr double kAngles[] = {kPi / 2, kPi / 4, 0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 0.0};
  static constexpr const char* kWords[16] = {"ray.px", "ray.py", "ray.pz", "ray.dx", "ray.dy", "ray.dz",
                                             "quad.a", "quad.b", "quad.c", "quad.d", "quad.e", "quad.f",
                                             "quad.g", "quad.h", "quad.i", "quad.j"};
  for (std::int64_t n = 0; n < count; ++n) {
    const auto shapes = scene(pick_kind());
    const Shape& s = shapes.front();
    Vec3 p;
    target_point(s, p);
    const double size = std::max(size_of(s), 1e-300);
    const double phi = rng.uniform(0, 2 * kPi);
    const double dist = rng.uniform(2, 6) * size;
    char head[32];
    std::snprintf(head, sizeof head, "%s/%05lld", std::string(rk->name).c_str(), static_cast<long long>(n));
    std::string id = head;
    RayD r;
    switch (rk->kind) {
      case RayKind::kCamera: break;
      case RayKind::kGrazing: {
        const double angle = kAngles[rng.below(std::size(kAngles))];
        r = grazing_ray(s, p, angle, phi, dist);
        id += "/angle=" + fmt("%.3g", angle);
        break;
      }
      case RayKind::kSecondary: {
        const dvec3 nn = g(unit_normal(s, p));
        const std::int64_t e = rng.between(3, 40);
        const double off = rng.coin(0.15) ? 0.0 : (rng.coin() ? 1.0 : -1.0) * std::ldexp(size, -static_cast<int>(e));
        dvec3 d = random_unit(rng);
        const bool leaving = rng.coin(0.6);
        if ((glm::dot(d, nn) > 0) != leaving) d = -d;
        r = {a3(g(p) + off * nn), a3(d)};
        id += "/off=" + fmt("%.3g", off) + (leaving ? "/leaving" : "/entering");
        break;
      }
      case RayKind::kAsymptotic: {
        bool exists = false;
        dvec3 d = g(asymptotic_direction(s.world, exists));
        static constexpr double kEta[] = {0.0, 0x1p-24, 1e-6, 1e-4, 1e-2};
        const double eta = kEta[rng.below(std::size(kEta))];
        d = glm::normalize(d + eta * random_unit(rng));
        r = {a3(g(p) - dist * d), a3(d)};
        id += "/eta=" + fmt("%.3g", eta) + (exists ? "" : "/definite");
        break;
      }
      case RayKind::kEpsilon: {
        const double angle = rng.uniform(0.3, kPi / 2);
        const RayD base = grazing_ray(s, p, angle, phi, 1.0);
        const std::int64_t k = rng.between(-16, 16);
        const double t = core::kEpsilon * (1.0 + static_cast<double>(k) * 0x1p-14);
        r = {a3(g(p) - t * g(base.direction)), base.direction};
        id += "/k=" + std::to_string(k);
        break;
      }
      case RayKind::kScaled: {
        const double angle = rng.uniform(0.2, 1.4);
        const auto variant = rng.below(3);
        if (variant == 1) {
          const double far = std::pow(10.0, static_cast<double>(rng.between(1, 30)));
          r = grazing_ray(s, p, angle, phi, far);
          id += "/origin-at=" + fmt("%.0e", far);
        } else {
          r = grazing_ray(s, p, angle, phi, dist);
          const std::int64_t j = variant == 0 ? rng.between(-100, 100) : rng.between(-30, 30);
          const double f = variant == 0 ? std::ldexp(1.0, static_cast<int>(j)) : std::pow(10.0, static_cast<double>(j));
          for (auto& x : r.direction) x *= f;
          id += (variant == 0 ? "/dir-x2^" : "/dir-x10^") + std::to_string(j);
        }
        break;
      }
      case RayKind::kSpecials: break;
    }
    if (rk->kind == RayKind::kSpecials) {
      r = grazing_ray(s, p, rng.uniform(0.2, 1.4), phi, dist);
      Vector v = make_vector("", r, shapes);
      const auto w = static_cast<std::size_t>(rng.below(16));
      float& slot = w < 3 ? v.ray.origin[w] : w < 6 ? v.ray.direction[w - 3] : v.quads[0][w - 6];
      if (rng.coin(0.7)) {
        const auto sp = core::float_class_specials();
        slot = core::from_bits(sp[rng.below(sp.size())].bits);
      } else {
        const std::int64_t k = rng.between(1, 8);
        slot = core::step_ulps(slot, rng.coin() ? k : -k);
      }
      v.id = id + "/" + kWords[w] + "=" + format_bits(core::bits(slot));
      sink(v);
      continue;
    }
    sink(make_vector(id, r, shapes));
  }
}

std::string surfaces_params_json(const QuadricKind* kind, const GenOptions& opt) {
  nlohmann::ordered_json p;
  p["family"] = kind ? std::string(quadric_kinds()[static_cast<std::size_t>(*kind)].name) : "mixed";
  p["rays"] = opt.rays;
  p["count"] = opt.count;
  p["quads_per_vector"] = opt.quads_per_vector;
  p["scale"] = opt.scale;
  if (opt.rays == "camera") p["image"] = {opt.width, opt.height};
  return p.dump();
}

}  // namespace quadcheck::vectors
