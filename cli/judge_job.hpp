// quadcheck cli: the judging job, shared by `judge` and `campaign`.
#pragma once

#include <cstddef>
#include <string>

namespace quadcheck::cli {

struct JudgeArgs {
  std::string in;          // vector file
  std::string results;     // result file of any backend
  std::string out;         // judgement file; OUT.summary.json beside it
  std::string profile;     // empty: the results' own profile
  std::string bound_method = "enclosure";  // oracle::BoundMethod by name
  unsigned threads = 0;    // 0: one per hardware thread
  std::size_t batch = 4096;
  bool fail_on_unexplained = false;
  bool print_table = true;  // the per-class table on stdout
};

// Judges every result against the oracle; returns the exit status. Bad input
// throws (InputError "FILE:LINE: what") with no output file left.
int run_judge(const JudgeArgs& a);

}  // namespace quadcheck::cli
