// quadcheck reports: pictures of a camera image, one cell per ray.
//
// A vector whose id is "SCENE/rRRcCC" is the ray through pixel (row RR,
// column CC) of image SCENE (the default set's camera scenes are named so).
// The picture shows, side by side, each pixel's divergence class and the
// error bits of its t against the exact-arithmetic kernel, as SVG: a file any
// browser shows, with no dependency to build it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadcheck::reports {

struct PixelId {
  std::string scene;
  int row = 0, col = 0;
};
// "scene-a/r03c17" -> {scene-a, 3, 17}; nullopt for any other id.
std::optional<PixelId> parse_pixel_id(std::string_view id);

struct Pixel {
  int row = 0, col = 0;
  std::string cls;     // oracle class name
  double t_bits = 0;   // Herbie bits of t against reference (a); 0 on a miss
};

class ImagePicture {
 public:
  void add(const PixelId& id, std::string cls, double t_bits);
  // Scenes seen, in name order.
  std::vector<std::string> scenes() const;
  // The SVG document for one scene; `title` heads it.
  std::string svg(const std::string& scene, const std::string& title) const;

 private:
  std::map<std::string, std::vector<Pixel>> scenes_;
};

}  // namespace quadcheck::reports
