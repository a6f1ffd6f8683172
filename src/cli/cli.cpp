#include "cli/cli.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "cli/commands.hpp"
#include "cli/logging.hpp"
#include "errors.hpp"
#include "io/json_io.hpp"
#include "version.hpp"

namespace icedem::app {
namespace {

int fail(const GlobalOptions& g, int code, const std::string& message) {
  spdlog::error("{}", message);
  if (g.json) printJson({{"error", message}, {"exit_code", code}});
  return code;
}

}  // namespace

namespace {

/// Every command of `icedem`, in the order `icedem --help` lists them: the one list a new
/// command is added to (cli/commands.hpp says how).
constexpr void (*kCommands[])(CLI::App&, GlobalOptions&) = {
    registerCheckCommand,     registerHullCommand,  registerRunCommand,
    registerCalibrateCommand, registerBenchCommand, registerSweepCommand,
};

void registerAll(CLI::App& app, GlobalOptions& g) {
  for (auto* registerCommand : kCommands) registerCommand(app, g);
}

int runCliImpl(int argc, char** argv, const CommandRegistrar* extra) {
  GlobalOptions g;
  // Logging must work for errors raised before the command's own setup (e.g. parse errors).
  setupLogging(false, false);
  CLI::App app{
      "icedem: discrete-element simulation of a ship breaking level sea ice (bonded spheres).\n"
      "Exit codes: 0 success, 2 bad input, 3 simulation diverged, 1 other failure.",
      "icedem"};
  app.set_version_flag("--version", fmt::format("icedem {} ({})", icedem_version, git_commit));
  app.require_subcommand(1);
  // Global flags are accepted before or after the command name (fallthrough).
  app.fallthrough();
  app.add_flag("--json", g.json, "print the result as one JSON object on stdout (logs: stderr)");
  app.add_flag("-q,--quiet", g.quiet, "only warnings and errors, no progress line");
  app.add_flag("-v,--verbose", g.verbose, "debug messages");
  app.add_option("--threads", g.threads,
                 "worker threads (0: solver.threads; if that is 0 too, OMP_NUM_THREADS, else the "
                 "CPUs this process may use)")
      ->check(integerAtLeast(0))
      ->check(CLI::Range(0, 4096));
  app.footer(
      "Run `icedem <command> --help` for the options of a command. Global flags: --json, "
      "--quiet, --verbose, --threads N.\n");
  app.parse_complete_callback([&g] { setupLogging(g.quiet, g.verbose); });

  registerAll(app, g);
  if (extra && *extra) (*extra)(app, g);

  // CLI11 reports a misspelt command as "a subcommand is required"; name it instead.
  {
    const std::vector<CLI::App*> subs = app.get_subcommands([](CLI::App*) { return true; });
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (a == "--threads") {
        ++i;
        continue;
      }
      if (a.starts_with('-')) {
        if (a == "--json") g.json = true;
        continue;
      }
      const bool known = std::any_of(subs.begin(), subs.end(),
                                     [&](CLI::App* sub) { return sub->check_name(argv[i]); });
      if (!known) {
        std::string names;
        for (CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
        return fail(
            g, 2,
            fmt::format("unknown command '{}' (commands: {}; see `icedem --help`)", a, names));
      }
      break;
    }
  }
  try {
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help / --version: text on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    if (const auto* sub = app.get_subcommands().empty() ? nullptr : app.get_subcommands().front()) {
      msg += fmt::format(" (see `icedem {} --help`)", sub->get_name());
    } else {
      msg += " (see `icedem --help`)";
    }
    return fail(g, 2, msg);
  } catch (const InputError& e) {
    return fail(g, 2, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(g, 2, e.what());
  } catch (const DivergenceError& e) {
    return fail(g, 3, e.what());
  } catch (const std::exception& e) {
    return fail(g, 1, e.what());
  } catch (...) {
    return fail(g, 1, "unknown failure");
  }
}

}  // namespace

int runCli(int argc, char** argv) {
  return runCliImpl(argc, argv, nullptr);
}

int runCli(const std::vector<std::string>& args) {
  return runCli(args, CommandRegistrar{});
}

int runCli(const std::vector<std::string>& args, const CommandRegistrar& extra) {
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back("icedem");
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  return runCliImpl(static_cast<int>(storage.size()), argv.data(), &extra);
}

CLI::Validator numberAbove(double low, bool inclusive) {
  return CLI::Validator(
      [low, inclusive](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        const bool ok = end != s.c_str() && *end == '\0' && std::isfinite(v) &&
                        (inclusive ? v >= low : v > low);
        if (ok) return {};
        return fmt::format("expected a number {} {}, got '{}'", inclusive ? ">=" : ">", low, s);
      },
      fmt::format("NUMBER {} {}", inclusive ? ">=" : ">", low));
}

CLI::Validator integerAtLeast(long low) {
  return CLI::Validator(
      [low](std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(s.c_str(), &end, 10);
        const bool ok = end != s.c_str() && *end == '\0' && errno == 0 && v >= low;
        if (ok) return {};
        return fmt::format("expected an integer >= {}, got '{}'", low, s);
      },
      fmt::format(">= {}", low));
}

std::vector<std::string> commandNames() {
  CLI::App app;
  GlobalOptions g;
  registerAll(app, g);
  std::vector<std::string> names;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  return names;
}

}  // namespace icedem::app
