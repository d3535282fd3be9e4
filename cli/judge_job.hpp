// quadcheck cli: the judging job's flags, table and exit status, shared by
// `judge` and `campaign` (the job itself: judge/, quadcheck::judge).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "quadcheck/judge/judge.hpp"
#include "quadcheck/vectors/shard.hpp"

namespace quadcheck::cli {

struct JudgeArgs {
  std::string in;          // vector file
  std::string results;     // result file of any backend
  std::string out;         // judgement file; OUT.summary.json beside it
  std::string profile;     // empty: the results' own profile
  std::string bound_method = "enclosure";  // oracle::BoundMethod by name
  vectors::Shard shard;    // --shard K/N; 1/1: all
  unsigned threads = 0;    // 0: one per hardware thread
  std::size_t batch = 4096;
  bool fail_on_unexplained = false;
  bool print_table = true;  // the per-class table on stdout
  judge::OnJudgement on_judgement;  // campaign: the pictures
};

// Runs the job with a progress display; bad input throws (InputError
// "FILE:LINE: what") with no output file left.
judge::Summary run_judge_job(const JudgeArgs& a);
// The per-class table on stdout.
void print_judge_table(const judge::Summary& s);
// Warnings on stderr for unexplained vectors and bound bugs; the exit status.
int judge_exit_status(const JudgeArgs& a, const judge::Summary& s);

}  // namespace quadcheck::cli
