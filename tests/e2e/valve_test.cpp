// Issue 5/6 end to end, through the `artisan` binary: scan tests/e2e/valve.yaml (a 4" line,
// OD 11.4 cm, 4 m away, with a gate valve whose spherical body r 12 cm sits between its two
// pipes) at 2 cm noise, 16 frames; `artisan model`, `artisan eval --json`. Both pipes and the
// valve body must be found, the pipes as two cylinders (not one run through the body) joined
// inline in one pipe run, the valve recorded as a composite (its body and both pipes), and
// nothing else may pass for a cylinder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_chain.h"

namespace {

// Tolerances (2 cm noise per frame, 16 frames: 5 mm; 1.6 cm pixel spacing at 4 m).
constexpr double kPipeRadiusTol_m = 0.005;
constexpr double kBodyRadiusTol_m = 0.01;

TEST(Valve, FourInchLineAndItsValveBodyFoundAtTwoCentimetreNoise) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEval("valve.yaml", "valve", "--frames 16 --seed 1 --noise 0.02", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const nlohmann::json& report = chain.eval;
  for (const auto& c : report.at("cylinders")) {
    const std::string name = c.at("object").get<std::string>();
    if (name.rfind("pipe-", 0) != 0) continue;  // the stem (r 2 cm, 34 pixels) is not required
    // Each pipe is 7 pixels across: at low noise its planar facets are single pixel rows,
    // whose edges once failed every normal-continuity test (no normal of their own).
    ASSERT_TRUE(c.at("found").get<bool>()) << name << ": " << report.dump(1);
    const double err = c.at("radius_error_m").get<double>();
    std::printf("%s: radius error %+.1f mm, axis %.2f deg\n", name.c_str(), 1e3 * err,
                c.at("axis_angle_error_deg").get<double>());
    EXPECT_LT(std::abs(err), kPipeRadiusTol_m) << name;
  }
  EXPECT_TRUE(report.at("false_cylinders").empty()) << report["false_cylinders"].dump();
  ASSERT_EQ(report.at("spheres").size(), 1u);
  const auto& body = report["spheres"][0];
  ASSERT_TRUE(body.at("found").get<bool>()) << report.dump(1);
  EXPECT_LT(std::abs(body.at("radius_error_m").get<double>()), kBodyRadiusTol_m);
  // The world: two cylinders joined inline (through the body), one pipe run.
  std::ifstream in(chain.dir / "world.json");
  const nlohmann::json world = nlohmann::json::parse(in);
  ASSERT_TRUE(world.contains("joints")) << world.dump(1);
  int inline_joints = 0;
  for (const auto& j : world["joints"]) inline_joints += j.at("kind") == "inline";
  EXPECT_EQ(inline_joints, 1) << world["joints"].dump();
  // ... and one valve: the body with both pipes.
  ASSERT_TRUE(world.contains("valves")) << world.dump(1);
  ASSERT_EQ(world["valves"].size(), 1u);
  const auto& valve = world["valves"][0];
  EXPECT_EQ(valve.at("body").get<std::string>().rfind("sph-", 0), 0u) << valve.dump();
  EXPECT_EQ(valve.at("pipes").size(), 2u) << valve.dump();
}

}  // namespace
