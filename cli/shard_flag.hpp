// quadcheck cli: the --shard K/N flag of gen, eval and judge, parsed once
// (the shard itself: vectors/shard.hpp). A bad value is a CLI11 validation
// error, so the command exits 2 before it opens a file.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "quadcheck/vectors/shard.hpp"

namespace quadcheck::cli {

inline CLI::Option* add_shard_flag(CLI::App* cmd, vectors::Shard* dst, const std::string& help) {
  return cmd->add_option_function<std::string>(
      "--shard",
      [dst](const std::string& text) {
        const auto s = vectors::parse_shard(text);
        if (!s) throw CLI::ValidationError("--shard", "bad \"" + text + "\" (K/N with 1 <= K <= N)");
        *dst = *s;
      },
      help)->type_name("K/N");
}

}  // namespace quadcheck::cli
