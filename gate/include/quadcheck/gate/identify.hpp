// quadcheck gate: which platform profiles a result file matches bit for bit.
//
// Every candidate (candidates.hpp) is run on every vector; a candidate
// matches when every status and word equals the results'. The answer also
// says, per option, how many vectors separate the nearest candidate from the
// candidate with that option changed, which of the two the results agree
// with there, and the first differing words: how strongly the data settle
// each option (docs/hardware.md, "How to read identify").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::gate {

struct SeparatingVector {
  std::string id;
  std::size_t word = 0;  // first word (0-7) where nearest and alternative differ; 8 = status
  std::string nearest, alternative, result;  // that word (or status) under each
};

struct OptionEvidence {
  std::string option;       // read, sub, nan, eps
  std::string nearest_value, alternative_value;  // e.g. sub=ieee, sub=ftz
  std::string alternative;  // the alternative candidate's name
  std::size_t separating = 0;                    // vectors where the two differ
  std::size_t agree_nearest = 0, agree_alternative = 0, agree_neither = 0;
  std::vector<SeparatingVector> examples;        // up to 5
};

struct Identification {
  std::vector<std::string> matches;
  std::size_t vectors = 0;
  std::vector<std::pair<std::string, std::size_t>> mismatches;  // per candidate: vectors that differ
  std::string nearest;
  std::size_t nearest_mismatches = 0;
  std::vector<std::string> nearest_first_mismatch_ids;  // up to 10
  std::vector<OptionEvidence> options;
};

// Throws vectors::InputError when a file cannot be read, std::runtime_error
// when the results are not those of the vector file (missing or extra ids).
Identification identify(const std::string& vectors, const std::string& results);
std::string to_json(const Identification& id);

}  // namespace quadcheck::gate
