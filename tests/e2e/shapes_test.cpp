// Issue 6 end to end, through the `artisan` binary as a user runs it: scan tests/e2e/shapes.yaml
// (a ball r 0.25 m and a 0.6 x 0.4 x 0.5 m control box, 5 m away) at 2 cm noise, 16 frames,
// `artisan model`, `artisan eval --json`; the sphere and the box must be found within the
// tolerances below and nothing else may pass for a sphere or a box.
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

// Tolerances (2 cm noise per frame, 16 frames, 2 cm pixel spacing at 5 m).
constexpr double kSphereRadiusTol_m = 0.01;
constexpr double kSphereCentreTol_m = 0.03;
constexpr double kBoxSizeTol_m = 0.05;  // about two pixels: faces lose their edge pixels
constexpr double kBoxCentreTol_m = 0.04;

TEST(Shapes, SphereAndControlBoxFoundAtTwoCentimetreNoise) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEval("shapes.yaml", "shapes", "--frames 16 --seed 1 --noise 0.02", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const nlohmann::json& report = chain.eval;
  ASSERT_EQ(report.at("spheres").size(), 1u);
  const auto& sphere = report["spheres"][0];
  ASSERT_TRUE(sphere.at("found").get<bool>()) << report.dump(1);
  const double radius_error = sphere.at("radius_error_m").get<double>();
  const double sphere_offset = sphere.at("center_offset_m").get<double>();
  std::printf("sphere: radius error %+.1f mm, centre offset %.1f mm\n", 1000 * radius_error,
              1000 * sphere_offset);
  EXPECT_LT(std::abs(radius_error), kSphereRadiusTol_m);
  EXPECT_LT(sphere_offset, kSphereCentreTol_m);
  ASSERT_EQ(report.at("boxes").size(), 1u);
  const auto& box = report["boxes"][0];
  ASSERT_TRUE(box.at("found").get<bool>()) << report.dump(1);
  const double box_offset = box.at("center_offset_m").get<double>();
  std::printf("box: size errors");
  for (int k = 0; k < 3; ++k) {
    const double e = box.at("size_error_m")[k].get<double>();
    std::printf(" %+.1f", 1000 * e);
    EXPECT_LT(std::abs(e), kBoxSizeTol_m) << "edge " << k;
  }
  std::printf(" mm, centre offset %.1f mm\n", 1000 * box_offset);
  EXPECT_LT(box_offset, kBoxCentreTol_m);
  EXPECT_TRUE(report.at("false_spheres").empty()) << report["false_spheres"].dump();
  EXPECT_TRUE(report.at("false_boxes").empty()) << report["false_boxes"].dump();
}

}  // namespace
