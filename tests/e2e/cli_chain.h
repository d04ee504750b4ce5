#pragma once
// The scan -> model -> eval chain through the `artisan` binary, as a user runs it, for the e2e
// tests of one scene file each.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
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

/// An `artisan model` option against a plain chain on the same frames: `scene` scanned once
/// (`scan_args`), modelled with `plain_args` (default: none, the default chain) and evaluated
/// into `plain` (scanModelEvalScene), and with `option` instead into `with_option`
/// (world-option.json, eval-option.json in plain.dir). A failing step is a test failure and
/// leaves its eval null.
struct OptionRun {
  ChainRun plain;
  nlohmann::json with_option;
};
inline void scanModelEvalWithOption(const std::string& scene, const std::string& tag,
                                    const std::string& scan_args, const std::string& option,
                                    OptionRun& out, const std::string& plain_args = "") {
  scanModelEvalScene(scene, tag, scan_args, plain_args, "", out.plain);
  if (out.plain.eval.is_null()) return;
  const std::string d = out.plain.dir.string();
  if (runCli("model " + d + "/frame-*.pcd " + option + " -o " + d +
             "/world-option.json >/dev/null") != 0) {
    ADD_FAILURE() << "artisan model " << option << " failed on " << d;
    return;
  }
  if (runCli("eval " + d + "/world-option.json --truth " + scene + " --labels " + d +
             "/frame-000-label.pgm --json > " + d + "/eval-option.json") != 0) {
    ADD_FAILURE() << "artisan eval failed on " << d << "/world-option.json";
    return;
  }
  std::ifstream in(out.plain.dir / "eval-option.json");
  out.with_option = nlohmann::json::parse(in);
}

/// The detectors' e2e claim on one scan: the plain chain misses `object`, the chain with the
/// option (named `option` in the printout) finds it with its radius within `tolerance_m` of
/// the truth, `also_found` stays found, and there is no false cylinder with the option.
inline void expectOptionFindsWhatTheDefaultMisses(const OptionRun& run, const std::string& option,
                                                  const std::string& object, double tolerance_m,
                                                  const std::string& also_found) {
  ASSERT_FALSE(run.plain.eval.is_null());
  ASSERT_FALSE(run.with_option.is_null());
  const nlohmann::json* plain = cylinderRow(run.plain.eval, object);
  const nlohmann::json* on = cylinderRow(run.with_option, object);
  ASSERT_NE(plain, nullptr);
  ASSERT_NE(on, nullptr);
  // The premise: the plain chain misses it on this scan.
  EXPECT_FALSE(plain->at("found").get<bool>());
  ASSERT_TRUE(on->at("found").get<bool>());
  const double error_m = on->at("radius_error_m").get<double>();
  std::printf("%s with %s: r %.4f m (error %+.1f mm); false cylinders %zu\n", object.c_str(),
              option.c_str(), on->at("radius_m").get<double>(), 1e3 * error_m,
              run.with_option.at("false_cylinders").size());
  EXPECT_LT(std::abs(error_m), tolerance_m);
  const nlohmann::json* kept = cylinderRow(run.with_option, also_found);
  ASSERT_NE(kept, nullptr);
  EXPECT_TRUE(kept->at("found").get<bool>());
  EXPECT_TRUE(run.with_option.at("false_cylinders").empty());
}

}  // namespace artisan::e2e
