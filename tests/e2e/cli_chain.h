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

/// Scans `scene` (a bundled scene's name or a scene file) with `scan_args`, models the frames
/// (with `model_args`) and evaluates the world against the scene with its label image (with
/// `eval_args`), in a fresh temporary directory named after `tag`; `{dir}` in the arguments is
/// that directory. A failing step is a test failure and leaves `eval` null.
inline void scanModelEvalScene(const std::string& scene, const std::string& tag,
                               const std::string& scan_args, const std::string& model_args,
                               const std::string& eval_args, ChainRun& out) {
  out.dir = std::filesystem::temp_directory_path() /
            ("artisan_e2e_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out.dir);
  const std::string d = out.dir.string();
  const auto withDir = [&](std::string args) {
    for (std::size_t at = args.find("{dir}"); at != std::string::npos; at = args.find("{dir}"))
      args.replace(at, 5, d);
    return args;
  };
  if (runCli("scan " + scene + " " + scan_args + " -o " + d + " >/dev/null") != 0) {
    ADD_FAILURE() << "artisan scan " << scene << " failed";
    return;
  }
  if (runCli("model " + d + "/frame-*.pcd " + withDir(model_args) + " -o " + d +
             "/world.json >/dev/null") != 0) {
    ADD_FAILURE() << "artisan model failed on " << d;
    return;
  }
  if (runCli("eval " + d + "/world.json --truth " + scene + " --labels " + d +
             "/frame-000-label.pgm " + withDir(eval_args) + " --json > " + d + "/eval.json") != 0) {
    ADD_FAILURE() << "artisan eval failed on " << d;
    return;
  }
  std::ifstream in(out.dir / "eval.json");
  out.eval = nlohmann::json::parse(in);
}

/// The same for tests/e2e/`scene_file`, default model and eval arguments.
inline void scanModelEval(const std::string& scene_file, const std::string& tag,
                          const std::string& scan_args, ChainRun& out) {
  scanModelEvalScene(std::string(ARTISAN_SOURCE_DIR) + "/tests/e2e/" + scene_file, tag, scan_args,
                     "", "", out);
}

/// The row of `artisan eval --json`'s "cylinders" for the scene object `name`, or null.
inline const nlohmann::json* cylinderRow(const nlohmann::json& eval, const std::string& name) {
  for (const auto& c : eval.at("cylinders")) {
    if (c.at("object") == name) return &c;
  }
  return nullptr;
}

}  // namespace artisan::e2e
