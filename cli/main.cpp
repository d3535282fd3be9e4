// quadcheck: the command. One subcommand per job; each lives in its own file.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "quadcheck/core/guards.hpp"

int main(int argc, char** argv) {
  if (!quadcheck::core::float_semantics_ok()) {
    std::fprintf(stderr,
                 "quadcheck: this build contracts or widens float arithmetic; "
                 "rebuild with -ffp-contract=off\n");
    return 2;
  }
  CLI::App app{"quadcheck: numerical verification of the dma_master_test ray-quadric kernel"};
  app.require_subcommand(1);
  app.set_version_flag("--version", QUADCHECK_VERSION);
  quadcheck::cli::register_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return quadcheck::cli::exit_status();
}
