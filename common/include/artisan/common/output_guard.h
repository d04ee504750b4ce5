#pragma once
/// @file
/// OutputGuard: all of a command's output files, or none of them.

#include <filesystem>
#include <set>
#include <vector>

namespace artisan {

/// The outputs of one command (or any unit of work), removed again unless the command finishes: a
/// command stopped by Ctrl-C, its time limit or an error half-way through leaves no partial set of
/// outputs. Each file is still written atomically; the guard removes what the run created (files
/// that existed before it started are left, with whatever the run wrote into them).
class OutputGuard {
 public:
  OutputGuard() = default;
  OutputGuard(const OutputGuard&) = delete;
  OutputGuard& operator=(const OutputGuard&) = delete;
  /// Removes what the run created unless commit() was called.
  ~OutputGuard();

  /// A file the command is about to write (call before writing it).
  void file(const std::filesystem::path& path);
  /// A directory the command writes into (call before creating or writing it): everything
  /// under it that was not there now is removed on failure, and the directory too if the
  /// command created it.
  void directory(const std::filesystem::path& dir);
  /// The command finished: keep everything.
  void commit() { committed_ = true; }

 private:
  struct Watched {
    std::filesystem::path path;
    bool existed = false;
    std::set<std::filesystem::path> entries_before;  ///< directories: what was under it
  };
  std::vector<Watched> files_;
  std::vector<Watched> directories_;
  bool committed_ = false;
};

}  // namespace artisan
