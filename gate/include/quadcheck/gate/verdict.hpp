// quadcheck gate: the verdict on one result file against the gate's vectors.
//
// Fail-closed: the results must be exactly the vector file's, in its order
// (same ids, same count, no extras), and when the results header records
// the vector file's digest (params.input_digest) it must be this file's.
// A results file that cannot be read (a line cut in half, an unknown status,
// a duplicate id, an empty file) is an InputError: the gate cannot judge.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/gate/policy.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::gate {

struct GateRequest {
  std::string vectors;   // the vector file
  std::string results;   // the backend's results for it
  core::Profile profile; // the model the results must match
  Policy policy;
};

struct Failure {
  std::string id, purpose;
  std::string what;          // e.g. "word 4 differs", "status board_timeout, expected ok"
  core::Words8 expected{}, actual{};
  std::string expected_status, actual_status;
};

struct GroupCount {
  std::size_t total = 0, failed = 0;
};

struct Verdict {
  bool pass = false;
  std::string line;                        // the one-line verdict
  std::size_t vectors = 0, results = 0;
  std::size_t failures = 0;                // vectors that failed
  std::vector<Failure> first_failures;     // up to kMaxListed
  std::map<std::string, GroupCount> per_purpose;
  std::map<std::string, std::size_t> per_class;  // the oracle class of the differing vectors (classes mode)
  std::string structure_problem;           // missing/extra/reordered ids, digest: empty when none
  // Provenance, for the reports.
  std::string vectors_generator, results_generator, results_backend, results_date, results_tool_version;
  std::string vectors_digest, results_digest;  // results_digest empty when the header has none
  std::string profile_name, policy_source;
};

inline constexpr std::size_t kMaxListed = 200;

// Throws vectors::InputError when a file cannot be read.
Verdict run_gate(const GateRequest& req);

// JUnit XML: one testsuite, one testcase per purpose group; a failing group
// names its vector ids, expected and actual words and a reproducing command.
std::string junit_xml(const Verdict& v, const GateRequest& req);
// The Markdown summary for release notes.
std::string markdown_summary(const Verdict& v, const GateRequest& req);

}  // namespace quadcheck::gate
