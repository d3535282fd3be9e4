#include "quadcheck/reports/plot.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#ifndef QUADCHECK_PLOT_PYTHON
#define QUADCHECK_PLOT_PYTHON "python3"
#endif
#ifndef QUADCHECK_PLOT_DIR
#define QUADCHECK_PLOT_DIR "reports/plot"
#endif

namespace quadcheck::reports {
namespace {

namespace fs = std::filesystem;

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string(fallback);
}

// One shell word.
std::string quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'') o += "'\\''";
    else o += c;
  }
  return o + "'";
}

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

std::string plot_python() { return env_or("QUADCHECK_PYTHON", QUADCHECK_PLOT_PYTHON); }
std::string plot_script_dir() { return env_or("QUADCHECK_PLOT_DIR", QUADCHECK_PLOT_DIR); }

std::vector<std::string> run_plot(const std::string& script, const std::string& data_json,
                                  const std::string& out_dir) {
  const std::string hint = " (plots need python3 with matplotlib: Debian's python3-matplotlib, "
                           "see scripts/install-deps.sh)";
  const fs::path path = fs::path(plot_script_dir()) / (script + ".py");
  if (!fs::exists(path)) throw PlotError("quadcheck: plot script " + path.string() + " not found");
  const fs::path err = fs::path(out_dir) / (".plot-" + script + "-" + std::to_string(::getpid()) + ".err");
  const std::string cmd = quote(plot_python()) + " " + quote(path.string()) + " " + quote(data_json) + " " +
                          quote(out_dir) + " 2>" + quote(err.string());
  std::fflush(stdout);
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw PlotError("quadcheck: cannot start " + plot_python() + hint);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  std::string errors;
  {
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    errors = ss.str();
  }
  std::error_code ec;
  fs::remove(err, ec);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::string why = last_line(errors);
    if (code == 127) why = plot_python() + " not found";
    throw PlotError("quadcheck: plot script " + path.filename().string() + " failed (exit " +
                    std::to_string(code) + "): " + (why.empty() ? "no message" : why) + hint);
  }
  std::vector<std::string> files;
  std::istringstream lines(out);
  for (std::string f; std::getline(lines, f);) {
    if (f.empty()) continue;
    if (!fs::exists(fs::path(out_dir) / f))
      throw PlotError("quadcheck: plot script " + path.filename().string() + " named " + f +
                      " but did not write it");
    files.push_back(f);
  }
  return files;
}

}  // namespace quadcheck::reports
