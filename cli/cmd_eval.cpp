#include "commands.hpp"
namespace quadcheck::cli {
void register_eval(CLI::App& app) { (void)app; }
}
