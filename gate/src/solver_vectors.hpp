// The gate set's solver vectors as compiled in (gate/CMakeLists.txt embeds
// each gate/solver-vectors/*.jsonl file, a `quadcheck solve` output).
#pragma once

#include <string_view>
#include <vector>

namespace quadcheck::gate::detail {

struct SolverFile {
  std::string_view name;  // file name, e.g. "t1-at-eps-plane-pair.jsonl"
  std::string_view text;  // its bytes
};
const std::vector<SolverFile>& solver_files();

}  // namespace quadcheck::gate::detail
