#include "quadcheck/reports/picture.hpp"

#include <algorithm>
#include <charconv>

#include <nlohmann/json.hpp>

namespace quadcheck::reports {

std::optional<PixelId> parse_pixel_id(std::string_view id) {
  const auto slash = id.rfind('/');
  if (slash == std::string_view::npos || slash == 0) return std::nullopt;
  const std::string_view cell = id.substr(slash + 1);  // rRRcCC
  const auto c = cell.find('c');
  if (cell.size() < 4 || cell[0] != 'r' || c == std::string_view::npos || c < 2 || c + 1 >= cell.size())
    return std::nullopt;
  PixelId p;
  p.scene = std::string(id.substr(0, slash));
  auto num = [](std::string_view s, int& out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && out >= 0;
  };
  if (!num(cell.substr(1, c - 1), p.row) || !num(cell.substr(c + 1), p.col)) return std::nullopt;
  return p;
}

void ImagePicture::add(const PixelId& id, std::string cls, double t_bits) {
  scenes_[id.scene].push_back(Pixel{id.row, id.col, std::move(cls), t_bits});
}

std::vector<std::string> ImagePicture::scenes() const {
  std::vector<std::string> s;
  for (const auto& [name, px] : scenes_) s.push_back(name);
  return s;
}

std::string ImagePicture::json(const std::string& prefix, const std::string& suffix,
                               const std::string& title_prefix, const std::string& title_suffix) const {
  nlohmann::ordered_json doc, scenes = nlohmann::ordered_json::array();
  for (const auto& [name, px] : scenes_) {
    int rows = 0, cols = 0;
    nlohmann::ordered_json pixels = nlohmann::ordered_json::array();
    for (const auto& p : px) {
      rows = std::max(rows, p.row + 1);
      cols = std::max(cols, p.col + 1);
      pixels.push_back({p.row, p.col, p.cls, p.t_bits});
    }
    std::string file = name;
    std::replace(file.begin(), file.end(), '/', '_');
    scenes.push_back({{"name", name},
                      {"file", prefix + file + suffix},
                      {"title", title_prefix + name + title_suffix},
                      {"rows", rows},
                      {"cols", cols},
                      {"pixels", std::move(pixels)}});
  }
  doc["scenes"] = std::move(scenes);
  return doc.dump();
}

}  // namespace quadcheck::reports
