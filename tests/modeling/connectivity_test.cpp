// Pipe joints from fitted cylinders: inline, elbow and tee found; parallel, crossing and
// distant pipes not joined; runs are the connected components.
#include "artisan/modeling/connectivity.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "artisan/common/error.h"

namespace artisan::modeling {
namespace {

/// A cylinder from `from` to `to` (extent measured from `from`), radius r.
Primitive pipe(const std::string& id, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
               double r) {
  CylinderPrimitive c;
  c.axis_point_F = from;
  c.axis_direction_F = (to - from).normalized();
  c.radius_m = r;
  c.extent_min_m = 0.0;
  c.extent_max_m = (to - from).norm();
  Primitive p;
  p.id = id;
  p.shape = c;
  return p;
}

Primitive plane(const std::string& id) {
  Primitive p;
  p.id = id;
  p.shape = PlanePrimitive{};
  return p;
}

TEST(PipeJoints, CollinearPiecesOfOnePipeAreInline) {
  // A 5 cm pipe along x, hidden behind a support between x = 2.0 and 2.15 m; the second
  // piece's axis runs the other way and is 1 cm off (fit noise).
  const auto joints = findPipeJoints({pipe("cyl-1", {0, 0, 1}, {2.0, 0, 1}, 0.05),
                                      pipe("cyl-2", {4, 0.01, 1}, {2.15, 0.01, 1}, 0.052)});
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_EQ(joints[0].kind, PipeJointKind::kInline);
  EXPECT_EQ(joints[0].a, "cyl-1");
  EXPECT_EQ(joints[0].b, "cyl-2");
  EXPECT_NEAR(joints[0].p_F.x(), 2.075, 1e-9);
  EXPECT_NEAR(joints[0].p_F.y(), 0.005, 1e-9);
}

TEST(PipeJoints, InlineNeedsSimilarRadiusSmallGapAndOneAxis) {
  const auto a = pipe("a", {0, 0, 0}, {2, 0, 0}, 0.05);
  EXPECT_TRUE(findPipeJoints({a, pipe("b", {2.5, 0, 0}, {4, 0, 0}, 0.08)}).empty())
      << "a reducer (radius ratio 1.6) is not a straight run";
  EXPECT_TRUE(findPipeJoints({a, pipe("b", {2.3, 0, 0}, {4, 0, 0}, 0.05)}).empty())
      << "a gap of 6 radii";
  EXPECT_TRUE(findPipeJoints({a, pipe("b", {2.1, 0.2, 0}, {4, 0.2, 0}, 0.05)}).empty())
      << "a parallel pipe 20 cm away";
  EXPECT_TRUE(findPipeJoints({a, pipe("b", {1.0, 0.0, 0.001}, {3, 0, 0.001}, 0.05)}).empty())
      << "overlapping extents: two fits of one pipe, not a joint";
}

TEST(PipeJoints, EndsMeetingAtAnAngleAreAnElbow) {
  // A 90-degree bend of radius 1.5 D = 0.15 m: the straight parts stop 0.15 m short of the
  // axes' meeting point at (1, 0, 0).
  const auto joints = findPipeJoints({pipe("run", {0, 0, 0}, {0.85, 0, 0}, 0.05),
                                      pipe("drop", {1, 0, -0.15}, {1, 0, -1.5}, 0.05)});
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_EQ(joints[0].kind, PipeJointKind::kElbow);
  EXPECT_LT((joints[0].p_F - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
}

TEST(PipeJoints, AnEndOnAnothersSideIsATeeWithTheBranchFirst) {
  // A 3 cm branch ending on the side of an 8 cm header: given header first, the branch is
  // still reported as `a`.
  const auto joints = findPipeJoints({pipe("header", {-2, 0, 0}, {2, 0, 0}, 0.08),
                                      pipe("branch", {0.3, 0.09, 0}, {0.3, 1.2, 0}, 0.03)});
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_EQ(joints[0].kind, PipeJointKind::kTee);
  EXPECT_EQ(joints[0].a, "branch");
  EXPECT_EQ(joints[0].b, "header");
  EXPECT_LT((joints[0].p_F - Eigen::Vector3d(0.3, 0, 0)).norm(), 1e-9);
}

TEST(PipeJoints, CrossingAndDistantPipesAreNotJoined) {
  const auto header = pipe("header", {-2, 0, 0}, {2, 0, 0}, 0.05);
  EXPECT_TRUE(findPipeJoints({header, pipe("x", {0, -1, 0.3}, {0, 1, 0.3}, 0.05)}).empty())
      << "passing 30 cm above";
  EXPECT_TRUE(findPipeJoints({header, pipe("x", {0, -1, 0.02}, {0, 1, 0.02}, 0.05)}).empty())
      << "crossing through the middle of both: neither ends there";
  EXPECT_TRUE(findPipeJoints({header, pipe("x", {3, 1, 0}, {3, 2, 0}, 0.05)}).empty())
      << "its end is 1 m from the header's axis";
}

TEST(PipeJoints, RunsAreConnectedComponentsAndOtherShapesAreIgnored) {
  const std::vector<Primitive> primitives{
      plane("pl-1"),
      pipe("c1", {0, 0, 0}, {2, 0, 0}, 0.05),
      pipe("c2", {2.1, 0, 0}, {4, 0, 0}, 0.05),
      pipe("c3", {4.15, 0, -0.15}, {4.15, 0, -2}, 0.05),  // elbow at the end of c2
      pipe("d1", {0, 5, 0}, {1, 5, 0}, 0.02),
      pipe("d2", {1.05, 5, 0}, {2, 5, 0}, 0.02),
      pipe("lonely", {0, 9, 0}, {1, 9, 0}, 0.05),
  };
  const auto joints = findPipeJoints(primitives);
  ASSERT_EQ(joints.size(), 3u);
  const auto runs = pipeRuns(joints);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0], (std::vector<std::string>{"c1", "c2", "c3"}));
  EXPECT_EQ(runs[1], (std::vector<std::string>{"d1", "d2"}));
  EXPECT_TRUE(pipeRuns({}).empty());
}

TEST(PipeJoints, BadParamsThrow) {
  PipeConnectivityParams p;
  p.max_radius_ratio = 0.5;
  EXPECT_THROW(findPipeJoints({}, p), Error);
  p = {};
  p.min_branch_angle_rad = 0.01;  // below the inline angle
  EXPECT_THROW(findPipeJoints({}, p), Error);
}

}  // namespace
}  // namespace artisan::modeling
