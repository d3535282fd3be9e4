// The ray caster of `quadcheck render` (render/render.hpp): the combine rule
// across batches of 50, checked by hand and against every quadric evaluated
// alone; the scene format's errors; the default scene's pictures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/render/render.hpp"
#include "quadcheck/render/scene.hpp"
#include "quadcheck/vectors/io.hpp"

namespace qr = quadcheck::render;
namespace core = quadcheck::core;
namespace fs = std::filesystem;

namespace {

core::Words8 hit(float t, float index) { return {t, 1, 2, 3, 0, 0, 1, index}; }
core::Words8 miss() { return {-1, 0, 0, 0, 0, 0, 0, 0}; }

// A scene of `n` spheres far behind and to the side (z = -40 - k), and one near sphere at
// index `near` (z = 0), seen by a camera at z = 5.
qr::Scene far_and_near(int n, int near) {
  qr::Scene s;
  for (int k = 0; k < n; ++k)
    s.objects.push_back({k == near ? qr::sphere(0, 0, 0, 1) : qr::sphere(14, 0, -40.0 - k, 4), {0.5, 0.5, 0.5}});
  s.camera.eye = {0, 0, 5};
  s.camera.look_at = {0, 0, 0};
  return s;
}

// The nearest hit over every quadric evaluated alone: the smallest t, the
// first of equal t; the kernel's rule over the whole scene at once.
std::int32_t nearest_alone(const qr::Scene& s, const core::Ray& ray, float* t_out) {
  std::int32_t best = -1;
  float t_best = 0;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    core::KernelInput in;
    in.ray = ray;
    in.num_quads = 1;
    in.coeffs = s.objects[k].coeffs;
    const core::Output o = core::evaluate(in, {});
    if (!o.hit()) continue;
    if (best < 0 || o.words[0] < t_best) {
      best = static_cast<std::int32_t>(k);
      t_best = o.words[0];
    }
  }
  *t_out = t_best;
  return best;
}

std::string scene_error(const std::string& text) {
  try {
    qr::parse_scene(text, "s.scene");
  } catch (const quadcheck::vectors::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> png_size(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  unsigned char b[24] = {};
  f.read(reinterpret_cast<char*>(b), 24);
  if (!f || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return {-1, -1};
  auto be = [&](int o) { return (b[o] << 24) | (b[o + 1] << 16) | (b[o + 2] << 8) | b[o + 3]; };
  return {be(16), be(20)};
}

}  // namespace

TEST(RenderCombine, NearestHitAcrossBatchesWithSceneIndex) {
  const core::Words8 b[] = {hit(5, 3), hit(2, 7), miss()};
  const qr::Combined c = qr::combine_batches(b);
  EXPECT_EQ(c.batch, 1);
  EXPECT_EQ(c.index, 57);
  EXPECT_EQ(c.words[0], 2.0F);
  EXPECT_EQ(c.words[7], 57.0F);
}

TEST(RenderCombine, TieGoesToTheEarlierBatchAndMissesNeverWin) {
  const core::Words8 tie[] = {miss(), hit(2, 4), hit(2, 0)};
  const qr::Combined c = qr::combine_batches(tie);
  EXPECT_EQ(c.batch, 1);
  EXPECT_EQ(c.index, 54);
  const core::Words8 none[] = {miss(), miss()};
  const qr::Combined m = qr::combine_batches(none);
  EXPECT_EQ(m.batch, -1);
  EXPECT_EQ(m.index, -1);
  EXPECT_EQ(m.words[0], -1.0F);
}

TEST(Render, NearestHitInTheSecondBatch) {
  const qr::Scene s = far_and_near(60, 52);
  qr::Options o;
  o.width = o.height = 9;
  const qr::Image img = qr::render(s, o);
  EXPECT_EQ(img.batches, 2);
  const qr::Pixel& centre = img.pixels[4 * 9 + 4];
  EXPECT_EQ(centre.kernel.index, 52);
  EXPECT_EQ(centre.kernel.batch, 1);
  EXPECT_EQ(centre.truth.index, 52);
  // Every pixel: the combined kernel hit is the nearest over the quadrics alone.
  int near_seen = 0, far_seen = 0;
  for (int r = 0; r < o.height; ++r)
    for (int c = 0; c < o.width; ++c) {
      const qr::Pixel& p = img.pixels[static_cast<std::size_t>(r * o.width + c)];
      float t = 0;
      const std::int32_t want = nearest_alone(s, qr::pixel_ray(s.camera, o.width, o.height, r, c), &t);
      ASSERT_EQ(p.kernel.index, want) << r << "," << c;
      if (want >= 0) {
        EXPECT_EQ(core::bits(p.kernel.words[0]), core::bits(t));
      }
      near_seen += want == 52;
      far_seen += want >= 0 && want != 52;
    }
  EXPECT_GT(near_seen, 0);
  EXPECT_GT(far_seen, 0);  // the far spheres (batch 0) show around the near one
}

TEST(Render, TieAcrossBatchesGoesToTheEarlierBatch) {
  qr::Scene s = far_and_near(70, 10);
  s.objects[62] = s.objects[10];  // the same sphere again, in the second batch
  qr::Options o;
  o.width = o.height = 5;
  const qr::Image img = qr::render(s, o);
  const qr::Pixel& centre = img.pixels[2 * 5 + 2];
  EXPECT_EQ(centre.kernel.index, 10);
  EXPECT_EQ(centre.truth.index, 10);
  s.objects[10] = qr::Object{qr::sphere(0, 0, -200, 1), {}};  // now only the copy is near
  const qr::Image img2 = qr::render(s, o);
  EXPECT_EQ(img2.pixels[2 * 5 + 2].kernel.index, 62);
}

TEST(Render, DefaultSceneKernelAgreesWithTruthButSkipsTheFloor) {
  qr::Options o;
  o.width = 48;
  o.height = 32;
  const qr::Scene s = qr::default_scene();
  const qr::Image img = qr::render(s, o);
  EXPECT_EQ(img.same_hit + img.different_hit + img.both_miss, 48 * 32);
  EXPECT_GT(img.same_hit, 200);
  // Where both hit the same quadric, t is close: median within 2^4 ulps, all
  // within 2^12 (grazing rays at the silhouettes are the worst).
  std::vector<double> bits;
  for (const auto& p : img.pixels)
    if (!std::isnan(p.error_bits) && p.error_bits != qr::kDifferentHit) bits.push_back(p.error_bits);
  ASSERT_EQ(bits.size(), static_cast<std::size_t>(img.same_hit));
  std::sort(bits.begin(), bits.end());
  EXPECT_LE(bits[bits.size() / 2], 4.0);
  EXPECT_LE(img.max_bits, 12.0);
  EXPECT_EQ(img.max_bits, bits.back());
  // The floor (index 5, a plane: A == 0) is in the truth only.
  int floor_truth = 0, floor_kernel = 0;
  for (const auto& p : img.pixels) {
    floor_truth += p.truth.index == 5;
    floor_kernel += p.kernel.index == 5;
    if (p.truth.index == 5) {
      EXPECT_EQ(p.error_bits, qr::kDifferentHit);
    }
  }
  EXPECT_EQ(floor_kernel, 0);
  EXPECT_GT(floor_truth, 100);
  EXPECT_EQ(img.different_hit, floor_truth);  // nothing else differs
  // Shading: lit pixels of the same quadric are not all one colour, and the
  // two pictures are the same where the hits agree to within 2 bits.
  std::size_t same_rgb = 0, agreeing = 0;
  for (const auto& p : img.pixels)
    if (!std::isnan(p.error_bits) && p.error_bits <= 2) {
      ++agreeing;
      same_rgb += p.kernel_rgb == p.truth_rgb;
    }
  EXPECT_GT(same_rgb, agreeing * 9 / 10);
  EXPECT_NE(img.pixels[16 * 48 + 24].kernel_rgb, img.pixels[12 * 48 + 20].kernel_rgb);
}

TEST(RenderScene, FormatAndEveryErrorNamesTheLine) {
  const qr::Scene s = qr::parse_scene(
      "# a scene\ncamera 0 0 5 0 0 0 40\nlight 1 2 3\n\nsphere 0 0 0 1 1 0 0  # red\n"
      "quadric 1 0 0 0 1 0 0 1 0 -4\n",
      "s.scene");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.camera.fov_degrees, 40);
  EXPECT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.objects[0].colour[0], 1.0);
  EXPECT_EQ(s.objects[1].coeffs[9], -4.0F);
  EXPECT_EQ(s.objects[0].coeffs[9], -1.0F);
  EXPECT_EQ(scene_error("sphere 0 0 0 1\nsphere 0 0 x 1\n"), "s.scene:2: 'x' is not a finite number");
  EXPECT_EQ(scene_error("\n\nquadric 1 2 3\n"), "s.scene:3: quadric takes 10 or 13 numbers, not 3");
  EXPECT_EQ(scene_error("cube 1\n"), "s.scene:1: 'cube': not camera, light, quadric or sphere");
  EXPECT_EQ(scene_error("sphere 0 0 0 1 2 0 0\n"), "s.scene:1: colour components must be in [0, 1]");
  EXPECT_EQ(scene_error("sphere 0 0 0 -1\n"), "s.scene:1: the radius must be positive");
  EXPECT_EQ(scene_error("sphere 0 0 0 1e30\n"), "s.scene:1: a coefficient overflows float");
  EXPECT_EQ(scene_error("camera 0 0 0 0 0 0 40\nsphere 0 0 0 1\n"), "s.scene:1: the camera looks at its own eye");
  EXPECT_EQ(scene_error("# nothing\n"), "s.scene:1: no quadric or sphere in the scene");
  EXPECT_EQ(scene_error("sphere 0 0 0 1 inf 0 0\n"), "s.scene:1: 'inf' is not a finite number");
}

TEST(RenderScene, UnreadableFileIsLineZero) {
  try {
    qr::read_scene("no-such-dir/x.scene");
    FAIL() << "no error";
  } catch (const quadcheck::vectors::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "no-such-dir/x.scene:0: cannot open the scene file");
  }
}

TEST(Render, WritesThePicturesOnePixelPerRay) {
  const fs::path dir = fs::temp_directory_path() / ("qc-render-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  qr::Options o;
  o.width = 20;
  o.height = 12;
  const qr::Image img = qr::render(qr::default_scene(), o);
  const auto files = qr::write_render(img, "default", dir.string());
  EXPECT_EQ(files.size(), 5u);
  EXPECT_EQ(png_size(dir / "render-kernel.png"), std::make_pair(20, 12));
  EXPECT_EQ(png_size(dir / "render-truth.png"), std::make_pair(20, 12));
  EXPECT_GT(png_size(dir / "render-error.png").first, 100);
  EXPECT_GT(png_size(dir / "render.png").first, 100);
  fs::remove_all(dir);
}

TEST(Render, MissingPlottingLibraryLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("qc-render-noplot-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  qr::Options o;
  o.width = o.height = 4;
  const qr::Image img = qr::render(qr::default_scene(), o);
  ::setenv("QUADCHECK_PYTHON", "/nonexistent/python3", 1);
  EXPECT_ANY_THROW(qr::write_render(img, "default", dir.string()));
  ::unsetenv("QUADCHECK_PYTHON");
  EXPECT_FALSE(fs::exists(dir));
}
