// quadcheck reports: the one way a job draws a plot.
//
// Plots are drawn by matplotlib (Debian's python3-matplotlib), never by
// hand-written drawing code: the library writes the numbers as a JSON file,
// then runs one script of reports/plot/ on it, which writes its pictures
// into a folder. docs/reports.md says why matplotlib and not gnuplot.
//
// Where things are found:
//  - the interpreter: $QUADCHECK_PYTHON, else the python3 that configure
//    found able to import matplotlib (QUADCHECK_PLOT_PYTHON), else python3;
//  - the scripts: $QUADCHECK_PLOT_DIR, else reports/plot of the source tree.
// A missing interpreter, a missing matplotlib or a failing script is a loud
// failure (PlotError naming the script and the cause), never a silent skip.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace quadcheck::reports {

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The interpreter and the folder of scripts in use.
std::string plot_python();
std::string plot_script_dir();

// Runs `plot_script_dir()/<script>.py DATA OUT_DIR`; returns the names of the
// files the script says it wrote (one per line on its stdout), which exist.
// Throws PlotError when the interpreter or matplotlib is missing, the script
// fails, or a file it names is absent.
std::vector<std::string> run_plot(const std::string& script, const std::string& data_json,
                                  const std::string& out_dir);

}  // namespace quadcheck::reports
