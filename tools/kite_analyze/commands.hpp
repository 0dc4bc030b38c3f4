// Subcommands of `kite-analyze`. One executable, one file per subcommand:
//   robust_command.cpp  -> `kite-analyze robust`  (paper section 2.2, appendix A)
//   plan_command.cpp    -> `kite-analyze plan`    (paper section 2.1)
//   mpc_command.cpp     -> `kite-analyze mpc`     (paper section 3; owned by the MPC work)
//
// Adding a subcommand <x>:
//   1. create tools/kite_analyze/<x>_command.cpp defining `void kite::analyze::add_<x>_command(
//      CLI::App& app)` that calls app.add_subcommand(...) and sets its callback;
//   2. declare it below and call it from main.cpp (add_mpc_command is already declared and
//      called: main.cpp holds a weak empty definition that the strong one in mpc_command.cpp
//      replaces at link time, so mpc_command.cpp needs no edit anywhere else);
//   3. extra link dependencies go in an optional tools/kite_analyze/<x>_command.cmake, which
//      CMakeLists.txt includes when present (the folder's *.cpp are globbed).
// A callback reports failure by throwing CommandError: exit code 2 for bad arguments or input,
// 1 for an analysis that cannot be done. It prints its result to stdout itself.
#pragma once

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>

namespace kite::analyze {

struct CommandError : std::runtime_error {
  CommandError(int code, const std::string& message)
      : std::runtime_error(message), exit_code(code) {}
  int exit_code;
};

inline constexpr int kExitBadArguments = 2;
inline constexpr int kExitAnalysisFailed = 1;

void add_robust_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_mpc_command(CLI::App& app);

}  // namespace kite::analyze
