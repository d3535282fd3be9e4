// quadcheck vectors: shards of a vector set, for campaigns split over many
// machines (docs/oracle.md, the Slurm recipe).
//
// Shard K of N (1 <= K <= N) holds the vectors whose 0-based position p in
// the whole set has p % N == K - 1, in their order; the N shards partition
// the set. `gen --shard` and `eval --shard` write a shard's vectors or
// results and record "shard": "K/N" in the file's provenance params, so that
// `judge` knows each vector's position in the whole set (and `merge` of the
// shards' summaries equals the summary of one unsharded run).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors {

struct Shard {
  std::uint64_t k = 1, n = 1;

  bool whole() const { return n == 1; }
  // Whether the vector at position `pos` of the whole set is in this shard.
  bool holds(std::uint64_t pos) const { return pos % n == k - 1; }
  // The position in the whole set of this shard's vector number `local` (0-based).
  std::uint64_t position(std::uint64_t local) const { return local * n + (k - 1); }
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
  friend bool operator==(const Shard&, const Shard&) = default;
};

// "K/N" with 1 <= K <= N (decimal, nothing else); nullopt otherwise.
std::optional<Shard> parse_shard(std::string_view s);

// The shard a file holds, from its provenance params ("shard": "K/N"); the
// whole set when there is no header or no such key. Throws
// std::invalid_argument when the key is there but is not a valid "K/N".
Shard shard_of(const std::optional<Provenance>& p);

// params_json (a JSON object's text) with "shard": s.text() added (replaced);
// unchanged when s is the whole set.
std::string with_shard(const std::string& params_json, const Shard& s);

}  // namespace quadcheck::vectors
