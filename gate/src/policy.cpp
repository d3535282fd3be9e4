// Policy files (policy.hpp), read with toml++.
#include "quadcheck/gate/policy.hpp"

#include <toml++/toml.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string_view>

#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::gate {
namespace {

std::size_t line_of(const toml::node& n) { return n.source().begin.line; }

[[noreturn]] void bad(const std::string& path, std::size_t line, const std::string& what) {
  throw vectors::InputError(path, line, what);
}

bool known_class(const std::string& name) {
  for (std::size_t k = 0; k < oracle::kClassCount; ++k)
    if (name == oracle::class_name(static_cast<oracle::Class>(k))) return true;
  return false;
}

std::string read_string(const std::string& path, const toml::node& n, const std::string& key) {
  const auto* s = n.as_string();
  if (!s) bad(path, line_of(n), "\"" + key + "\" must be a string");
  return s->get();
}

}  // namespace

Policy read_policy(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe) bad(path, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    bad(path, e.source().begin.line, "malformed TOML: " + std::string(e.description()));
  }
  Policy p;
  p.source = path;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    const auto* t = node.as_table();
    if (k != "gate" && k != "classes" && k != "limits")
      bad(path, line_of(node), "unknown key \"" + k + "\" (expected [gate], [classes], [limits])");
    if (!t) bad(path, line_of(node), "\"" + k + "\" must be a table");
    for (const auto& [sub, val] : *t) {
      const std::string s(sub.str());
      const std::string full = k + "." + s;
      if (full == "gate.compare") {
        const std::string v = read_string(path, val, full);
        if (v == "bitwise") p.compare = Policy::Compare::kBitwise;
        else if (v == "classes") p.compare = Policy::Compare::kClasses;
        else bad(path, line_of(val), "gate.compare must be \"bitwise\" or \"classes\", got \"" + v + "\"");
      } else if (full == "gate.nan") {
        const std::string v = read_string(path, val, full);
        if (v == "bits") p.any_nan = false;
        else if (v == "any") p.any_nan = true;
        else bad(path, line_of(val), "gate.nan must be \"bits\" or \"any\", got \"" + v + "\"");
      } else if (full == "classes.allow") {
        const auto* arr = val.as_array();
        if (!arr) bad(path, line_of(val), "classes.allow must be an array of class names");
        for (const auto& e : *arr) {
          const std::string name = read_string(path, e, full);
          if (!known_class(name)) bad(path, line_of(e), "unknown class \"" + name + "\" in classes.allow");
          p.allow.insert(name);
        }
      } else if (full == "limits.max_ulps_t" || full == "limits.max_ulps_point" || full == "limits.max_ulps_normal") {
        const auto* i = val.as_integer();
        if (!i || i->get() < 0) bad(path, line_of(val), full + " must be a non-negative integer");
        const auto v = static_cast<std::uint64_t>(i->get());
        (s == "max_ulps_t" ? p.max_ulps_t : s == "max_ulps_point" ? p.max_ulps_point : p.max_ulps_normal) = v;
      } else {
        bad(path, line_of(val), "unknown key \"" + full + "\"");
      }
    }
  }
  if (p.compare == Policy::Compare::kBitwise &&
      (!p.allow.empty() || p.max_ulps_t || p.max_ulps_point || p.max_ulps_normal))
    bad(path, 0, "[classes] and [limits] need gate.compare = \"classes\"");
  if (p.compare == Policy::Compare::kClasses && p.allow.empty())
    bad(path, 0, "gate.compare = \"classes\" needs a non-empty classes.allow");
  return p;
}

}  // namespace quadcheck::gate
