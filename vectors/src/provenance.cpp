// quadcheck vectors: the provenance header and InputError.
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/vectors/io.hpp"

#ifndef QUADCHECK_VERSION
#define QUADCHECK_VERSION "unknown"
#endif

namespace quadcheck::vectors {

InputError::InputError(std::string file, std::size_t line, const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
      file_(std::move(file)),
      line_(line),
      message_(message) {}

std::string iso8601_now_utc() {
  std::time_t t = std::time(nullptr);
  if (const char* sde = std::getenv("SOURCE_DATE_EPOCH"); sde && *sde) {
    long long v = 0;
    const char* end = sde + std::char_traits<char>::length(sde);
    const auto r = std::from_chars(sde, end, v);
    if (r.ec == std::errc{} && r.ptr == end && v >= 0) t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Provenance make_provenance(std::string kind, std::string generator, std::uint64_t seed,
                           std::string params_json) {
  Provenance p;
  p.kind = std::move(kind);
  p.generator = std::move(generator);
  p.seed = seed;
  p.tool_version = QUADCHECK_VERSION;
  p.date = iso8601_now_utc();
  p.params = params_json.empty() ? "{}" : std::move(params_json);
  return p;
}

std::string format_provenance_line(const Provenance& p) {
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  if (!p.params.empty()) {
    params = nlohmann::ordered_json::parse(p.params, nullptr, false);
    if (!params.is_object())
      throw std::invalid_argument("provenance params is not a JSON object: " + p.params);
  }
  // ordered_json keeps the documented key order.
  nlohmann::ordered_json inner;
  inner["kind"] = p.kind;
  inner["generator"] = p.generator;
  inner["seed"] = p.seed;
  inner["tool_version"] = p.tool_version;
  inner["date"] = p.date;
  inner["params"] = params;
  nlohmann::ordered_json outer;
  outer["quadcheck"] = std::move(inner);
  return outer.dump();
}

}  // namespace quadcheck::vectors
