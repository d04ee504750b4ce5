// Issue 6's torus segment end to end, through the `artisan` binary as a user runs it: scan
// tests/e2e/elbow.yaml (two 10 cm pipes joined by a 90 degree elbow of major radius 0.25 m,
// 5 m away) at 2 cm noise, 16 frames, `artisan model`, `artisan eval --json`: the elbow must be
// found within the tolerances below, joined to the pipe it continues, and nothing else may
// pass for a torus.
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

// Tolerances (2 cm noise per frame, 16 frames: 5 mm averaged; ~120 bend pixels). The fit's own
// 1-sigma on this scan is 1.6 mm (minor radius) and 1.2 cm (centre): about three sigmas (set
// before measuring). The major radius and the centre are the weak part: seeds 1-3 give -13,
// -10, -20 mm and 19, 12, 24 mm (the bend's pixels near the pipes are ambiguous between the
// two), so seed 3's major radius sits on this tolerance.
constexpr double kMinorRadiusTol_m = 0.006;
constexpr double kMajorRadiusTol_m = 0.02;
constexpr double kCentreTol_m = 0.03;
constexpr double kSweepTol_rad = 0.35;  // 20 degrees: the bend's far end is where the pipe
                                        // leaves the arc, which departs from it slowly

TEST(Elbow, TorusSegmentFoundAtTwoCentimetreNoise) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEval("elbow.yaml", "elbow", "--frames 16 --seed 1 --noise 0.02", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const nlohmann::json& report = chain.eval;
  const fs::path& dir = chain.dir;
  ASSERT_EQ(report.at("tori").size(), 1u);
  const auto& elbow = report["tori"][0];
  ASSERT_TRUE(elbow.at("found").get<bool>()) << report.dump(1);
  const double minor = elbow.at("minor_radius_error_m").get<double>();
  const double major = elbow.at("major_radius_error_m").get<double>();
  const double centre = elbow.at("center_offset_m").get<double>();
  const double sweep = elbow.at("sweep_error_rad").get<double>();
  std::printf(
      "elbow: minor radius error %+.1f mm, major radius error %+.1f mm, centre offset %.1f mm, "
      "sweep error %+.1f deg\n",
      1000 * minor, 1000 * major, 1000 * centre, sweep * 180 / M_PI);
  EXPECT_LT(std::abs(minor), kMinorRadiusTol_m);
  EXPECT_LT(std::abs(major), kMajorRadiusTol_m);
  EXPECT_LT(centre, kCentreTol_m);
  EXPECT_LT(std::abs(sweep), kSweepTol_rad);
  EXPECT_TRUE(report.at("false_tori").empty()) << report["false_tori"].dump();
  // The elbow names the pipe it continues: the vertical pipe's cylinder.
  std::ifstream win(dir / "world.json");
  const nlohmann::json world = nlohmann::json::parse(win);
  std::string vertical_id;
  for (const auto& row : report.at("cylinders")) {
    if (row.at("object") == "pipe-vertical" && row.value("found", false)) {
      vertical_id = row.at("primitive").get<std::string>();
    }
  }
  for (const auto& p : world.at("primitives")) {
    if (p.at("type") != "torus_segment") continue;
    ASSERT_TRUE(p.contains("joins")) << p.dump();
    if (!vertical_id.empty()) {
      bool joined = false;
      for (const auto& id : p["joins"]) joined = joined || id == vertical_id;
      EXPECT_TRUE(joined) << p.dump() << " does not join " << vertical_id;
    }
  }
}

// The same elbow without its pipes (tests/e2e/bend.yaml): a region that is all bend, which a
// cylinder fits along the bend's chord (r 0.15-0.16 m for the 0.1 m tube). Measured (seeds
// 1-8, 2 cm, 16 frames): with `--no-bent-cylinders` 4 false cylinders and no torus; by default
// the bend is a torus on seeds 1, 3 and 8 (tube -3.6..+1.5 mm; bend radius -5..+51 mm: seed 3
// fits 0.30 m, its bend seen over 64 degrees), an unclassified quadric on seed 6 (its torus has
// R / r 5.2 > 4, its halves bend apart) and on the other four no cylinder is found at all.
// Asserted: at least 3 tori, each tube within 6 mm (kMinorRadiusTol_m) and its bend radius
// within 6 cm; no false cylinder; no false torus.
TEST(Elbow, ALoneBendIsATorusNotACylinder) {
  constexpr double kLoneMajorRadiusTol_m = 0.06;
  int tori = 0, false_cylinders = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    artisan::e2e::ChainRun chain;
    artisan::e2e::scanModelEval("bend.yaml", "bend" + std::to_string(seed),
                                "--frames 16 --noise 0.02 --seed " + std::to_string(seed), chain);
    ASSERT_FALSE(chain.eval.is_null());
    const nlohmann::json& report = chain.eval;
    ASSERT_EQ(report.at("tori").size(), 1u);
    EXPECT_TRUE(report.at("false_tori").empty()) << "seed " << seed << ": " << report["false_tori"];
    false_cylinders += static_cast<int>(report.at("false_cylinders").size());
    const auto& bend = report["tori"][0];
    if (!bend.at("found").get<bool>()) continue;
    ++tori;
    const double minor = bend.at("minor_radius_error_m").get<double>();
    const double major = bend.at("major_radius_error_m").get<double>();
    std::printf("seed %d: torus, minor radius error %+.1f mm, major %+.1f mm\n", seed, 1000 * minor,
                1000 * major);
    EXPECT_LT(std::abs(minor), kMinorRadiusTol_m) << "seed " << seed;
    EXPECT_LT(std::abs(major), kLoneMajorRadiusTol_m) << "seed " << seed;
  }
  std::printf("lone bend, seeds 1-8: %d tori, %d false cylinders\n", tori, false_cylinders);
  EXPECT_GE(tori, 3);
  EXPECT_EQ(false_cylinders, 0);
}

}  // namespace

// The lone bend of seed 3 with --strip-joins: the quadric stage leaves it in three regions, the
// joined strips (82 points) and the rest (86) each become a torus of the one elbow, and
// mergeDuplicateTori fits them as one (measured: tube +1.1 mm, bend radius -4.5 mm; the 86
// points alone gave +39 mm). Asserted: one torus, found within the tolerances above, no
// false torus or cylinder, and the elbow one region of the segmentation (Hoover correct).
TEST(Elbow, OneElbowInTwoRegionsIsOneTorus) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEvalScene(std::string(ARTISAN_SOURCE_DIR) + "/tests/e2e/bend.yaml",
                                   "bend_merge", "--frames 16 --noise 0.02 --seed 3",
                                   "--strip-joins --segmentation {dir}/seg.pgm",
                                   "--segmentation {dir}/seg.pgm", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const nlohmann::json& report = chain.eval;
  ASSERT_EQ(report.at("tori").size(), 1u);
  const auto& bend = report["tori"][0];
  ASSERT_TRUE(bend.at("found").get<bool>());
  EXPECT_LT(std::abs(bend.at("minor_radius_error_m").get<double>()), kMinorRadiusTol_m);
  EXPECT_LT(std::abs(bend.at("major_radius_error_m").get<double>()), 0.06);
  EXPECT_TRUE(report.at("false_tori").empty()) << report["false_tori"];
  EXPECT_TRUE(report.at("false_cylinders").empty()) << report["false_cylinders"];
  std::ifstream in(chain.dir / "world.json");
  const nlohmann::json world = nlohmann::json::parse(in);
  int tori = 0;
  for (const auto& p : world.at("primitives")) tori += p.at("type") == "torus_segment";
  EXPECT_EQ(tori, 1);
  EXPECT_EQ(report.at("hoover").at("correct").get<int>(),
            report.at("hoover").at("truth_regions").get<int>());
}
