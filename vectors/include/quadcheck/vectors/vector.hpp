// quadcheck vectors: the in-memory form of one test vector and one result.
// The file format (JSON Lines) is documented in docs/vector-format.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::vectors {

using Coeffs = std::array<float, core::layout::kCoeffsPerQuad>;

// One kernel call: the buffer's ray and quadrics, num_quads, and the output
// words before the call. Floats hold exact bit patterns (NaN payloads too).
struct Vector {
  std::string id;
  std::int32_t num_quads = 0;
  core::Ray ray{};
  std::vector<Coeffs> quads;   // quads.size() == num_quads, or empty when num_quads < 0
  core::Words8 out_init{};     // default: all +0

  // A view for the core; valid while *this lives and is not modified.
  core::KernelInput input() const {
    core::KernelInput in;
    in.out_init = out_init;
    in.ray = ray;
    in.num_quads = num_quads;
    in.coeffs = std::span<const float>(quads.empty() ? nullptr : quads.front().data(),
                                       quads.size() * core::layout::kCoeffsPerQuad);
    return in;
  }
};

// What a backend left in the output region for one vector.
struct Result {
  std::string id;
  core::Words8 words{};                 // the 8 output words, exact bits
  core::Status status = core::Status::kOk;
  std::string backend;                  // core, oracle, csim-host, vitis-csim, board
  std::string profile;                  // core profile name or spec; empty when not applicable
  // A second word set, written only by `eval --backend oracle`: reference (b),
  // the geometric truth (key "geometric"; `words` is then reference (a)).
  std::optional<core::Words8> geometric;
};

// The core model's result for a vector: its output words and status, backend
// "core", and a profile name (empty when the caller names none).
inline Result core_result(std::string id, const core::Output& out, std::string profile = {}) {
  Result r;
  r.id = std::move(id);
  r.words = out.words;
  r.status = out.status;
  r.backend = "core";
  r.profile = std::move(profile);
  return r;
}

// The provenance header: the first line of a file, `{"quadcheck": {...}}`.
struct Provenance {
  std::string kind;        // "vectors" or "results"
  std::string generator;   // what made the file (command line or generator name)
  std::uint64_t seed = 0;
  std::string tool_version;
  std::string date;        // ISO 8601, UTC
  std::string params;      // free-form JSON object text with generator parameters ("{}" if none)
};

}  // namespace quadcheck::vectors
