// Long work stopped by Ctrl-C or --time-limit through the `artisan` binary: exit 130 or 124,
// one line naming the reason, no partial output, and nothing of the user's touched.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "hostile.h"

extern char** environ;

namespace artisan::reliability {
namespace {

/// Stopped: exit `exit_code`, one line naming `reason` and that partial output was removed.
void expectStopped(const CliResult& r, int exit_code, const std::string& reason) {
  expectOneLine(r, exit_code, "artisan: ", {reason, "partial output removed"});
}

TEST(Interrupt, TimeLimitStopsAScanAndRemovesItsFrames) {
  const fs::path dir = scratchDir("timeout_scan");
  // An output folder that already holds the user's file: it must survive, the frames must not.
  const fs::path out = dir / "out";
  fs::create_directories(out);
  writeBytes(out / "notes.txt", "keep me");
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = runCli("--time-limit 1 scan iodox --frames 5000 -o " + out.string(), dir);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expectStopped(r, 124, "timed out");
  EXPECT_LT(elapsed_s, 30.0);  // 5000 frames would take minutes
  EXPECT_EQ(listFiles(out), std::vector<std::string>{"notes.txt"});
  // A folder the scan created is removed entirely.
  const CliResult r2 =
      runCli("--time-limit 1 scan iodox --frames 5000 -o " + (dir / "fresh").string(), dir);
  expectStopped(r2, 124, "timed out");
  EXPECT_FALSE(fs::exists(dir / "fresh"));
}

TEST(Interrupt, TimeLimitStopsPlanningBeforeItsOwnBudget) {
  const fs::path dir = scratchDir("timeout_plan");
  writeBytes(dir / "w.json", kWallAcrossThePlanarArmWorld);
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r =
      runCli("--time-limit 1 plan " + (dir / "w.json").string() + " --robot " +
                 std::string(ARTISAN_SOURCE_DIR) +
                 "/robots/planar3.urdf --start=-1,0,0 --goal 1,0,0 --timeout 60 -o " +
                 (dir / "path.json").string(),
             dir);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expectStopped(r, 124, "during motion planning");
  EXPECT_LT(elapsed_s, 20.0);  // the planner's own budget was 60 s
  EXPECT_FALSE(fs::exists(dir / "path.json"));
}

TEST(Interrupt, BadTimeLimitIsBadInput) {
  const fs::path dir = scratchDir("timeout_bad");
  for (const char* value : {"-1", "0", "soon", "nan"}) {
    SCOPED_TRACE(value);
    const CliResult r = runCli(std::string("--time-limit ") + value + " scenes list", dir);
    EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("--time-limit"), std::string::npos) << r.stderr_text;
  }
}

/// Starts `artisan args...` with stderr to `err`; returns its pid.
pid_t spawnCli(const std::vector<std::string>& args, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{ARTISAN_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ARTISAN_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

TEST(Interrupt, CtrlCStopsAScanCleanly) {
  const fs::path dir = scratchDir("sigint_scan");
  const fs::path out = dir / "out";
  const fs::path err = dir / "stderr.txt";
  const pid_t pid = spawnCli({"scan", "iodox", "--frames", "5000", "-o", out.string()}, err);
  ASSERT_GT(pid, 0);
  // Wait until it has written a frame: the interrupt then lands mid-sequence.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "frame-000.pcd") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(out / "frame-000.pcd"));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  CliResult r;
  r.exit_code = WEXITSTATUS(status);
  r.stderr_text = readBytes(err);
  expectStopped(r, 130, "interrupted");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace artisan::reliability
