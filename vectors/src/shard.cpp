// quadcheck vectors: shards of a vector set.
#include "quadcheck/vectors/shard.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace quadcheck::vectors {

std::optional<Shard> parse_shard(std::string_view s) {
  const auto slash = s.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  auto num = [](std::string_view t, std::uint64_t& v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc{} && r.ptr == t.data() + t.size();
  };
  Shard sh;
  if (!num(s.substr(0, slash), sh.k) || !num(s.substr(slash + 1), sh.n) || sh.k < 1 || sh.k > sh.n)
    return std::nullopt;
  return sh;
}

Shard shard_of(const std::optional<Provenance>& p) {
  if (!p) return {};
  const auto j = nlohmann::json::parse(p->params, nullptr, false);
  if (!j.is_object()) return {};
  const auto it = j.find("shard");
  if (it == j.end()) return {};
  const auto sh = it->is_string() ? parse_shard(it->get_ref<const std::string&>()) : std::nullopt;
  if (!sh) throw std::invalid_argument("the provenance's \"shard\" is not \"K/N\" with 1 <= K <= N: " + it->dump());
  return *sh;
}

std::string with_shard(const std::string& params_json, const Shard& s) {
  if (s.whole()) return params_json;
  auto j = nlohmann::ordered_json::parse(params_json);
  j["shard"] = s.text();
  return j.dump();
}

}  // namespace quadcheck::vectors
