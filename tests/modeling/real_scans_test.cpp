// Real organized scans from ../shared/real-scans (PCL's BSD data, see their PROVENANCE.md).
// Skipped when the shared folder is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <variant>

#include "artisan/common/pcd_io.h"
#include "artisan/modeling/reconstruct.h"

namespace artisan::modeling {
namespace {

const std::filesystem::path kRealScans = std::filesystem::path(ARTISAN_SHARED_DIR) / "real-scans";
constexpr double kDeg = std::numbers::pi / 180.0;

// PROVENANCE.md of pcl-table-mug-stereo: the published table plane and the mug's radius.
const Eigen::Vector3d kTableNormal = Eigen::Vector3d(-0.0161854, 0.837724, 0.545855).normalized();
const double kTableOffsetM = 0.528787 / Eigen::Vector3d(-0.0161854, 0.837724, 0.545855).norm();
constexpr double kMugRadiusM = 0.0395;
constexpr double kMugRadiusTolM = 0.004;     // the suggested score
constexpr double kMugAxisTolRad = 5 * kDeg;  // a mug stands upright on the table

void print(const ModelResult& r) {
  for (const Primitive& p : r.primitives) {
    if (const auto* c = std::get_if<CylinderPrimitive>(&p.shape)) {
      std::printf("  %s r=%.4f rq=%.4f axis=(%.3f %.3f %.3f) n=%zu rms=%.4f\n", p.id.c_str(),
                  c->radius_m, c->radius_quadric_m, c->axis_direction_F.x(),
                  c->axis_direction_F.y(), c->axis_direction_F.z(), p.point_count, p.fit_rms_m);
    } else if (const auto* pl = std::get_if<PlanePrimitive>(&p.shape)) {
      if (p.point_count > 2000) {
        std::printf("  %s n=(%.3f %.3f %.3f) d=%.4f n=%zu rms=%.4f\n", p.id.c_str(),
                    pl->normal_F.x(), pl->normal_F.y(), pl->normal_F.z(), pl->offset_m,
                    p.point_count, p.fit_rms_m);
      }
    }
  }
  for (const auto& t : r.timings) std::printf("  %s: %.0f ms\n", t.stage.c_str(), t.seconds * 1e3);
}

// Issue 5. Before the waviness estimate (modeling/waviness.h): table plane 2.96 deg off (its
// largest region 849 points), 12 cylinders, none of them the mug. With one waviness figure for
// the image (v = 0.79 sigma^2 per point, sigma 0.47 mm): the table one plane, the mug one
// cylinder, but 3 false cylinders (r 3.2-6.7 cm, 175-463 points) on the back wall at 2.0-2.2 m,
// whose correlated error relative to its noise is 7.0-8.7 sigma^2 (the table's: 0.16-0.61).
// With v per range band in the planar merge: the wall's planes come out whole (47.6k points)
// and no cylinder is found there; the table is one plane of 121.7k points, 0.02 deg off, offset
// 0.2 mm off; the mug one cylinder of 7962 points, r 0.0429 m (target 0.0395 +- 0.004), axis
// 0.75 deg from the table normal, its handle not a cylinder.
TEST(RealScans, TableAndMug) {
  const auto file = kRealScans / "pcl-table-mug-stereo" / "table_scene_mug_stereo_textured.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " absent";
  const ModelResult r = reconstruct({readPcd(file)}, {});
  std::printf("table-mug: sigma %.4f m, waviness %.3f sigma^2 per point (%zu block pairs)\n",
              r.sigma_m, r.waviness.excess_m2 / (r.sigma_m * r.sigma_m), r.waviness.pairs);
  print(r);
  const PlanePrimitive* table = nullptr;
  std::size_t table_points = 0;
  int n_cyl = 0;
  const CylinderPrimitive* mug = nullptr;
  for (const Primitive& p : r.primitives) {
    if (const auto* pl = std::get_if<PlanePrimitive>(&p.shape)) {
      if (std::abs(pl->normal_F.dot(kTableNormal)) > std::cos(3 * kDeg) &&
          p.point_count > table_points) {
        table = pl;
        table_points = p.point_count;
      }
    } else if (const auto* c = std::get_if<CylinderPrimitive>(&p.shape)) {
      ++n_cyl;
      mug = c;
    }
  }
  ASSERT_NE(table, nullptr) << "the table plane";
  EXPECT_LT(std::acos(std::min(1.0, std::abs(table->normal_F.dot(kTableNormal)))), 1 * kDeg);
  // n.p = offset with the normal towards the sensor; the published n.p + d = 0.
  const double offset = table->normal_F.dot(kTableNormal) > 0 ? table->offset_m : -table->offset_m;
  EXPECT_NEAR(offset, kTableOffsetM, 0.005) << "the suggested score: |delta d| < 5 mm";
  EXPECT_EQ(n_cyl, 1) << "one cylinder: the mug (its handle is not a pipe)";
  ASSERT_NE(mug, nullptr);
  EXPECT_NEAR(mug->radius_m, kMugRadiusM, kMugRadiusTolM);
  EXPECT_LT(std::acos(std::min(1.0, std::abs(mug->axis_direction_F.dot(table->normal_F)))),
            kMugAxisTolRad);
}

// Three real Kinect frames of a static floor scene with a laptop and a carton: no cylinder.
// It gave 37 while the noise came from window fits alone (0.8 mm: the Kinect's disparity steps
// are flat over any 9x9 window); the frames' own spread now floors it (3.0 mm). The last false
// one (r 4.0 cm) was the carton's rounded top edge: the fillet test of extractPrimitives
// rejects a cylinder tangent to a flat face with its axis behind that face.
TEST(RealScans, KinectFloorSequenceHasNoCylinder) {
  const auto dir = kRealScans / "pcl-kinect-floor-sequence";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " absent";
  std::vector<OrganizedScan> frames;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".pcd") frames.push_back(readPcd(e.path()));
  }
  ASSERT_EQ(frames.size(), 3u);
  const ModelResult r = reconstruct(frames, {});
  std::printf("floor sequence: sigma %.4f m\n", r.sigma_m);
  print(r);
  int n_cyl = 0;
  for (const Primitive& p : r.primitives)
    n_cyl += std::holds_alternative<CylinderPrimitive>(p.shape);
  EXPECT_EQ(n_cyl, 0) << "the scene has no cylinders";
}

}  // namespace
}  // namespace artisan::modeling
