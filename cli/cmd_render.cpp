// quadcheck render: the paper's ray caster on the kernel and on the truth,
// with the error map (render/render.hpp). Flags and printing only.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/render/render.hpp"
#include "quadcheck/render/scene.hpp"

namespace quadcheck::cli {
namespace {

struct RenderArgs {
  std::string scene = "default";
  std::string size = "64x64";
  std::string profile = "intended";
  std::string out_dir;
};

int run_render(const RenderArgs& a) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(a.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 4096 || h > 4096)
    throw std::runtime_error("quadcheck render: --size " + a.size + ": not WxH with 1 <= W, H <= 4096");
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck render: --profile " + a.profile + ": not a profile");
  const render::Scene scene = a.scene == "default" ? render::default_scene() : render::read_scene(a.scene);
  render::Options o;
  o.width = w;
  o.height = h;
  o.profile = *prof;
  const render::Image img = render::render(scene, o);
  const auto files = render::write_render(img, a.scene, a.out_dir);
  std::printf("render: %d x %d rays, %d quadrics in %d batch(es): %lld pixels same hit (max %.2f bits), "
              "%lld another quadric or a miss, %lld both miss\n",
              img.width, img.height, img.quadrics, img.batches, static_cast<long long>(img.same_hit), img.max_bits,
              static_cast<long long>(img.different_hit), static_cast<long long>(img.both_miss));
  for (const auto& f : files) std::printf("render: wrote %s\n", f.c_str());
  return kExitOk;
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render",
                                 "The paper's ray caster: Phong-shaded PNGs of the kernel's hits and of the truth "
                                 "(oracle reference (b)), and a per-pixel error map");
  cmd->add_option("--scene,-s", args->scene, "default, or a scene file (docs/reports.md, \"Render\")")
      ->capture_default_str();
  cmd->add_option("--size", args->size, "Image size WxH (one ray per pixel)")->capture_default_str();
  cmd->add_option("--profile,-p", args->profile, "Core profile (as for eval)")->capture_default_str();
  cmd->add_option("--out-dir,-o", args->out_dir, "Folder for render.json and the PNGs")->required();
  cmd->footer("Scenes of more than 50 quadrics run in batches of 50, nearest hit across the batches. Exit status 0; "
              "2 on bad flags, a bad scene file (FILE:LINE: what) or a missing plotting library.");
  cmd->callback([args] { run_job("render", [args] { return run_render(*args); }); });
}

}  // namespace quadcheck::cli
