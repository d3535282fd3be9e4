#include "commands.hpp"

#include <cstdio>
#include <exception>
#include <new>

namespace quadcheck::cli {
namespace {
int g_status = kExitOk;
}

int exit_status() { return g_status; }

void run_job(const char* name, const std::function<int()>& job) {
  try {
    g_status = job();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "quadcheck %s: out of memory\n", name);
    g_status = kExitBadInput;
  } catch (const std::exception& e) {
    // Input errors already read "FILE:LINE: what is wrong".
    std::fprintf(stderr, "%s\n", e.what());
    g_status = kExitBadInput;
  }
}

void register_all(CLI::App& app) {
  register_gen(app);
  register_eval(app);
  register_judge(app);
  register_campaign(app);
  register_invsqrt(app);
  register_bounds(app);
  register_report(app);
  register_sweep(app);
  register_gate(app);
  register_identify(app);
  register_solve(app);
  register_equiv(app);
  register_merge(app);
  register_render(app);
  register_variants(app);
}

}  // namespace quadcheck::cli
