// The commands of `icedem` (README.md#usage). Each command lives in its own src/cmd_<name>.cpp
// and defines one register function that adds a CLI11 subcommand to `app`:
//
//   void registerXxxCommand(CLI::App& app, GlobalOptions& g) {
//     auto* sub = app.add_subcommand("xxx", "one-line description");
//     ... options ...
//     sub->callback([&g, ...] { ... });   // runs after parsing; logging is already set up
//   }
//
// Contract for the callback: report bad input by throwing app::InputError (exit 2), divergence
// by app::DivergenceError (exit 3); anything else that escapes is exit 1 (errors.hpp). Under
// g.json print exactly one JSON object on stdout (printJson in cli.hpp); logs go to stderr.
//
// Plugging in: src/CMakeLists.txt defines ICEDEM_HAS_CMD_<NAME> for every src/cmd_<name>.cpp
// that exists, and cli.cpp calls registerXxxCommand only under that macro, so adding the
// file is all it takes (no stubs: a command appears when it is implemented).
#pragma once

namespace CLI {
class App;
}

namespace icedem::app {

/// Flags accepted by every command, before or after the command name.
struct GlobalOptions {
  bool json = false;     ///< --json: print the result as one JSON object on stdout
  bool quiet = false;    ///< --quiet: warnings and errors only, no progress line
  bool verbose = false;  ///< --verbose: debug-level log messages
  int threads = 0;       ///< --threads N: worker threads; 0 = the case's solver.threads / all cores
};

void registerCheckCommand(CLI::App& app, GlobalOptions& g);      ///< src/cmd_check.cpp
void registerHullCommand(CLI::App& app, GlobalOptions& g);       ///< src/cmd_hull.cpp
void registerRunCommand(CLI::App& app, GlobalOptions& g);        ///< src/cmd_run.cpp
void registerCalibrateCommand(CLI::App& app, GlobalOptions& g);  ///< src/cmd_calibrate.cpp
void registerBenchCommand(CLI::App& app, GlobalOptions& g);      ///< src/cmd_bench.cpp
void registerSweepCommand(CLI::App& app, GlobalOptions& g);      ///< src/cmd_sweep.cpp

}  // namespace icedem::app
