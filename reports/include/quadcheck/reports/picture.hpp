// quadcheck reports: pictures of a camera image, one cell per ray.
//
// A vector whose id is "SCENE/rRRcCC" is the ray through pixel (row RR,
// column CC) of image SCENE (the default set's camera scenes are named so).
// The picture shows, side by side, each pixel's divergence class and the
// error bits of its t against the exact-arithmetic kernel. This class only
// gathers the pixels and writes them as JSON; reports/plot/picture.py draws
// them with matplotlib (plot.hpp), one SVG per scene.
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
  // The pixels of every scene as the JSON text picture.py reads:
  // {"scenes": [{"name", "file", "title", "rows", "cols",
  //              "pixels": [[row, col, class, t_bits], ...]}]}
  // where file is "<prefix><scene with / as _><suffix>" and the title is
  // `title_prefix` + scene + `title_suffix`.
  std::string json(const std::string& prefix, const std::string& suffix, const std::string& title_prefix,
                   const std::string& title_suffix) const;

 private:
  std::map<std::string, std::vector<Pixel>> scenes_;
};

}  // namespace quadcheck::reports
