#include "quadcheck/render/render.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "quadcheck/core/batch.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/reports/plot.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::render {
namespace {

namespace fs = std::filesystem;
using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 scale(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 unit(const V3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 && std::isfinite(n) ? scale(a, 1 / n) : V3{0, 0, 0};
}

// Phong (the paper's shading model): ambient + per light diffuse and
// specular, white lights, the object's colour for ambient and diffuse.
constexpr double kAmbient = 0.12, kDiffuse = 0.75, kSpecular = 0.35, kShininess = 32;
constexpr std::array<std::uint8_t, 3> kBackground{24, 28, 40};

std::array<std::uint8_t, 3> shade(const Combined& hit, const core::Ray& ray, const Scene& scene) {
  if (hit.index < 0) return kBackground;
  const auto& w = hit.words;
  const V3 p{w[1], w[2], w[3]};
  const V3 d = unit({ray.direction[0], ray.direction[1], ray.direction[2]});
  V3 n = unit({w[4], w[5], w[6]});  // NaN or zero normal: unit gives 0, ambient only
  for (double x : n)
    if (!std::isfinite(x)) n = {0, 0, 0};
  if (dot(n, d) > 0) n = scale(n, -1);  // lit from the side the eye sees (the gradient's sign is the scene's)
  const V3 view = scale(d, -1);
  const auto& c = scene.objects[static_cast<std::size_t>(hit.index)].colour;
  std::vector<V3> lights = scene.lights;
  if (lights.empty()) lights.push_back(add(scene.camera.eye, {0, 4, 2}));
  V3 rgb = scale(c, kAmbient);
  for (const auto& l : lights) {
    const V3 ldir = unit(sub(l, p));
    const double nl = dot(n, ldir);
    if (nl <= 0) continue;
    const V3 refl = sub(scale(n, 2 * nl), ldir);
    const double spec = std::pow(std::max(0.0, dot(refl, view)), kShininess);
    rgb = add(rgb, add(scale(c, kDiffuse * nl), V3{kSpecular * spec, kSpecular * spec, kSpecular * spec}));
  }
  std::array<std::uint8_t, 3> out{};
  for (std::size_t k = 0; k < 3; ++k)
    out[k] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(rgb[k], 0.0, 1.0)));
  return out;
}

double hit_error_bits(const Combined& k, const Combined& t) {
  if (k.index < 0 && t.index < 0) return NAN;
  if (k.index != t.index) return kDifferentHit;
  return oracle::word_metric(k.words[core::layout::kOutT], t.words[core::layout::kOutT]).bits;
}

}  // namespace

Combined combine_batches(std::span<const core::Words8> batches) {
  if (batches.empty()) throw std::invalid_argument("combine_batches: no batch");
  Combined c;
  c.words = batches[0];
  for (std::size_t b = 0; b < batches.size(); ++b) {
    const core::Words8& w = batches[b];
    if (core::bits(w[core::layout::kOutT]) == core::bits(-1.0F)) continue;  // a miss
    if (c.batch < 0 || w[core::layout::kOutT] < c.words[core::layout::kOutT]) {
      c.words = w;
      c.batch = static_cast<std::int32_t>(b);
    }
  }
  if (c.batch >= 0) {
    const auto local = static_cast<std::int32_t>(c.words[core::layout::kOutIndex]);
    c.index = c.batch * kBatchSize + local;
    c.words[core::layout::kOutIndex] = static_cast<float>(c.index);
  }
  return c;
}

core::Ray pixel_ray(const Camera& cam, int width, int height, int row, int col) {
  const V3 fwd = unit(sub(cam.look_at, cam.eye));
  V3 right = unit(cross(fwd, {0, 1, 0}));
  if (dot(right, right) == 0) right = {1, 0, 0};  // looking straight up or down
  const V3 up = cross(right, fwd);
  const double half = std::tan(cam.fov_degrees * M_PI / 360);
  const double u = (2 * (col + 0.5) / width - 1) * half * width / height;
  const double v = (1 - 2 * (row + 0.5) / height) * half;
  const V3 d = unit(add(fwd, add(scale(right, u), scale(up, v))));
  core::Ray r;
  for (std::size_t k = 0; k < 3; ++k) {
    r.origin[k] = static_cast<float>(cam.eye[k]);
    r.direction[k] = static_cast<float>(d[k]);
  }
  return r;
}

Image render(const Scene& scene, const Options& opt) {
  if (scene.objects.empty()) throw std::invalid_argument("render: the scene has no quadric");
  if (opt.width < 1 || opt.height < 1) throw std::invalid_argument("render: the size must be at least 1x1");
  Image img;
  img.width = opt.width;
  img.height = opt.height;
  img.profile = core::to_spec(opt.profile);
  img.quadrics = static_cast<std::int32_t>(scene.objects.size());
  img.batches = (img.quadrics + kBatchSize - 1) / kBatchSize;
  const std::size_t n_pix = static_cast<std::size_t>(opt.width) * static_cast<std::size_t>(opt.height);

  std::vector<core::Ray> rays(n_pix);
  for (int r = 0; r < opt.height; ++r)
    for (int c = 0; c < opt.width; ++c)
      rays[static_cast<std::size_t>(r) * static_cast<std::size_t>(opt.width) + static_cast<std::size_t>(c)] =
          pixel_ray(scene.camera, opt.width, opt.height, r, c);

  std::vector<float> coeffs;
  for (const auto& o : scene.objects) coeffs.insert(coeffs.end(), o.coeffs.begin(), o.coeffs.end());

  // Per batch: the kernel on every ray (batch core), the truth per ray.
  const auto nb = static_cast<std::size_t>(img.batches);
  std::vector<core::Words8> kernel_words(n_pix * nb), truth_words(n_pix * nb);
  std::vector<core::Output> out(n_pix);
  oracle::Options oopt;
  oopt.profile = opt.profile;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t first = b * kBatchSize;
    const std::size_t count = std::min<std::size_t>(kBatchSize, scene.objects.size() - first);
    const std::span<const float> batch(coeffs.data() + first * core::layout::kCoeffsPerQuad,
                                       count * core::layout::kCoeffsPerQuad);
    core::evaluate_rays(core::Words8{}, static_cast<std::int32_t>(count), batch, rays, opt.profile, out);
    vectors::Vector v;
    v.num_quads = static_cast<std::int32_t>(count);
    for (std::size_t q = 0; q < count; ++q) v.quads.push_back(scene.objects[first + q].coeffs);
    for (std::size_t p = 0; p < n_pix; ++p) {
      if (out[p].status != core::Status::kOk) throw std::logic_error("render: the kernel refused a batch");
      kernel_words[p * nb + b] = out[p].words;
      v.ray = rays[p];
      truth_words[p * nb + b] = oracle::reference(v, oracle::Which::kGeometric, oopt).words;
    }
  }

  img.pixels.resize(n_pix);
  for (std::size_t p = 0; p < n_pix; ++p) {
    Pixel& px = img.pixels[p];
    px.kernel = combine_batches(std::span<const core::Words8>(kernel_words.data() + p * nb, nb));
    px.truth = combine_batches(std::span<const core::Words8>(truth_words.data() + p * nb, nb));
    px.kernel_rgb = shade(px.kernel, rays[p], scene);
    px.truth_rgb = shade(px.truth, rays[p], scene);
    px.error_bits = hit_error_bits(px.kernel, px.truth);
    if (std::isnan(px.error_bits)) ++img.both_miss;
    else if (px.error_bits == kDifferentHit) ++img.different_hit;
    else {
      ++img.same_hit;
      img.max_bits = std::max(img.max_bits, px.error_bits);
    }
  }
  return img;
}

std::string image_json(const Image& img, const std::string& scene_name) {
  nlohmann::json j;
  j["scene"] = scene_name;
  j["width"] = img.width;
  j["height"] = img.height;
  j["profile"] = img.profile;
  j["quadrics"] = img.quadrics;
  j["batches"] = img.batches;
  j["batch_size"] = kBatchSize;
  j["pixels_both_miss"] = img.both_miss;
  j["pixels_same_hit"] = img.same_hit;
  j["pixels_different_hit"] = img.different_hit;
  j["max_bits_same_hit"] = img.max_bits;
  j["different_hit_value"] = kDifferentHit;
  auto rgb = nlohmann::json::array(), trgb = nlohmann::json::array(), err = nlohmann::json::array(),
       kidx = nlohmann::json::array(), tidx = nlohmann::json::array();
  for (const auto& p : img.pixels) {
    for (auto x : p.kernel_rgb) rgb.push_back(x);
    for (auto x : p.truth_rgb) trgb.push_back(x);
    err.push_back(std::isnan(p.error_bits) ? nlohmann::json(nullptr) : nlohmann::json(p.error_bits));
    kidx.push_back(p.kernel.index);
    tidx.push_back(p.truth.index);
  }
  j["kernel_rgb"] = std::move(rgb);
  j["truth_rgb"] = std::move(trgb);
  j["error_bits"] = std::move(err);
  j["kernel_index"] = std::move(kidx);
  j["truth_index"] = std::move(tidx);
  return j.dump();
}

std::vector<std::string> write_render(const Image& img, const std::string& scene_name,
                                      const std::string& out_dir) {
  std::error_code ec;
  const bool existed = fs::exists(out_dir);
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output folder: " + ec.message());
  const std::string data = (fs::path(out_dir) / "render.json").string();
  {
    vectors::AtomicWriter w(data);
    w.write_line(image_json(img, scene_name));
    w.commit();
  }
  std::vector<std::string> written{data};
  try {
    for (const auto& f : reports::run_plot("render", data, out_dir))
      written.push_back((fs::path(out_dir) / f).string());
  } catch (...) {  // no half-written output: take back what was written
    for (const char* f : {"render.json", "render-kernel.png", "render-truth.png", "render-error.png", "render.png"})
      fs::remove(fs::path(out_dir) / f, ec);
    if (!existed) fs::remove(out_dir, ec);
    throw;
  }
  return written;
}

}  // namespace quadcheck::render
