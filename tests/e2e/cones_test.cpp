// Issue 6's cone end to end, through the `artisan` binary as a user runs it: scan
// tests/e2e/cones.yaml (a reducer 0.15 -> 0.08 m over 0.4 m between a 0.15 m and a 0.08 m pipe,
// 5 m away) at 2 cm noise, 16 frames, `artisan model`, `artisan eval --json`; the reducer must
// be found as a cone within the tolerances below, both pipes as cylinders, and nothing else may
// pass for a cone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_chain.h"

namespace {

namespace fs = std::filesystem;

// Tolerances (2 cm noise per frame, 16 frames: 5 mm; ~150-220 reducer pixels at 2 cm spacing).
// The end radii are the fitted cone's, extrapolated to the true end planes: over seeds 1, 3, 4
// and 5 they were within 7 mm (seed 2 merges the reducer with its pipe into one region, no
// cone; tests/modeling/cone_test.cpp has the statistics).
constexpr double kEndRadiusTol_m = 0.012;
constexpr double kAxisAngleTol_deg = 3.0;
constexpr double kAxisOffsetTol_m = 0.01;
constexpr double kPipeRadiusTol_m = 0.005;

TEST(Cones, ReducerBetweenTwoPipesFoundAtTwoCentimetreNoise) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEval("cones.yaml", "cones", "--frames 16 --seed 1 --noise 0.02", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const nlohmann::json& report = chain.eval;
  ASSERT_EQ(report.at("cones").size(), 1u);
  const auto& cone = report["cones"][0];
  ASSERT_TRUE(cone.at("found").get<bool>()) << report.dump(1);
  const double bottom = cone.at("radius_bottom_error_m").get<double>();
  const double top = cone.at("radius_top_error_m").get<double>();
  const double angle = cone.at("axis_angle_error_deg").get<double>();
  const double offset = cone.at("axis_offset_m").get<double>();
  std::printf(
      "cone: end radius errors %+.1f (r 0.15) %+.1f (r 0.08) mm, axis %.2f deg, offset "
      "%.1f mm\n",
      1000 * bottom, 1000 * top, angle, 1000 * offset);
  EXPECT_LT(std::abs(bottom), kEndRadiusTol_m);
  EXPECT_LT(std::abs(top), kEndRadiusTol_m);
  EXPECT_LT(angle, kAxisAngleTol_deg);
  EXPECT_LT(offset, kAxisOffsetTol_m);
  EXPECT_TRUE(report.at("false_cones").empty()) << report["false_cones"].dump();
  // Both pipes are still cylinders, and the reducer is no false cylinder.
  ASSERT_EQ(report.at("cylinders").size(), 2u);
  for (const auto& pipe : report["cylinders"]) {
    ASSERT_TRUE(pipe.at("found").get<bool>()) << pipe.dump();
    EXPECT_LT(std::abs(pipe.at("radius_error_m").get<double>()), kPipeRadiusTol_m) << pipe.dump();
  }
  EXPECT_TRUE(report.at("false_cylinders").empty()) << report["false_cylinders"].dump();
}

}  // namespace
