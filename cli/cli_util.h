#pragma once
/// @file
/// Small helpers shared by the subcommands: number lists on the command line, output folders.

#include <filesystem>
#include <string>
#include <vector>

#include "artisan/common/output_guard.h"

namespace artisan::cli {

using ::artisan::OutputGuard;

/// Parses "a,b,c" into numbers; throws artisan::Error naming `option` unless there are exactly
/// `expected_count` finite numbers (any count when expected_count is 0).
std::vector<double> parseNumberList(const std::string& text, std::size_t expected_count,
                                    const std::string& option);

/// Creates `dir` (and parents) if needed; throws artisan::Error naming it on failure.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace artisan::cli
