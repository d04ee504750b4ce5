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

namespace {

namespace fs = std::filesystem;

// Tolerances (2 cm noise per frame, 16 frames, 2 cm pixel spacing at 5 m).
constexpr double kSphereRadiusTol_m = 0.01;
constexpr double kSphereCentreTol_m = 0.03;
constexpr double kBoxSizeTol_m = 0.05;  // about two pixels: faces lose their edge pixels
constexpr double kBoxCentreTol_m = 0.04;

int run(const std::string& args) {
  const std::string cmd = std::string(ARTISAN_CLI) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Shapes, SphereAndControlBoxFoundAtTwoCentimetreNoise) {
  const fs::path dir =
      fs::temp_directory_path() / ("artisan_e2e_shapes_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string scene = std::string(ARTISAN_SOURCE_DIR) + "/tests/e2e/shapes.yaml";
  const std::string d = dir.string();
  ASSERT_EQ(run("scan " + scene + " --frames 16 --seed 1 --noise 0.02 -o " + d + " >/dev/null"), 0);
  ASSERT_EQ(run("model " + d + "/frame-*.pcd -o " + d + "/world.json >/dev/null"), 0);
  ASSERT_EQ(run("eval " + d + "/world.json --truth " + scene + " --labels " + d +
                "/frame-000-label.pgm --json > " + d + "/eval.json"),
            0);
  std::ifstream in(dir / "eval.json");
  const nlohmann::json report = nlohmann::json::parse(in);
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
  fs::remove_all(dir);
}

}  // namespace
