#include "quadcheck/reports/picture.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <set>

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

namespace {

// Colours by class family: agreement greens, rounding blue, flips oranges,
// algorithm-vs-geometry purples, domain greys.
std::string class_colour(const std::string& cls) {
  if (cls == "agrees_exactly") return "#2e7d32";
  if (cls == "rounding_only") return "#64b5f6";
  if (cls.rfind("flip_", 0) == 0) return "#ef6c00";
  if (cls == "geom_linear_skipped") return "#6a1b9a";
  if (cls.rfind("geom_", 0) == 0) return "#ab47bc";
  if (cls == "unexplained") return "#d50000";
  return "#9e9e9e";
}

// Error bits 0..32 on a white-to-black ramp.
std::string bits_colour(double bits) {
  const double f = std::clamp(bits / 32.0, 0.0, 1.0);
  const int v = static_cast<int>(std::lround(255.0 * (1.0 - std::sqrt(f))));
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", v, v, v);
  return s;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '&') o += "&amp;";
    else o += ch;
  }
  return o;
}

}  // namespace

std::string ImagePicture::svg(const std::string& scene, const std::string& title) const {
  const auto it = scenes_.find(scene);
  if (it == scenes_.end()) return {};
  const auto& px = it->second;
  int rows = 0, cols = 0;
  for (const auto& p : px) {
    rows = std::max(rows, p.row + 1);
    cols = std::max(cols, p.col + 1);
  }
  constexpr int kCell = 16, kGap = 40, kTop = 50;
  const int panel_w = cols * kCell;
  std::set<std::string> classes;
  for (const auto& p : px) classes.insert(p.cls);
  const int legend_h = 20 * static_cast<int>(classes.size()) + 30;
  const int width = 2 * panel_w + 3 * kGap + 220;
  const int height = kTop + std::max(rows * kCell, legend_h) + kGap;
  std::string s;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" "
                "fill=\"white\"/>\n<text x=\"%d\" y=\"20\" font-size=\"15\">%s</text>\n",
                width, height, kGap, escape(title).c_str());
  s += buf;
  std::snprintf(buf, sizeof buf,
                "<text x=\"%d\" y=\"%d\">class per pixel (%d x %d rays)</text>\n"
                "<text x=\"%d\" y=\"%d\">error of t, bits vs exact-arithmetic kernel (white 0, black 32)</text>\n",
                kGap, kTop - 8, cols, rows, 2 * kGap + panel_w, kTop - 8);
  s += buf;
  for (const auto& p : px) {
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\"><title>r%02dc%02d %s</title></rect>\n"
                  "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\" stroke=\"#eee\">"
                  "<title>r%02dc%02d %.2f bits</title></rect>\n",
                  kGap + p.col * kCell, kTop + p.row * kCell, kCell, kCell, class_colour(p.cls).c_str(), p.row,
                  p.col, escape(p.cls).c_str(), 2 * kGap + panel_w + p.col * kCell, kTop + p.row * kCell, kCell,
                  kCell, bits_colour(p.t_bits).c_str(), p.row, p.col, p.t_bits);
    s += buf;
  }
  int y = kTop;
  const int lx = 3 * kGap + 2 * panel_w;
  for (const auto& c : classes) {
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%d\" y=\"%d\" width=\"12\" height=\"12\" fill=\"%s\"/>"
                  "<text x=\"%d\" y=\"%d\">%s</text>\n",
                  lx, y, class_colour(c).c_str(), lx + 18, y + 11, escape(c).c_str());
    s += buf;
    y += 20;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace quadcheck::reports
