// quadcheck reports: the report a designer reads (`quadcheck report`).
//
// Made from a vector file and the judgement files of `quadcheck judge` (one
// per profile or backend, in the same order of vectors), or from a campaign
// folder, which holds both. Written to a folder in three forms with the same
// content: index.html (a page with no script or style from elsewhere, its
// plots beside it as PNG), report.md and report.json; plot-data.json holds
// the numbers the plots are drawn from (reports/plot/report.py, plot.hpp).
// Contents and formulas: docs/reports.md.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace quadcheck::reports {

struct ReportInputs {
  std::string vectors;                  // the vector file
  std::vector<std::string> judgements;  // judgement files; the first is the primary one
  std::string profile_summary;          // optional: a campaign's summary.json
  std::string quadcheck = "quadcheck";  // the command named in the reproducing lines
  std::size_t worst = 10;               // worst vectors listed
  std::size_t invsqrt_samples = 2048;   // inputs of the inverse square root's binade plot
  // Optional: a folder written by `quadcheck variants --out-dir` (variants.json
  // and its plots): the report shows its table and Pareto plots.
  std::string variants;
};

// The inputs of a campaign folder: DIR/vectors.jsonl, DIR/judgements-P.jsonl
// for every preset profile present (the campaign's order), DIR/summary.json
// when present. Throws vectors::InputError (FILE:0) when a file is missing.
ReportInputs campaign_report_inputs(const std::string& dir);

// Reads every input (bad input throws vectors::InputError "FILE:LINE: what"
// before anything is written), then writes the report into out_dir (made if
// needed). Returns the names of the files written. A failing plot throws
// PlotError and leaves none of the report's files.
std::vector<std::string> write_report(const ReportInputs& in, const std::string& out_dir);

}  // namespace quadcheck::reports
