#pragma once
/// @file
/// Subcommand registry for the `artisan` executable: each cmd_*.cpp file registers its
/// subcommand with a static ARTISAN_REGISTER_COMMAND, so commands can be added without editing
/// main.cpp. Order of registration = order in --help (by `order`).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace artisan::cli {

struct CommandRegistration {
  int order = 100;  ///< position in --help
  std::function<void(CLI::App& app)> add;
};

std::vector<CommandRegistration>& commandRegistry();

struct CommandRegistrar {
  CommandRegistrar(int order, std::function<void(CLI::App&)> add) {
    commandRegistry().push_back({order, std::move(add)});
  }
};

/// Directory of the source checkout (bundled scenes, robots), set at build time.
std::string sourceDir();

}  // namespace artisan::cli

#define ARTISAN_CLI_CONCAT_INNER(a, b) a##b
#define ARTISAN_CLI_CONCAT(a, b) ARTISAN_CLI_CONCAT_INNER(a, b)
/// Usage at namespace scope in a cmd_*.cpp: ARTISAN_REGISTER_COMMAND(30, addScanCommand);
#define ARTISAN_REGISTER_COMMAND(order, fn) \
  static ::artisan::cli::CommandRegistrar ARTISAN_CLI_CONCAT(artisan_cmd_, __LINE__)(order, fn)
