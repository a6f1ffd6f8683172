// Exception types that cross the edge between the libraries and the CLI.
// runCli (cli.hpp) maps them to exit codes (README.md#usage):
//   InputError, std::invalid_argument (e.g. ship::MeshError)  -> 2  bad input
//   DivergenceError                                           -> 3  simulation diverged
//   any other std::exception                                  -> 1  other failure
// The message is the whole diagnosis: it names the file, key or line and what is expected.
#pragma once

#include <stdexcept>

namespace icedem::app {

/// Bad user input: case file, --set override, command-line value, referenced file.
struct InputError : std::runtime_error {
  using runtime_error::runtime_error;
};

/// The simulation became non-finite or exceeded its stability checks; names the particle and fix.
struct DivergenceError : std::runtime_error {
  using runtime_error::runtime_error;
};

}  // namespace icedem::app
