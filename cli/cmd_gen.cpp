#include "commands.hpp"
namespace quadcheck::cli {
void register_gen(CLI::App& app) { (void)app; }
}
