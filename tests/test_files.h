#pragma once
/// File helpers shared by the test folders: per-process scratch folders and whole-file bytes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <vector>

namespace artisan::test_files {

namespace fs = std::filesystem;

/// The scratch folders this test process made; removed when the process exits (ctest runs
/// each test in a process of its own), kept when ARTISAN_KEEP_TEST_FILES is set, to look at.
class ScratchRegistry {
 public:
  static ScratchRegistry& instance() {
    static ScratchRegistry registry;
    return registry;
  }
  void add(const fs::path& dir) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }
  ScratchRegistry(const ScratchRegistry&) = delete;
  ScratchRegistry& operator=(const ScratchRegistry&) = delete;
  ~ScratchRegistry() {
    if (std::getenv("ARTISAN_KEEP_TEST_FILES") != nullptr) return;
    for (const fs::path& dir : dirs_) {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  }

 private:
  ScratchRegistry() = default;
  std::mutex mutex_;
  std::vector<fs::path> dirs_;
};

/// A fresh, empty folder `<tmp>/artisan_<prefix>_<name>_<pid>` for one test (removed first if
/// a previous run left it, and again when the process exits). The process id keeps parallel
/// runs of two build trees apart.
inline fs::path scratchDir(const std::string& prefix, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("artisan_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ScratchRegistry::instance().add(dir);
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
