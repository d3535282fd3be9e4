// quadcheck render: the paper's ray caster on the kernel and on the truth.
//
// One ray per pixel from the eye through the screen; per ray the nearest
// hit; Phong shading (ambient, diffuse, specular; no shadows, reflection or
// refraction), as the paper's Python ray caster does. The kernel's hits come
// from the batch core (core/batch.hpp, bit for bit core::evaluate) under a
// profile; the truth is the oracle's geometric reference (b) of the same
// float rays and quadrics. Both shade with the same Phong model, in double,
// from their own output words (t, point, normal), so the pictures differ
// only where the hits differ.
//
// Batches: the kernel takes at most 50 quadrics (layout::kMaxQuads), so a
// scene with more is cut, as the paper's Python interface does, into batches
// of 50 in scene order (the last one shorter); each batch is one kernel call
// per ray, and the hits are combined by combine_batches (below).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/render/scene.hpp"

namespace quadcheck::render {

inline constexpr std::int32_t kBatchSize = core::layout::kMaxQuads;  // 50

// The combine rule: the nearest hit across the batches. A batch's words are
// a hit when word 0 is not -1 (the kernel's miss encoding, Output::hit);
// among the hits the one with the smallest t wins (float <); of equal t the
// earlier batch wins (strict <, as the kernel's own scan keeps the first of
// equal t). The winner's words are returned with word 7 set to the scene
// index, batch * 50 + the batch's index; no hit: the first batch's words
// (a miss). `batches` must not be empty.
struct Combined {
  core::Words8 words{};
  std::int32_t batch = -1;  // the winning batch, -1 on a miss
  std::int32_t index = -1;  // scene index of the quadric hit, -1 on a miss
};
Combined combine_batches(std::span<const core::Words8> batches);

struct Options {
  int width = 64, height = 64;
  core::Profile profile{};
};

// Per pixel, row-major from the top left.
struct Pixel {
  Combined kernel, truth;
  std::array<std::uint8_t, 3> kernel_rgb{}, truth_rgb{};
  // Error of the kernel's hit against the truth: the Herbie bits
  // (log2(1 + ulps)) of t when both hit the same quadric (as the campaign's
  // pictures; the point's words near 0 would show ulps of a tiny value); kDifferentHit when one misses or they hit different quadrics;
  // NaN when both miss.
  double error_bits = 0;
};
inline constexpr double kDifferentHit = 33;

struct Image {
  int width = 0, height = 0;
  std::string profile;
  std::int32_t quadrics = 0, batches = 0;
  std::vector<Pixel> pixels;
  // Tallies over the pixels.
  std::int64_t both_miss = 0, same_hit = 0, different_hit = 0;
  double max_bits = 0;  // of t, over the same-hit pixels
};

// The ray through pixel (row, col): float origin and direction (unit in double).
core::Ray pixel_ray(const Camera& cam, int width, int height, int row, int col);

// Renders the scene (needs at least one quadric).
Image render(const Scene& scene, const Options& opt);

// The image as the JSON text reports/plot/render.py reads.
std::string image_json(const Image& img, const std::string& scene_name);

// Renders, then writes into out_dir: render.json (the numbers), and through
// matplotlib render-kernel.png and render-truth.png (one pixel per ray),
// render-error.png (the heat map with its colour bar) and render.png (the
// three side by side). Nothing is written when rendering fails. Returns the
// paths written.
std::vector<std::string> write_render(const Image& img, const std::string& scene_name,
                                      const std::string& out_dir);

}  // namespace quadcheck::render
