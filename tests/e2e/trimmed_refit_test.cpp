// The trimmed refit (ExtractionParams::trimmed_refit, on by default since session 13; off with
// artisan model --no-trimmed-refit) on the paper's testbed at the paper's noise, through the
// CLI. On seed 1 pipe B's lower quadric region also holds a strip of the post under it (about
// 15% of its points), and its least-squares cylinder goes to a radius of hundreds of metres:
// without the refit B is missed. Fitted again by least trimmed squares, without the strip, B is
// found.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli_chain.h"

namespace {

TEST(TrimmedRefit, TestbedPipeBComesBackOnSeed1) {
  artisan::e2e::OptionRun run;
  // "plain" is the chain without the refit, the "option" the default chain.
  artisan::e2e::scanModelEvalWithOption("testbed", "trimmed", "--frames 16 --seed 1", "", run,
                                        "--no-trimmed-refit");
  // Measured +2.1 mm (session 12); the default chain's B on other seeds is within 5.2 mm.
  artisan::e2e::expectOptionFindsWhatTheDefaultMisses(run, "the trimmed refit", "pipe-B", 0.006,
                                                      "pipe-C");
}

// The second chance (session 14): a cylinder that fits its region's points yet loses to the
// plane through them, because a strip of what lies behind the pipe lifts its RMS to the
// plane's, is fitted again without its stray points and kept when it then beats the plane on
// 60 points or more. Generated cell 8 (`scenes generate --seed 8`, 2 cm, 8 frames): two pipes
// the chain without the refit misses (measured -0.6 and +3.5 mm), and no more false cylinders
// than that chain has (one on an elbow).
TEST(TrimmedRefit, GeneratedCell8PipesThatLoseToThePlaneOnlyThroughTheirStrays) {
  const auto scene = std::filesystem::temp_directory_path() /
                     ("artisan_e2e_cell8_" + std::to_string(::getpid()) + ".yaml");
  ASSERT_EQ(artisan::e2e::runCli("scenes generate --seed 8 -o " + scene.string() + " >/dev/null"),
            0);
  artisan::e2e::OptionRun run;
  artisan::e2e::scanModelEvalWithOption(scene.string(), "trimmed_cell8",
                                        "--frames 8 --noise 0.02 --seed 8", "", run,
                                        "--no-trimmed-refit");
  std::filesystem::remove(scene);
  ASSERT_FALSE(run.plain.eval.is_null());
  ASSERT_FALSE(run.with_option.is_null());
  for (const char* pipe : {"line-4-pipe-4", "line-5-pipe-2"}) {
    const nlohmann::json* plain = artisan::e2e::cylinderRow(run.plain.eval, pipe);
    const nlohmann::json* on = artisan::e2e::cylinderRow(run.with_option, pipe);
    ASSERT_NE(plain, nullptr) << pipe;
    ASSERT_NE(on, nullptr) << pipe;
    EXPECT_FALSE(plain->at("found").get<bool>()) << pipe << " without the refit";
    ASSERT_TRUE(on->at("found").get<bool>()) << pipe << " with the refit";
    EXPECT_LT(std::abs(on->at("radius_error_m").get<double>()), 0.005) << pipe;
    std::printf("%s with the trimmed refit: radius error %+.1f mm\n", pipe,
                1000 * on->at("radius_error_m").get<double>());
  }
  EXPECT_LE(run.with_option.at("false_cylinders").size(),
            run.plain.eval.at("false_cylinders").size());
}

}  // namespace
