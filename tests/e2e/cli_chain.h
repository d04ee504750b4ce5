#pragma once
// The scan -> model -> eval chain through the `artisan` binary, as a user runs it, for the e2e
// tests of one scene file each.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace artisan::e2e {

/// `artisan ARGS` through the shell; its exit code (-1 when it did not exit).
inline int runCli(const std::string& args) {
  const std::string cmd = std::string(ARTISAN_CLI) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct ChainRun {
  std::filesystem::path dir;  ///< holds the frames, world.json and eval.json; removed by ~
  nlohmann::json eval;        ///< `artisan eval --json`; null when a step failed (test failed)
  ChainRun() = default;
  ChainRun(const ChainRun&) = delete;
  ChainRun& operator=(const ChainRun&) = delete;
  ~ChainRun() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
};

/// Scans tests/e2e/`scene_file` with `scan_args`, models the frames and evaluates the world
/// against the scene with its label image, in a fresh temporary directory named after `tag`.
/// A failing step is a test failure and leaves `eval` null.
inline void scanModelEval(const std::string& scene_file, const std::string& tag,
                          const std::string& scan_args, ChainRun& out) {
  out.dir = std::filesystem::temp_directory_path() /
            ("artisan_e2e_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out.dir);
  const std::string scene = std::string(ARTISAN_SOURCE_DIR) + "/tests/e2e/" + scene_file;
  const std::string d = out.dir.string();
  if (runCli("scan " + scene + " " + scan_args + " -o " + d + " >/dev/null") != 0) {
    ADD_FAILURE() << "artisan scan " << scene << " failed";
    return;
  }
  if (runCli("model " + d + "/frame-*.pcd -o " + d + "/world.json >/dev/null") != 0) {
    ADD_FAILURE() << "artisan model failed on " << d;
    return;
  }
  if (runCli("eval " + d + "/world.json --truth " + scene + " --labels " + d +
             "/frame-000-label.pgm --json > " + d + "/eval.json") != 0) {
    ADD_FAILURE() << "artisan eval failed on " << d;
    return;
  }
  std::ifstream in(out.dir / "eval.json");
  out.eval = nlohmann::json::parse(in);
}

}  // namespace artisan::e2e
