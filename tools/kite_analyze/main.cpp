// kite-analyze: offline analysis of the guidance and tracking design (paper sections 2, 3).
// Subcommands are registered from commands.hpp; see there how to add one.
#include "commands.hpp"

#include <iostream>

namespace kite::analyze {
// Replaced by the strong definition in mpc_command.cpp when that file exists.
__attribute__((weak)) void add_mpc_command(CLI::App& /*app*/) {}
}  // namespace kite::analyze

int main(int argc, char** argv) {
  CLI::App app{"kite-analyze: offline analysis of the kite guidance and tracking design"};
  app.require_subcommand(1, 1);
  kite::analyze::add_robust_command(app);
  kite::analyze::add_plan_command(app);
  kite::analyze::add_mpc_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and the usage hint
    return kite::analyze::kExitBadArguments;
  } catch (const kite::analyze::CommandError& e) {
    std::cerr << "kite-analyze: error: " << e.what() << "\n";
    return e.exit_code;
  }
  return 0;
}
