// quadcheck reports: the tightness tally (tightness.hpp).
#include "quadcheck/reports/tightness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace quadcheck::reports {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  const std::size_t i = std::min(v.size() - 1, k == 0 ? 0 : k - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

TightnessReport::TightnessReport(std::vector<std::string> fields) : fields_(std::move(fields)) {}

TightnessReport::Family& TightnessReport::family(const std::string& name) {
  auto it = families_.find(name);
  if (it == families_.end()) {
    order_.push_back(name);
    it = families_.emplace(name, Family{std::vector<TightnessCell>(fields_.size()), 0, 0}).first;
  }
  return it->second;
}

void TightnessReport::add(const std::string& fam, std::size_t field, double bound, double observed, bool within) {
  TightnessCell& c = family(fam).cells.at(field);
  ++c.checked;
  if (!within) ++c.violated;
  if (!(bound < std::numeric_limits<double>::infinity())) {
    ++c.unbounded;
  } else if (observed == 0) {
    ++c.exact;
  } else if (observed > 0) {
    c.ratios.push_back(bound / observed);
  }
}

void TightnessReport::add_vector(const std::string& fam, bool at_risk) {
  Family& f = family(fam);
  ++f.vectors;
  if (at_risk) ++f.at_risk;
}

void TightnessReport::merge(const TightnessReport& other) {
  if (other.fields_ != fields_) throw std::invalid_argument("TightnessReport::merge: different fields");
  for (const std::string& name : other.order_) {
    const Family& from = other.families_.at(name);
    Family& to = family(name);
    to.vectors += from.vectors, to.at_risk += from.at_risk;
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      TightnessCell& c = to.cells[k];
      const TightnessCell& o = from.cells[k];
      c.ratios.insert(c.ratios.end(), o.ratios.begin(), o.ratios.end());
      c.checked += o.checked, c.exact += o.exact, c.unbounded += o.unbounded, c.violated += o.violated;
    }
  }
}

const TightnessCell* TightnessReport::cell(const std::string& fam, std::size_t field) const {
  const auto it = families_.find(fam);
  if (it == families_.end() || field >= fields_.size()) return nullptr;
  return &it->second.cells[field];
}

std::uint64_t TightnessReport::vectors(const std::string& fam) const {
  const auto it = families_.find(fam);
  return it == families_.end() ? 0 : it->second.vectors;
}

std::uint64_t TightnessReport::at_risk(const std::string& fam) const {
  const auto it = families_.find(fam);
  return it == families_.end() ? 0 : it->second.at_risk;
}

std::uint64_t TightnessReport::violations() const {
  std::uint64_t n = 0;
  for (const auto& [name, f] : families_)
    for (const TightnessCell& c : f.cells) n += c.violated;
  return n;
}

std::string TightnessReport::table() const {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-20s %-7s %9s %12s %12s %12s %8s %7s %9s\n", "family", "field", "n", "median",
                "p99", "max", "exact", "inf", "violated");
  s += buf;
  for (const std::string& name : order_) {
    const Family& f = families_.at(name);
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      const TightnessCell& c = f.cells[k];
      if (c.checked == 0) continue;
      std::snprintf(buf, sizeof buf, "%-20s %-7s %9zu %12.7g %12.4g %12.4g %8llu %7llu %9llu\n", name.c_str(),
                    fields_[k].c_str(), c.ratios.size(), quantile(c.ratios, 0.5), quantile(c.ratios, 0.99),
                    quantile(c.ratios, 1.0), static_cast<unsigned long long>(c.exact),
                    static_cast<unsigned long long>(c.unbounded), static_cast<unsigned long long>(c.violated));
      s += buf;
    }
  }
  return s;
}

std::string TightnessReport::json() const {
  using nlohmann::json;
  auto num = [](double x) -> json {
    if (std::isnan(x)) return nullptr;
    if (std::isinf(x)) return "inf";
    return x;
  };
  json o;
  o["fields"] = fields_;
  o["violations"] = violations();
  json fams = json::array();
  for (const std::string& name : order_) {
    const Family& f = families_.at(name);
    json jf;
    jf["family"] = name;
    jf["vectors"] = f.vectors;
    jf["at_risk"] = f.at_risk;
    json cells = json::object();
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      const TightnessCell& c = f.cells[k];
      if (c.checked == 0) continue;
      cells[fields_[k]] = {{"checked", c.checked},
                           {"samples", c.ratios.size()},
                           {"median", num(quantile(c.ratios, 0.5))},
                           {"p99", num(quantile(c.ratios, 0.99))},
                           {"max", num(quantile(c.ratios, 1.0))},
                           {"exact", c.exact},
                           {"unbounded", c.unbounded},
                           {"violated", c.violated}};
    }
    jf["fields"] = cells;
    fams.push_back(jf);
  }
  o["families"] = fams;
  return o.dump(1) + "\n";
}

}  // namespace quadcheck::reports
