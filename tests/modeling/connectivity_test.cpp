// Pipe joints from fitted cylinders: inline, elbow and tee found; parallel, crossing and
// distant pipes not joined; runs are the connected components; valves (a body on a line).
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

Primitive ball(const std::string& id, const Eigen::Vector3d& centre, double r) {
  SpherePrimitive sphere;
  sphere.center_F = centre;
  sphere.radius_m = r;
  Primitive p;
  p.id = id;
  p.shape = sphere;
  return p;
}

// A valve body (r 12 cm) between two pieces of a 4" line (r 5.7 cm) along y, its stem above
// it: one valve with both pipes and the stem. A ball 1 m off the line, a ball on the line's
// far end with no part, and a tank-sized ball on a pipe end are no valves.
TEST(Valves, ABodyBetweenTwoPipesWithItsStemIsOneValve) {
  std::vector<Primitive> prims = {
      pipe("cyl-1", Eigen::Vector3d(4, -1.5, 1.2), Eigen::Vector3d(4, -0.16, 1.2), 0.057),
      pipe("cyl-2", Eigen::Vector3d(4, 0.17, 1.2), Eigen::Vector3d(4, 1.5, 1.2), 0.057),
      ball("sph-1", Eigen::Vector3d(4.004, 0.0, 1.201), 0.12),
      pipe("cyl-3", Eigen::Vector3d(4, 0, 1.3), Eigen::Vector3d(4, 0, 1.6), 0.02),  // the stem
      ball("sph-2", Eigen::Vector3d(4, 0, 2.5), 0.12),     // 1 m above: on no pipe
      ball("sph-3", Eigen::Vector3d(4, 1.65, 1.2), 0.10),  // the line's end, nothing on it
      pipe("cyl-4", Eigen::Vector3d(0, 3, 0), Eigen::Vector3d(0, 3, 1.0), 0.05),
      ball("sph-4", Eigen::Vector3d(0, 3, 1.5), 0.45),  // a tank on a nozzle: 9 radii
      plane("pl-1"),
  };
  const auto valves = findValves(prims);
  ASSERT_EQ(valves.size(), 1u);
  EXPECT_EQ(valves[0].body, "sph-1");
  EXPECT_EQ(valves[0].pipes, (std::vector<std::string>{"cyl-1", "cyl-2"}));
  EXPECT_EQ(valves[0].parts, (std::vector<std::string>{"cyl-3"}));
  EXPECT_NEAR((valves[0].p_F - Eigen::Vector3d(4.004, 0.0, 1.201)).norm(), 0.0, 1e-12);
}

// The stem (r 3 cm: it ends at the body like a pipe would) listed first: the line is still the
// pipes', and with one pipe the pipe is the widest cylinder ending at the body, the stem its
// part.
TEST(Valves, TheStemIsAPartWhateverTheOrder) {
  std::vector<Primitive> prims = {
      pipe("cyl-3", Eigen::Vector3d(4, 0, 1.32), Eigen::Vector3d(4, 0, 1.6), 0.03),  // the stem
      pipe("cyl-1", Eigen::Vector3d(4, -1.5, 1.2), Eigen::Vector3d(4, -0.16, 1.2), 0.057),
      pipe("cyl-2", Eigen::Vector3d(4, 0.17, 1.2), Eigen::Vector3d(4, 1.5, 1.2), 0.057),
      ball("sph-1", Eigen::Vector3d(4, 0, 1.2), 0.12),
  };
  auto valves = findValves(prims);
  ASSERT_EQ(valves.size(), 1u);
  EXPECT_EQ(valves[0].pipes, (std::vector<std::string>{"cyl-1", "cyl-2"}));
  EXPECT_EQ(valves[0].parts, (std::vector<std::string>{"cyl-3"}));
  prims.erase(prims.begin() + 2);  // one pipe left
  valves = findValves(prims);
  ASSERT_EQ(valves.size(), 1u);
  EXPECT_EQ(valves[0].pipes, (std::vector<std::string>{"cyl-1"}));
  EXPECT_EQ(valves[0].parts, (std::vector<std::string>{"cyl-3"}));
}

TEST(Valves, OnePipeAndAPartMakeAValveOnePipeAloneDoesNot) {
  std::vector<Primitive> prims = {
      pipe("cyl-1", Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 0.05),
      ball("sph-1", Eigen::Vector3d(1.12, 0, 0), 0.1),
  };
  EXPECT_TRUE(findValves(prims).empty());
  prims.push_back(
      pipe("cyl-2", Eigen::Vector3d(1.12, 0, 0.1), Eigen::Vector3d(1.12, 0, 0.4), 0.015));
  const auto valves = findValves(prims);
  ASSERT_EQ(valves.size(), 1u);
  EXPECT_EQ(valves[0].pipes, (std::vector<std::string>{"cyl-1"}));
  EXPECT_EQ(valves[0].parts, (std::vector<std::string>{"cyl-2"}));
}

TEST(Valves, BadParamsThrowWithTheValues) {
  ValveParams p;
  p.max_body_radii = 1.0;  // below min_body_radii 1.2
  try {
    findValves({}, p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 < min_body_radii < max_body_radii"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace artisan::modeling
