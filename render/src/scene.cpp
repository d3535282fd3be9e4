#include "quadcheck/render/scene.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "quadcheck/vectors/io.hpp"

namespace quadcheck::render {
namespace {

vectors::Coeffs to_coeffs(const std::array<double, 10>& c) {
  vectors::Coeffs q{};
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = static_cast<float>(c[k]);
  return q;
}

}  // namespace

// Q(x) = a x^2 + 2b xy + 2c xz + 2d x + e y^2 + 2f yz + 2g y + h z^2 + 2i z + j
// (the form whose A, B, C the listing computes, core::quadratic).
vectors::Coeffs ellipsoid(std::array<double, 3> c, std::array<double, 3> r) {
  const double ia = 1 / (r[0] * r[0]), ie = 1 / (r[1] * r[1]), ih = 1 / (r[2] * r[2]);
  return to_coeffs({ia, 0, 0, -c[0] * ia, ie, 0, -c[1] * ie, ih, -c[2] * ih,
                    c[0] * c[0] * ia + c[1] * c[1] * ie + c[2] * c[2] * ih - 1});
}

vectors::Coeffs sphere(double cx, double cy, double cz, double r) {
  return to_coeffs({1, 0, 0, -cx, 1, 0, -cy, 1, -cz, cx * cx + cy * cy + cz * cz - r * r});
}

Scene default_scene() {
  Scene s;
  s.lights = {{-4, 6, 6}, {5, 3, 2}};
  s.objects.push_back({sphere(0, 0, 0, 1), {0.85, 0.2, 0.15}});
  s.objects.push_back({sphere(-2.2, -0.3, -1, 0.7), {0.2, 0.7, 0.25}});
  s.objects.push_back({ellipsoid({2.1, 0, -0.8}, {0.5, 1, 0.5}), {0.2, 0.4, 0.9}});
  s.objects.push_back({sphere(0.9, -0.65, 1.6, 0.35), {0.9, 0.8, 0.2}});
  // x^2 + (z + 4)^2 - 0.36 = 0: a vertical cylinder of radius 0.6 behind.
  s.objects.push_back({to_coeffs({1, 0, 0, 0, 0, 0, 0, 1, 4, 16 - 0.36}), {0.7, 0.5, 0.8}});
  // y + 1 = 0 (2g = 1, j = 1): the floor, a plane: A == 0 for every ray.
  s.objects.push_back({to_coeffs({0, 0, 0, 0, 0, 0, 0.5, 0, 0, 1}), {0.75, 0.75, 0.7}});
  return s;
}

Scene parse_scene(const std::string& text, const std::string& file) {
  Scene s;
  bool camera_seen = false;
  std::istringstream in(text);
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    std::vector<double> v;
    for (std::string w; words >> w;) {
      double x = 0;
      const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
      if (ec != std::errc{} || p != w.data() + w.size() || !std::isfinite(x))
        throw vectors::InputError(file, no, "'" + w + "' is not a finite number");
      v.push_back(x);
    }
    auto want = [&](std::size_t n, std::size_t n_colour) {
      if (v.size() != n && v.size() != n_colour)
        throw vectors::InputError(file, no,
                                  key + " takes " + std::to_string(n) +
                                      (n_colour != n ? " or " + std::to_string(n_colour) : std::string()) +
                                      " numbers, not " + std::to_string(v.size()));
    };
    auto colour = [&](std::size_t from) {
      std::array<double, 3> c{0.8, 0.8, 0.8};
      if (v.size() == from + 3)
        for (std::size_t k = 0; k < 3; ++k) {
          if (v[from + k] < 0 || v[from + k] > 1)
            throw vectors::InputError(file, no, "colour components must be in [0, 1]");
          c[k] = v[from + k];
        }
      return c;
    };
    if (key == "camera") {
      want(7, 7);
      if (camera_seen) throw vectors::InputError(file, no, "a second camera line");
      camera_seen = true;
      s.camera.eye = {v[0], v[1], v[2]};
      s.camera.look_at = {v[3], v[4], v[5]};
      s.camera.fov_degrees = v[6];
      if (!(v[6] > 0 && v[6] < 180)) throw vectors::InputError(file, no, "the field of view must be in (0, 180) degrees");
      if (v[0] == v[3] && v[1] == v[4] && v[2] == v[5])
        throw vectors::InputError(file, no, "the camera looks at its own eye");
    } else if (key == "light") {
      want(3, 3);
      s.lights.push_back({v[0], v[1], v[2]});
    } else if (key == "quadric") {
      want(10, 13);
      std::array<double, 10> c{};
      for (std::size_t k = 0; k < 10; ++k) c[k] = v[k];
      s.objects.push_back({to_coeffs(c), colour(10)});
    } else if (key == "sphere") {
      want(4, 7);
      if (!(v[3] > 0)) throw vectors::InputError(file, no, "the radius must be positive");
      s.objects.push_back({sphere(v[0], v[1], v[2], v[3]), colour(4)});
    } else {
      throw vectors::InputError(file, no, "'" + key + "': not camera, light, quadric or sphere");
    }
    if (key == "quadric" || key == "sphere")
      for (float c : s.objects.back().coeffs)
        if (!std::isfinite(c)) throw vectors::InputError(file, no, "a coefficient overflows float");
  }
  if (s.objects.empty()) throw vectors::InputError(file, no, "no quadric or sphere in the scene");
  return s;
}

Scene read_scene(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw vectors::InputError(path, 0, "cannot open the scene file");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_scene(text.str(), path);
}

}  // namespace quadcheck::render
