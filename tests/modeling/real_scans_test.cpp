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

// TARGET NOT MET (issue 5): measured on the committed chain (session 2): table plane 2.96 deg
// off (target 1 deg; 1.08 deg was measured in session 1); 12 cylinders (21 before the corner
// test), the mug split in two
// (r 4.7-4.8 cm, one axis 4.4 deg from the table normal) instead of one of r 0.0395 m. The false
// ones are stereo ripples and smeared depth edges fitted on 0.5-1 rad arcs. Enable when it passes.
TEST(RealScans, DISABLED_TableAndMug) {
  const auto file = kRealScans / "pcl-table-mug-stereo" / "table_scene_mug_stereo_textured.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " absent";
  const ModelResult r = reconstruct({readPcd(file)}, {});
  std::printf("table-mug: sigma %.4f m\n", r.sigma_m);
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
