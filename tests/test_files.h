#pragma once
/// File helpers shared by the test folders: per-process scratch folders and whole-file bytes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace artisan::test_files {

namespace fs = std::filesystem;

/// A fresh, empty folder `<tmp>/artisan_<prefix>_<name>_<pid>` for one test (removed first if
/// a previous run left it). The process id keeps parallel runs of two build trees apart.
inline fs::path scratchDir(const std::string& prefix, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("artisan_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

inline std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace artisan::test_files
