#include "artisan/common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "../test_files.h"
#include "artisan/common/error.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int countFiles(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesReplacesAndCleansUpOnFailure) {
  const fs::path dir = artisan::test_files::scratchDir("atomic", "writes");
  const fs::path path = dir / "out.txt";
  writeFileAtomically(path, "first");
  EXPECT_EQ(slurp(path), "first");
  writeFileAtomically(path, [](std::ostream& out) { out << "second"; });
  EXPECT_EQ(slurp(path), "second");

  // A writer that throws halfway leaves the old content and no temporary file.
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "second");
  EXPECT_EQ(countFiles(dir), 1);

  // A missing directory is bad input: artisan::Error naming the target.
  try {
    writeFileAtomically(dir / "missing" / "x.txt", "x");
    ADD_FAILURE() << "expected artisan::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/x.txt"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace artisan
