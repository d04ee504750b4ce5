/// The `artisan` command line: one executable, CLI11 subcommands (DESIGN.md "Command line").
/// The one catch in the program is here: bad input anywhere becomes a one-line error and a
/// non-zero exit.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"
#include "artisan/common/memory.h"
#include "cli_util.h"
#include "command.h"

namespace artisan::cli {

std::vector<CommandRegistration>& commandRegistry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

std::string sourceDir() { return ARTISAN_SOURCE_DIR; }

}  // namespace artisan::cli

int main(int argc, char** argv) {
  artisan::retainFreedMemory();
  CLI::App app{
      "artisan: a digital-twin world builder for robots in dangerous interiors.\n"
      "scene -> sensor -> model -> twin -> plan -> check"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "artisan 0.1.0");
  auto& registry = artisan::cli::commandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& command : registry) command.add(app);
  app.add_option_function<std::string>(
         "--time-limit",
         [](const std::string& text) {
           const double seconds = artisan::cli::parseNumberList(text, 1, "--time-limit")[0];
           ARTISAN_THROW_UNLESS(seconds > 0, "--time-limit: must be > 0 seconds, got ", text);
           artisan::setTimeLimit(seconds);
         },
         "stop long work after this many SECONDS of wall time (exit 124, partial output "
         "removed); Ctrl-C stops it the same way (exit 130)")
      ->type_name("SECONDS");
  artisan::installInterruptHandlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    // A subcommand's expected negative outcome (plan: no path, check: collides): it has
    // printed its result; only the exit code is left to give.
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Bad command-line values are bad input like any other: one line, exit 1.
    std::fprintf(stderr, "artisan: error: %s (see --help)\n", e.what());
    return 1;
  } catch (const artisan::Cancelled& e) {
    // Exit codes as timeout(1) and shells give them: 124 timed out, 130 = 128 + SIGINT.
    std::fprintf(stderr, "artisan: %s; partial output removed\n", e.what());
    return e.reason() == artisan::CancelReason::kTimedOut ? 124 : 130;
  } catch (const artisan::Error& e) {
    std::fprintf(stderr, "artisan: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "artisan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
