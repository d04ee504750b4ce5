// Cylinders and planes of one object: the association tests and the merges of one view's pieces.
#include "artisan/modeling/association.h"

#include <gtest/gtest.h>

#include <variant>

#include "artisan/common/error.h"
#include "artisan/modeling/reconstruct.h"
#include "synthetic_scan.h"

namespace artisan::modeling {
namespace {

Primitive cylinder(const std::string& id, int region, const Eigen::Vector3d& point,
                   const Eigen::Vector3d& dir, double radius_m, double t0, double t1,
                   std::size_t points) {
  CylinderPrimitive c;
  c.axis_point_F = point;
  c.axis_direction_F = dir.normalized();
  c.radius_m = radius_m;
  c.extent_min_m = t0;
  c.extent_max_m = t1;
  Primitive p;
  p.id = id;
  p.shape = c;
  p.region = region;
  p.point_count = points;
  return p;
}

TEST(SplitCylinders, PiecesOfOnePipeMergeAndTheirRegionsJoin) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  std::vector<Primitive> prims = {
      // One 10 cm pipe seen in two pieces 20 cm apart (a support in front), the far piece
      // fitted with its axis reversed and 1 cm off.
      cylinder("cyl-1", 0, Eigen::Vector3d(5, 0, 0), z, 0.100, 0.0, 1.0, 300),
      cylinder("cyl-2", 1, Eigen::Vector3d(5.01, 0, 2.0), -z, 0.104, 0.0, 0.8, 100),
      // A parallel pipe of the same radius 0.5 m away, and a thinner one on the same axis.
      cylinder("cyl-3", 2, Eigen::Vector3d(5, 0.5, 0), z, 0.100, 0.0, 1.0, 200),
      cylinder("cyl-4", 3, Eigen::Vector3d(5, 0, 3.0), z, 0.040, 0.0, 1.0, 200),
  };
  std::vector<int> labels = {0, 1, 1, 2, 3, -1};
  std::vector<std::size_t> new_index;
  const auto merges = mergeSplitCylinders(prims, labels, {}, &new_index);
  EXPECT_EQ(new_index, (std::vector<std::size_t>{0, 0, 1, 2}));
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].kept_id, "cyl-1");
  EXPECT_EQ(merges[0].absorbed_ids, (std::vector<std::string>{"cyl-1", "cyl-2"}));
  ASSERT_EQ(prims.size(), 3u);
  const auto& c = std::get<CylinderPrimitive>(prims[0].shape);
  EXPECT_EQ(prims[0].point_count, 400u);
  EXPECT_NEAR(c.radius_m, (0.100 * 300 + 0.104 * 100) / 400, 1e-12);
  EXPECT_NEAR(c.extent_min_m, 0.0, 1e-12);
  EXPECT_NEAR(c.extent_max_m, 2.0, 1e-12);  // the far piece ran from z 2.0 down to 1.2
  EXPECT_EQ(prims[1].id, "cyl-2");          // renumbered
  EXPECT_EQ(prims[2].id, "cyl-3");
  EXPECT_EQ(labels, (std::vector<int>{0, 0, 0, 2, 3, -1}));
}

// Generated cell 1 with --trimmed-refit (session 12): tank-1's foot and some floor came out as a
// second cylinder, r 0.547 m on 126 points, 9 cm off the tank's axis (r 0.460 m, 610 points)
// and within its extent. Its radius differs by more than the coaxial test's 3 cm, but it lies
// inside the tank's volume: it joins the tank, whose radius it does not move. A pipe of
// another size inside the tank's extent but outside its volume, and a thin pipe inside a large
// one's volume (radii beyond the ratio), stay.
TEST(SplitCylinders, APieceInsideAnotherCylindersVolumeJoinsIt) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  std::vector<Primitive> prims = {
      cylinder("cyl-1", 0, Eigen::Vector3d(1.28, 1.19, 0.91), z, 0.460, -0.92, 1.02, 610),
      cylinder("cyl-2", 1, Eigen::Vector3d(1.29, 1.28, 0.91), -z, 0.547, -0.92, 1.46, 126),
      cylinder("cyl-3", 2, Eigen::Vector3d(1.28, 1.80, 0.91), z, 0.100, -0.5, 0.5, 200),
      cylinder("cyl-4", 3, Eigen::Vector3d(4.0, 0.0, 1.0), z, 1.200, -1.0, 1.0, 900),
      cylinder("cyl-5", 4, Eigen::Vector3d(4.3, 0.0, 1.0), z, 0.080, -0.5, 0.5, 300),
  };
  std::vector<int> labels = {0, 1, 2, 3, 4};
  const auto merges = mergeSplitCylinders(prims, labels, {});
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].absorbed_ids, (std::vector<std::string>{"cyl-1", "cyl-2"}));
  ASSERT_EQ(prims.size(), 4u);
  const auto& tank = std::get<CylinderPrimitive>(prims[0].shape);
  EXPECT_DOUBLE_EQ(tank.radius_m, 0.460);
  EXPECT_EQ(prims[0].point_count, 736u);
  EXPECT_NEAR(tank.extent_min_m, -0.92, 1e-12);  // nor its extent
  EXPECT_NEAR(tank.extent_max_m, 1.02, 1e-12);
  EXPECT_EQ(labels, (std::vector<int>{0, 0, 2, 3, 4}));
  // Off: two cylinders again.
  std::vector<Primitive> again = {prims[0]};
  again.push_back(
      cylinder("cyl-2", 1, Eigen::Vector3d(1.29, 1.28, 0.91), -z, 0.547, -0.92, 1.46, 126));
  std::vector<int> labels2 = {0, 1};
  CylinderAssociationParams off;
  off.max_nested_radius_ratio = 0.0;
  EXPECT_TRUE(mergeSplitCylinders(again, labels2, off).empty());
}

TEST(SplitCylinders, BadParamsThrowWithTheValue) {
  std::vector<Primitive> prims;
  std::vector<int> labels;
  CylinderAssociationParams p;
  p.max_extent_gap_m = -1;
  try {
    mergeSplitCylinders(prims, labels, p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_extent_gap_m must be >= 0, got -1"),
              std::string::npos)
        << e.what();
  }
  CylinderAssociationParams q;
  q.max_see_through_fraction = 1.5;
  try {
    mergeSplitCylinders(prims, labels, q);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_see_through_fraction must be in [0, 1), got 1.5"),
              std::string::npos)
        << e.what();
  }
}

// A vertical tank (r 40 cm) with a pipe (r 5 cm) across its front, 6 m away, 2 cm noise, 16
// frames: the pipe cuts the tank's surface into an upper and a lower region. One tank comes
// out, refit on both; without the merge it is two cylinders.
TEST(SplitCylinders, TankBehindAPipeIsOneCylinder) {
  testing::Scene scene;
  const double tank_r = 0.40;
  scene.cylinders.push_back({Eigen::Vector3d(6.0, 0, -1.2), Eigen::Vector3d::UnitZ(), tank_r, 2.4});
  scene.cylinders.push_back({Eigen::Vector3d(5.2, -1.5, 0.0), Eigen::Vector3d::UnitY(), 0.05, 3.0});
  scene.rectangles.push_back(
      {Eigen::Vector3d(8, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 3.0, 3.0});
  testing::SphericalScanner s;
  s.width = s.height = 128;
  s.fov_h_rad = s.fov_v_rad = 30 * 3.14159265358979323846 / 180;
  s.sigma_m = 0.02;
  s.X_FS = testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  const auto frames = testing::scanFrames(scene, s, 16, 31);
  const auto tanks = [&](const ModelResult& r) {
    std::vector<const CylinderPrimitive*> out;
    for (const Primitive& p : r.primitives) {
      const auto* c = std::get_if<CylinderPrimitive>(&p.shape);
      if (c != nullptr && std::abs(c->radius_m - tank_r) < 0.05) out.push_back(c);
    }
    return out;
  };
  ReconstructionParams off;
  off.merge_split_cylinders = false;
  const ModelResult split = reconstruct(frames, off);
  const ModelResult merged = reconstruct(frames, {});
  std::printf("tank pieces without the merge: %zu, with: %zu; merges %zu\n", tanks(split).size(),
              tanks(merged).size(), merged.split_cylinder_merges.size());
  ASSERT_GE(tanks(split).size(), 2u) << "the scene must split the tank, or it tests nothing";
  const auto one = tanks(merged);
  ASSERT_EQ(one.size(), 1u);
  // The merged tank spans both pieces: from below the pipe to above it.
  EXPECT_LT(one[0]->extent_max_m - one[0]->extent_min_m, 2.4 + 0.1);
  EXPECT_GT(one[0]->extent_max_m - one[0]->extent_min_m, 1.5);
  EXPECT_NEAR(one[0]->radius_m, tank_r, 0.01);
}

// One 10 cm pipe along y, 5 m in front of the sensor, seen in two pieces 1 m apart (beyond the
// fixed 0.3 m gap). Behind a post standing in the gap, the view hides it: one pipe. With the
// gap open onto a wall 3 m behind the pipe, the rays through it see the wall: two pipes.
TEST(SplitCylinders, PiecesFartherApartJoinOnlyWhereTheViewHidesTheGap) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const double r = 0.1;
  const auto pieces = [&] {
    return std::vector<Primitive>{
        cylinder("cyl-1", 0, Eigen::Vector3d(5, -1.0, 0), y, r, -0.5, 0.5, 300),
        cylinder("cyl-2", 1, Eigen::Vector3d(5.005, 1.0, 0), y, 0.102, -0.5, 0.5, 280),
    };
  };
  const auto view = [&](bool post_in_gap) {
    GridMesh mesh;
    mesh.width = 121;
    mesh.height = 21;
    mesh.sigma_m = mesh.vertex_sigma_m = 0.01;
    for (int row = 0; row < mesh.height; ++row) {
      for (int col = 0; col < mesh.width; ++col) {
        const double az = (col - 60) * 0.005, el = (row - 10) * 0.004;
        const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        // The pipe's near surface where the ray meets it (axis x = 5, z = 0, along y).
        const double a = u.x() * u.x() + u.z() * u.z(), b = -2 * 5 * u.x(), c = 25 - r * r;
        const double disc = b * b - 4 * a * c;
        double t = 8.0 / u.x();  // the wall
        if (post_in_gap && std::abs(4.0 / u.x() * u.y()) < 0.45) t = 4.0 / u.x();
        if (disc >= 0) {
          const double t_pipe = (-b - std::sqrt(disc)) / (2 * a);
          const double y_hit = t_pipe * u.y();
          const bool on_piece = std::abs(y_hit) >= 0.5 && std::abs(y_hit) <= 1.5;
          if (on_piece && t_pipe < t) t = t_pipe;
          if (post_in_gap && t_pipe < t) t = t_pipe;  // the pipe runs on behind the post
        }
        mesh.p_FP.push_back(t * u);
      }
    }
    return mesh;
  };
  std::vector<int> labels = {0, 1};
  {
    auto prims = pieces();
    EXPECT_TRUE(mergeSplitCylinders(prims, labels, {}).empty()) << "without a view: 1 m > 0.3 m";
  }
  {
    auto prims = pieces();
    const GridMesh hidden = view(true);
    const auto merges = mergeSplitCylinders(prims, labels, {}, nullptr, &hidden);
    ASSERT_EQ(merges.size(), 1u) << "the post hides the gap";
    ASSERT_EQ(prims.size(), 1u);
    const auto& c = std::get<CylinderPrimitive>(prims[0].shape);
    EXPECT_NEAR(c.extent_max_m - c.extent_min_m, 3.0, 0.02);
  }
  {
    auto prims = pieces();
    const GridMesh open = view(false);
    EXPECT_TRUE(mergeSplitCylinders(prims, labels, {}, nullptr, &open).empty())
        << "the wall seen through the gap";
    EXPECT_EQ(prims.size(), 2u);
  }
}

// Planes: a wall 6 m away, cut in two by a vertical pipe 1 m in front of it; and two coplanar
// panels 5 m away with a 0.6 m gap between them through which a wall 2 m farther shows.
testing::SphericalScanner planeScanner() {
  testing::SphericalScanner s;
  s.width = s.height = 128;
  s.fov_h_rad = s.fov_v_rad = 30 * 3.14159265358979323846 / 180;
  s.sigma_m = 0.02;
  s.X_FS = testing::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  return s;
}

std::vector<std::pair<const Primitive*, const PlanePrimitive*>> planesFacing(const ModelResult& r,
                                                                             double offset_m) {
  std::vector<std::pair<const Primitive*, const PlanePrimitive*>> out;
  for (const Primitive& p : r.primitives) {
    const auto* pl = std::get_if<PlanePrimitive>(&p.shape);
    if (pl != nullptr && pl->normal_F.x() < -0.99 && std::abs(pl->offset_m - offset_m) < 0.05 &&
        p.point_count >= 100) {
      out.emplace_back(&p, pl);
    }
  }
  return out;
}

TEST(CoplanarPlanes, WallBehindAPipeIsOnePlane) {
  testing::Scene scene;
  scene.rectangles.push_back(
      {Eigen::Vector3d(6, 0, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 2.0, 2.0});
  scene.cylinders.push_back({Eigen::Vector3d(5, 0, -2), Eigen::Vector3d::UnitZ(), 0.1, 4.0});
  const auto frames = testing::scanFrames(scene, planeScanner(), 16, 41);
  ReconstructionParams off;
  off.merge_coplanar_planes = false;
  const ModelResult split = reconstruct(frames, off);
  const ModelResult merged = reconstruct(frames, {});
  const auto pieces = planesFacing(split, -6.0);
  const auto one = planesFacing(merged, -6.0);
  std::printf("wall planes without the merge: %zu, with: %zu\n", pieces.size(), one.size());
  ASSERT_GE(pieces.size(), 2u) << "the pipe must split the wall, or this tests nothing";
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(merged.coplanar_plane_merges.size(), 1u);
  EXPECT_EQ(merged.coplanar_plane_merges[0].see_through_rays, 0u);
  EXPECT_GT(merged.coplanar_plane_merges[0].gap_rays, 100u) << "the pipe's rays lie between";
  std::size_t piece_points = 0;
  for (const auto& pc : pieces) piece_points += pc.first->point_count;
  // The merged plane counts the pieces' inliers (within 3 vertex sigmas of their planes).
  EXPECT_LE(one[0].first->point_count, piece_points);
  EXPECT_GE(one[0].first->point_count, 0.98 * piece_points);
  // The plane targets: normal within 1 degree, offset within 1 cm.
  EXPECT_LT(std::acos(std::min(1.0, -one[0].second->normal_F.x())), 3.14159265358979323846 / 180);
  EXPECT_NEAR(one[0].second->offset_m, -6.0, 0.01);
  // The outline spans both pieces: across the pipe, about the wall's visible width.
  double y_min = 1e9, y_max = -1e9;
  for (const Eigen::Vector3d& b : one[0].second->boundary_F) {
    y_min = std::min(y_min, b.y());
    y_max = std::max(y_max, b.y());
  }
  EXPECT_LT(y_min, -1.0);
  EXPECT_GT(y_max, 1.0);
  // Both pieces' pixels carry the merged plane's region.
  const int region = one[0].first->region;
  std::size_t labelled = 0;
  for (int label : merged.quadric_labels) labelled += label == region ? 1 : 0;
  EXPECT_EQ(labelled, piece_points);
}

TEST(CoplanarPlanes, PanelsWithAGapOntoAFartherWallStayTwo) {
  testing::Scene scene;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  scene.rectangles.push_back({Eigen::Vector3d(5, -0.8, 0), y, z, 0.5, 1.0});
  scene.rectangles.push_back({Eigen::Vector3d(5, 0.8, 0), y, z, 0.5, 1.0});
  scene.rectangles.push_back({Eigen::Vector3d(7, 0, 0), y, z, 3.0, 3.0});
  const auto frames = testing::scanFrames(scene, planeScanner(), 16, 43);
  const ModelResult r = reconstruct(frames, {});
  const auto panels = planesFacing(r, -5.0);
  EXPECT_EQ(panels.size(), 2u) << "the far wall seen between them";
  EXPECT_TRUE(r.coplanar_plane_merges.empty());
  // The same panels with a post standing in front of the gap: the view hides it, one surface.
  scene.rectangles.push_back({Eigen::Vector3d(4, 0, 0), y, z, 0.3, 2.0});
  const ModelResult hidden = reconstruct(testing::scanFrames(scene, planeScanner(), 16, 43), {});
  EXPECT_EQ(planesFacing(hidden, -5.0).size(), 1u);
}

// A wall 5 m away on a 40 x 30 grid: a strip of it segmented as a quadric of its own (with
// one pixel 10 cm off the wall), and a patch 10 cm in front of it that is a cylinder's region.
// The plane takes the strip's pixels back (not the one off it, not the cylinder's), the
// strip's quadric is removed, the cylinder is left alone.
TEST(PlaneFragments, PixelsOnAPlaneGoBackToIt) {
  GridMesh mesh;
  mesh.width = 40;
  mesh.height = 30;
  mesh.sigma_m = 0.01;
  mesh.vertex_sigma_m = 0.005;
  std::vector<int> labels;
  const std::size_t off_wall = 20 * 40 + 12;  // row 20, column 12: in the strip
  for (int row = 0; row < mesh.height; ++row) {
    for (int col = 0; col < mesh.width; ++col) {
      const double az = (col - 20) * 0.004, el = (row - 15) * 0.004;
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const bool patch = col >= 30 && row >= 10 && row < 20;
      const bool strip = col >= 10 && col < 14;
      double x = 5.0;
      if (patch) x = 4.9;
      if (mesh.index(row, col) == off_wall) x = 4.9;
      mesh.p_FP.push_back(x / u.x() * u);
      labels.push_back(patch ? 2 : (strip ? 1 : 0));
    }
  }
  mesh.links.assign(mesh.size(), 0);
  for (int row = 0; row < mesh.height; ++row) {
    for (int col = 0; col < mesh.width; ++col) {
      for (int k = 0; k < 8; ++k) {
        const int r = row + kMeshDr[k], c = col + kMeshDc[k];
        if (r >= 0 && r < mesh.height && c >= 0 && c < mesh.width)
          mesh.links[mesh.index(row, col)] |= static_cast<std::uint8_t>(1U << k);
      }
    }
  }
  PlanePrimitive wall;
  wall.normal_F = -Eigen::Vector3d::UnitX();
  wall.offset_m = -5.0;
  std::size_t wall_pixels = 0, strip_pixels = 0;
  for (int l : labels) {
    wall_pixels += l == 0 ? 1 : 0;
    strip_pixels += l == 1 ? 1 : 0;
  }
  std::vector<Primitive> prims(3);
  prims[0].id = "pl-1";
  prims[0].shape = wall;
  prims[0].region = 0;
  prims[0].point_count = wall_pixels;
  prims[1].id = "quad-1";
  prims[1].shape = QuadricPrimitive{};
  prims[1].region = 1;
  prims[1].point_count = strip_pixels;
  prims[2] = cylinder("cyl-1", 2, Eigen::Vector3d(5.0, 0.05, 0), Eigen::Vector3d::UnitZ(), 0.1,
                      -0.02, 0.02, 100);
  const auto report = absorbPlaneFragments(prims, labels, mesh, {});
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].plane_id, "pl-1");
  EXPECT_EQ(report[0].region, 1);
  EXPECT_EQ(report[0].primitive_id, "quad-1");
  EXPECT_EQ(report[0].pixels, strip_pixels - 1);
  ASSERT_EQ(prims.size(), 2u) << "the strip's quadric is gone";
  EXPECT_EQ(prims[0].id, "pl-1");
  EXPECT_EQ(prims[0].point_count, wall_pixels + strip_pixels - 1);
  EXPECT_EQ(prims[1].id, "cyl-1");
  EXPECT_EQ(labels[off_wall], 1) << "the pixel off the wall keeps its label";
  std::size_t cylinder_pixels = 0;
  for (int l : labels) cylinder_pixels += l == 2 ? 1 : 0;
  EXPECT_EQ(cylinder_pixels, 100u);
  FragmentParams bad;
  bad.gate_vertex_sigma = 0;
  EXPECT_THROW(absorbPlaneFragments(prims, labels, mesh, bad), Error);
  bad = {};
  bad.min_remaining_fraction = 2;
  EXPECT_THROW(absorbPlaneFragments(prims, labels, mesh, bad), Error);
}

TEST(CoplanarPlanes, BadParamsThrowWithTheValue) {
  std::vector<Primitive> prims;
  std::vector<int> labels;
  GridMesh mesh;
  PlaneAssociationParams p;
  p.max_see_through_fraction = 1.5;
  try {
    mergeCoplanarPlanes(prims, labels, mesh, p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  p = {};
  p.max_normal_angle_rad = 0;
  EXPECT_THROW(mergeCoplanarPlanes(prims, labels, mesh, p), Error);
  labels = {0, 1, 2};
  EXPECT_THROW(mergeCoplanarPlanes(prims, labels, mesh, {}), Error) << "labels of another size";
}

}  // namespace
}  // namespace artisan::modeling
