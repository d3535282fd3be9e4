// quadcheck vectors (private): line parsers that report instead of throwing,
// so the readers can add the file, the line and the last-line rule.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "quadcheck/vectors/io.hpp"

namespace quadcheck::vectors::detail {

struct LineError {
  bool syntax = false;  // malformed JSON (as opposed to well-formed but wrong)
  std::string message;
};

std::optional<LineError> parse_vector(std::string_view text, Vector& out);
std::optional<LineError> parse_result(std::string_view text, Result& out);
std::optional<LineError> parse_header(std::string_view text, Provenance& out);

// True when the line is meant as a provenance header: an object whose first
// key is "quadcheck".
bool looks_like_header(std::string_view text);

// A JSON string literal for messages.
std::string json_quoted(std::string_view s);

}  // namespace quadcheck::vectors::detail
