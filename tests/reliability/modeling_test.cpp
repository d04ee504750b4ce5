// Hostile scans through the modeling chain (modeling/reconstruct.h): empty, all dropped out,
// NaN/inf, collinear, absurd coordinates, a single plane, bad ROIs. The chain returns no
// primitive rather than a wrong one, never a NaN parameter, and bad input is an artisan::Error.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/reconstruct.h"
#include "hostile.h"

namespace artisan::reliability {
namespace {

using modeling::CylinderPrimitive;
using modeling::ModelResult;
using modeling::PlanePrimitive;
using modeling::Primitive;
using modeling::ReconstructionParams;

constexpr int kSize = 64;  // pixels per side: small enough for the sanitizer build

/// Every number a primitive reports is finite (sigmas may be NaN = unknown by contract).
void expectFinite(const Primitive& p, const std::string& description) {
  EXPECT_TRUE(std::isfinite(p.fit_rms_m)) << description << " " << p.id;
  if (const auto* c = std::get_if<CylinderPrimitive>(&p.shape)) {
    EXPECT_TRUE(std::isfinite(c->radius_m) && c->radius_m > 0) << description << " " << p.id;
    EXPECT_TRUE(c->axis_point_F.allFinite() && c->axis_direction_F.allFinite())
        << description << " " << p.id;
    EXPECT_TRUE(std::isfinite(c->extent_min_m) && std::isfinite(c->extent_max_m))
        << description << " " << p.id;
  } else if (const auto* pl = std::get_if<PlanePrimitive>(&p.shape)) {
    EXPECT_TRUE(pl->normal_F.allFinite() && std::isfinite(pl->offset_m))
        << description << " " << p.id;
    for (const auto& q : pl->boundary_F) EXPECT_TRUE(q.allFinite()) << description << " " << p.id;
  }
}

ModelResult run(const OrganizedScan& scan, const std::string& description,
                const ReconstructionParams& params = {}) {
  SCOPED_TRACE(description);
  ModelResult result = modeling::reconstruct({scan}, params);
  for (const Primitive& p : result.primitives) expectFinite(p, description);
  EXPECT_TRUE(std::isfinite(result.sigma_m)) << description;
  return result;
}

TEST(HostileScan, AllDropoutScanGivesNoPrimitives) {
  const ModelResult result = run(OrganizedScan::empty(kSize, kSize), "all dropout");
  EXPECT_TRUE(result.primitives.empty());
}

TEST(HostileScan, NearlyAllDropoutGivesNoPrimitives) {
  // Three isolated returns: nothing to fit.
  const OrganizedScan scan = wallScan(kSize, 0.01, 1, [](int r, int c) {
    return (r == 5 && c == 5) || (r == 30 && c == 40) || (r == 60 && c == 2);
  });
  EXPECT_TRUE(run(scan, "three returns").primitives.empty());
}

TEST(HostileScan, CollinearPointsGiveNoPrimitives) {
  // Only one image row returns: the points lie on a line in the wall.
  const OrganizedScan scan = wallScan(kSize, 0.0, 2, [](int r, int) { return r == kSize / 2; });
  EXPECT_TRUE(run(scan, "one row").primitives.empty());
  const OrganizedScan column = wallScan(kSize, 0.0, 2, [](int, int c) { return c == 7; });
  EXPECT_TRUE(run(column, "one column").primitives.empty());
}

TEST(HostileScan, NanAndInfinitePointsAreIgnored) {
  OrganizedScan scan = wallScan(kSize, 0.01, 3);
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < scan.size(); i += 7) scan.p_FP[i].x() = inf;
  for (std::size_t i = 3; i < scan.size(); i += 11) scan.p_FP[i].y() = std::nanf("");
  for (std::size_t i = 5; i < scan.size(); i += 13) scan.intensity[i] = -inf;
  run(scan, "nan and inf sprinkled");
}

TEST(HostileScan, AbsurdCoordinatesGiveNoNaN) {
  // Far beyond any sensor's range, but finite float32.
  OrganizedScan scan = wallScan(kSize, 0.01, 4);
  for (auto& p : scan.p_FP) p *= 1e30f;
  run(scan, "1e30 m");
  OrganizedScan tiny = wallScan(kSize, 0.0, 4);
  for (auto& p : tiny.p_FP) p *= 1e-30f;
  run(tiny, "1e-30 m");
}

TEST(HostileScan, ASinglePlaneIsOnePlaneAndNoCylinder) {
  const ModelResult result = run(wallScan(kSize, 0.01, 5), "single wall");
  int planes = 0;
  for (const Primitive& p : result.primitives) {
    EXPECT_FALSE(std::holds_alternative<CylinderPrimitive>(p.shape)) << p.id;
    if (const auto* plane = std::get_if<PlanePrimitive>(&p.shape)) {
      ++planes;
      // The wall x = 5 m; the normal points back at the sensor.
      constexpr double kNormalTol = 0.01;  // 1 cm noise over a 3.6 m wide wall
      EXPECT_NEAR(std::abs(plane->normal_F.x()), 1.0, kNormalTol);
      EXPECT_NEAR(std::abs(plane->offset_m), 5.0, 0.02);
    }
  }
  EXPECT_EQ(planes, 1);
}

TEST(HostileScan, EmptyAndMismatchedInputIsAnError) {
  EXPECT_THROW((void)modeling::reconstruct({}, {}), Error);
  OrganizedScan zero;  // 0 x 0
  EXPECT_THROW((void)modeling::reconstruct({zero}, {}), Error);
  OrganizedScan inconsistent = OrganizedScan::empty(4, 4);
  inconsistent.p_FP.resize(3);  // arrays that do not match width x height
  EXPECT_THROW((void)modeling::reconstruct({inconsistent}, {}), Error);
  EXPECT_THROW((void)modeling::reconstruct({wallScan(8, 0, 1), wallScan(9, 0, 1)}, {}), Error);
}

TEST(HostileScan, RoiOutsideTheImageIsAClearError) {
  struct Case {
    const char* description;
    modeling::RoiParams roi;
  };
  const Case cases[] = {
      {"rows past the bottom", {0, 0, kSize + 1, -1}},
      {"columns past the right", {0, 0, -1, kSize + 10}},
      {"negative corner", {-1, 0, -1, -1}},
      {"empty", {10, 10, 10, 20}},
      {"inverted", {20, 20, 10, 30}},
      {"entirely outside", {1000, 1000, 2000, 2000}},
  };
  const OrganizedScan scan = wallScan(kSize, 0.01, 6);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    ReconstructionParams params;
    params.roi = c.roi;
    try {
      (void)modeling::reconstruct({scan}, params);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("region of interest"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace artisan::reliability
