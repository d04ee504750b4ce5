// Issue 6 end to end, through the `artisan` binary as a user runs it: scan tests/e2e/shapes.yaml
// (a ball r 0.25 m and a 0.6 x 0.4 x 0.5 m control box, 5 m away) at 2 cm noise, 16 frames,
// `artisan model`, `artisan eval --json`; the sphere and the box must be found within the
// tolerances below and nothing else may pass for a sphere or a box.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../test_files.h"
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

// Multi-view fusion of the box: the `front` and `side` poses (each 16 frames, 2 cm) see two
// different pairs of its upright faces; `artisan model` on both sequences fuses the two boxes
// and takes each face from its own points, so opposite faces seen from the two poses give the
// size where one view had to infer its far face.
TEST(Shapes, ControlBoxFromTwoPosesIsMeasuredFaceByFace) {
  const fs::path dir = artisan::test_files::scratchDir("e2e", "box_fusion");
  const std::string scene = std::string(ARTISAN_SOURCE_DIR) + "/tests/e2e/shapes.yaml";
  const std::string d = dir.string();
  const auto boxErrors = [&](const std::string& name) {
    std::ifstream in(dir / (name + ".eval.json"));
    const nlohmann::json report = nlohmann::json::parse(in);
    std::vector<double> out;
    const auto& box = report.at("boxes").at(0);
    if (!box.at("found").get<bool>()) return out;
    for (int k = 0; k < 3; ++k) out.push_back(box.at("size_error_m")[k].get<double>());
    out.push_back(box.at("center_offset_m").get<double>());
    return out;
  };
  int seed = 1;
  for (const char* pose : {"front", "side"}) {
    ASSERT_EQ(artisan::e2e::runCli("scan " + scene + " --view " + pose + " --frames 16 --seed " +
                                   std::to_string(seed++) + " --noise 0.02 -o " + d + "/" + pose +
                                   " >/dev/null"),
              0);
  }
  for (const std::string& run : {std::string("front"), std::string("side"), std::string("both")}) {
    const std::string frames = run == "both" ? d + "/front/frame-*.pcd " + d + "/side/frame-*.pcd"
                                             : d + "/" + run + "/frame-*.pcd";
    ASSERT_EQ(artisan::e2e::runCli("model " + frames + " -o " + d + "/" + run + ".json >/dev/null"),
              0);
    ASSERT_EQ(artisan::e2e::runCli("eval " + d + "/" + run + ".json --truth " + scene +
                                   " --json > " + d + "/" + run + ".eval.json"),
              0);
  }
  double worst_view = 0.0;
  for (const char* view : {"front", "side"}) {
    const std::vector<double> e = boxErrors(view);
    ASSERT_EQ(e.size(), 4u) << view << ": box not found";
    std::printf("%s: box size errors %+.1f %+.1f %+.1f mm, centre %.1f mm\n", view, 1e3 * e[0],
                1e3 * e[1], 1e3 * e[2], 1e3 * e[3]);
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(e[k]));
    worst_view = std::max(worst_view, worst);
  }
  const std::vector<double> fused = boxErrors("both");
  ASSERT_EQ(fused.size(), 4u) << "fused box not found";
  std::printf("fused: box size errors %+.1f %+.1f %+.1f mm, centre %.1f mm\n", 1e3 * fused[0],
              1e3 * fused[1], 1e3 * fused[2], 1e3 * fused[3]);
  // kFusedSizeTol: under a pixel's footprint at 5 m (2 cm); each face is the median of
  // hundreds of points at 5 mm averaged noise, less what smoothing and mixed pixels leave.
  constexpr double kFusedSizeTol_m = 0.015;
  constexpr double kFusedCentreTol_m = 0.01;
  double worst_fused = 0.0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(fused[k]), kFusedSizeTol_m) << "edge " << k;
    worst_fused = std::max(worst_fused, std::abs(fused[k]));
  }
  EXPECT_LT(fused[3], kFusedCentreTol_m);
  EXPECT_LT(worst_fused, worst_view);
}

}  // namespace
