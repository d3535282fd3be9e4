// quadcheck reports: how tight a rigorous error bound is, per family and per
// output field: the distribution of bound / observed error (median, 99th
// percentile, maximum), how often the error was exactly 0, how often there
// was no finite bound, and how many bounds were violated (a bound bug).
//
// Plain numbers in: the caller measures (oracle::bound, oracle::check) and
// this only tallies, so reports/ needs no oracle.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace quadcheck::reports {

struct TightnessCell {
  std::vector<double> ratios;  // bound / observed, observed > 0 and bound finite
  std::uint64_t checked = 0;   // fields compared
  std::uint64_t exact = 0;     // observed error 0
  std::uint64_t unbounded = 0; // bound +inf
  std::uint64_t violated = 0;  // observed > bound (decided exactly by the caller)
};

class TightnessReport {
 public:
  // `fields` names the columns, in order.
  explicit TightnessReport(std::vector<std::string> fields);

  // One field of one vector of `family`: its bound, its observed error, and
  // whether the bound held (exact decision by the caller).
  void add(const std::string& family, std::size_t field, double bound, double observed, bool within);
  void add_vector(const std::string& family, bool at_risk);

  // Adds another tally of the same fields (e.g. one per worker thread).
  void merge(const TightnessReport& other);

  std::uint64_t violations() const;
  // The cell of a family and field; nullptr when the family has none.
  const TightnessCell* cell(const std::string& family, std::size_t field) const;
  const std::vector<std::string>& families() const { return order_; }
  // Vectors added for a family, and those with a decision at risk (0 when unknown).
  std::uint64_t vectors(const std::string& family) const;
  std::uint64_t at_risk(const std::string& family) const;
  // A fixed-width table: one row per family and field with samples.
  std::string table() const;
  // The same with per-family vector counts, as a JSON object's text.
  std::string json() const;

 private:
  struct Family {
    std::vector<TightnessCell> cells;
    std::uint64_t vectors = 0, at_risk = 0;
  };
  std::vector<std::string> fields_;
  std::vector<std::string> order_;  // families in first-seen order
  std::map<std::string, Family> families_;
  Family& family(const std::string& name);
};

// The q-quantile (0 <= q <= 1) of `v` by nearest rank; NaN when empty.
double quantile(std::vector<double> v, double q);

}  // namespace quadcheck::reports
