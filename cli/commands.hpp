// quadcheck cli: the subcommands. Each registers itself on the app; its
// callback does the job and records the exit status.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace quadcheck::cli {

// Exit statuses: 0 ran (whatever it found, unless a subcommand says otherwise),
// 1 a gate or check said no, 2 bad input (one line FILE:LINE: what).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

void register_all(CLI::App& app);
int exit_status();

// Runs `job`, turning any exception into one line on stderr and status 2.
// The job returns its own exit status.
void run_job(const char* name, const std::function<int()>& job);

// One function per subcommand, each in cmd_<name>.cpp.
void register_gen(CLI::App& app);
void register_eval(CLI::App& app);
void register_judge(CLI::App& app);
void register_campaign(CLI::App& app);
void register_invsqrt(CLI::App& app);
void register_bounds(CLI::App& app);
void register_report(CLI::App& app);
void register_sweep(CLI::App& app);
void register_gate(CLI::App& app);
void register_identify(CLI::App& app);
void register_solve(CLI::App& app);
void register_equiv(CLI::App& app);
void register_merge(CLI::App& app);
void register_render(CLI::App& app);
void register_variants(CLI::App& app);

}  // namespace quadcheck::cli
