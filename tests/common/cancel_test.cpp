// Cancellation (Ctrl-C, time limit) and OutputGuard: what a stopped command leaves behind.
#include "artisan/common/cancel.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/common/output_guard.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;

struct ResetCancellation : ::testing::Test {
  void TearDown() override { resetCancellation(); }
};

using Cancel = ResetCancellation;

TEST_F(Cancel, NothingRequestedNothingThrown) {
  EXPECT_EQ(cancelReason(), CancelReason::kNone);
  EXPECT_NO_THROW(throwIfCancelled("work"));
}

TEST_F(Cancel, ARequestStopsTheNextCheckWithTheWorkNamed) {
  requestCancel();
  EXPECT_EQ(cancelReason(), CancelReason::kInterrupted);
  try {
    throwIfCancelled("planar segmentation");
    FAIL() << "no Cancelled thrown";
  } catch (const Cancelled& e) {
    EXPECT_EQ(e.reason(), CancelReason::kInterrupted);
    EXPECT_NE(std::string(e.what()).find("during planar segmentation"), std::string::npos)
        << e.what();
  }
}

TEST_F(Cancel, SigintSetsTheFlagInsteadOfKilling) {
  installInterruptHandlers();
  ASSERT_EQ(std::raise(SIGINT), 0);  // the process is still here: the handler ran
  EXPECT_EQ(cancelReason(), CancelReason::kInterrupted);
  // The handler restored the default action for a second signal; put the test runner's back.
  std::signal(SIGINT, SIG_DFL);
}

TEST_F(Cancel, TimeLimitPassesThenWorkTimesOut) {
  setTimeLimit(0.02);
  EXPECT_DOUBLE_EQ(timeLimitSeconds(), 0.02);
  EXPECT_EQ(cancelReason(), CancelReason::kNone);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_EQ(cancelReason(), CancelReason::kTimedOut);
  EXPECT_THROW(throwIfCancelled("scan"), Cancelled);
}

TEST_F(Cancel, ZeroOrInfiniteLimitMeansNoneAndNaNIsRefused) {
  setTimeLimit(0.0);
  EXPECT_EQ(timeLimitSeconds(), 0.0);
  setTimeLimit(std::numeric_limits<double>::infinity());
  EXPECT_EQ(cancelReason(), CancelReason::kNone);
  setTimeLimit(1e300);  // far future, no overflow into the past
  EXPECT_EQ(cancelReason(), CancelReason::kNone);
  EXPECT_THROW(setTimeLimit(std::nan("")), Error);
}

/// A folder name of this process's own, not yet made (the guard under test makes it).
fs::path freshDir(const std::string& name) {
  const fs::path dir = artisan::test_files::scratchDir("guard", name);
  fs::remove_all(dir);
  return dir;
}

void touch(const fs::path& path) { std::ofstream(path) << "x"; }

TEST(OutputGuard, RemovesWhatTheRunCreatedAndKeepsWhatWasThere) {
  const fs::path dir = freshDir("keep");
  fs::create_directories(dir);
  touch(dir / "before.txt");
  {
    OutputGuard guard;
    guard.directory(dir);
    touch(dir / "new.pcd");
    fs::create_directories(dir / "sub");
    touch(dir / "sub" / "deep.png");
  }  // not committed
  EXPECT_TRUE(fs::exists(dir / "before.txt"));
  EXPECT_FALSE(fs::exists(dir / "new.pcd"));
  EXPECT_FALSE(fs::exists(dir / "sub"));
  fs::remove_all(dir);
}

TEST(OutputGuard, ADirectoryTheRunCreatedGoesEntirely) {
  const fs::path dir = freshDir("created");
  {
    OutputGuard guard;
    guard.directory(dir);
    fs::create_directories(dir / "scans");
    touch(dir / "scans" / "frame-000.pcd");
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(OutputGuard, FilesNewAreRemovedFilesOldAreKept) {
  const fs::path dir = freshDir("files");
  fs::create_directories(dir);
  touch(dir / "old.json");
  {
    OutputGuard guard;
    guard.file(dir / "old.json");
    guard.file(dir / "new.json");
    touch(dir / "new.json");
  }
  EXPECT_TRUE(fs::exists(dir / "old.json"));
  EXPECT_FALSE(fs::exists(dir / "new.json"));
  fs::remove_all(dir);
}

TEST(OutputGuard, CommitKeepsEverything) {
  const fs::path dir = freshDir("commit");
  {
    OutputGuard guard;
    guard.directory(dir);
    fs::create_directories(dir);
    touch(dir / "world.json");
    guard.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "world.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace artisan
