#include "artisan/planning/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "artisan/common/error.h"

namespace artisan::planning {
namespace {

// FK composes a handful of rotations in double precision.
constexpr double kFkTol_m = 1e-12;

std::string robotFile(const std::string& name) {
  return std::string(ARTISAN_SOURCE_DIR) + "/robots/" + name;
}

std::string expectThrowMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no artisan::Error thrown";
  return "";
}

Eigen::Isometry3d Tz(double z) { return Eigen::Isometry3d(Eigen::Translation3d(0, 0, z)); }
Eigen::Isometry3d R(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, axis));
}

TEST(RobotModel, LoadsTheArtisanArm) {
  const RobotModel arm = loadRobot(robotFile("artisan_arm.urdf"));
  EXPECT_EQ(arm.name(), "artisan_arm");
  ASSERT_EQ(arm.dof(), 6u);
  EXPECT_EQ(arm.jointNames(), (std::vector<std::string>{"joint_1", "joint_2", "joint_3", "joint_4",
                                                        "joint_5", "joint_6"}));
  ASSERT_EQ(arm.links().size(), 7u);
  EXPECT_EQ(arm.links().front().name, "base_link");
  EXPECT_EQ(arm.links().back().name, "link_6");
  EXPECT_DOUBLE_EQ(arm.lowerLimits()[1], -1.9);
  EXPECT_DOUBLE_EQ(arm.upperLimits()[2], 2.5);
  for (const Link& link : arm.links()) EXPECT_EQ(link.capsules.size(), 1u) << link.name;
  // Parent/child pairs are never checked; all 15 other pairs are.
  EXPECT_EQ(arm.selfCollisionPairs().size(), 21u - 6u);
  for (const auto& [a, b] : arm.selfCollisionPairs()) EXPECT_GT(b, a + 1);
  EXPECT_EQ(arm.linkIndex("link_3"), 3u);
  EXPECT_NE(expectThrowMessage([&] { arm.linkIndex("gripper"); }).find("no link 'gripper'"),
            std::string::npos);
}

TEST(RobotModel, ArmForwardKinematicsMatchesHandComposition) {
  RobotModel arm = loadRobot(robotFile("artisan_arm.urdf"));
  const Eigen::Isometry3d X_WB = basePoseFromXyzYaw(1.0, -2.0, 0.4, 0.3);
  arm.setBasePose(X_WB);
  std::mt19937 rng(42);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), y = Eigen::Vector3d::UnitY();
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(arm.lowerLimits()[i], arm.upperLimits()[i]);
      q[i] = u(rng);
    }
    const auto X_WL = arm.linkPoses(q);
    Eigen::Isometry3d X = X_WB;
    const Eigen::Vector3d axes[6] = {z, y, y, z, y, z};
    const double offsets[6] = {0.3, 0.2, 0.55, 0.2, 0.3, 0.1};
    for (int i = 0; i < 6; ++i) {
      X = X * Tz(offsets[i]) * R(axes[i], q[i]);
      EXPECT_TRUE(X_WL[i + 1].isApprox(X, kFkTol_m)) << "trial " << trial << " link " << i + 1;
    }
  }
}

TEST(RobotModel, ArmReachAndHomeIsFreeOfSelfCollision) {
  const RobotModel arm = loadRobot(robotFile("artisan_arm.urdf"));
  const Eigen::VectorXd home = Eigen::VectorXd::Zero(6);
  const auto posed = arm.posedCapsules(home);
  // Straight up: the flange tip is 0.3 + 0.2 + 0.55 + 0.2 + 0.3 + 0.1 + 0.1 m above the base.
  EXPECT_NEAR(posed.capsules_W.back().p_B_W.z(), 1.75, kFkTol_m);
  EXPECT_FALSE(arm.firstSelfContact(posed).has_value());
  // Wrist pitched fully in both directions: the flange stays clear of the forearm.
  for (const double q5 : {-2.0, 2.0}) {
    Eigen::VectorXd q = home;
    q[4] = q5;
    EXPECT_FALSE(arm.firstSelfContact(arm.posedCapsules(q)).has_value()) << "q5 " << q5;
  }
}

TEST(RobotModel, PlanarArmForwardKinematicsIsClosedForm) {
  RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  ASSERT_EQ(arm.dof(), 3u);
  ASSERT_EQ(arm.links().size(), 5u) << "base, three links, tool";
  EXPECT_TRUE(arm.links().front().capsules.empty());
  arm.setBasePose(basePoseFromXyzYaw(0.5, 0.25, 1.0, std::numbers::pi / 2));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.8, 2.8);
  const double lengths[3] = {0.5, 0.4, 0.3};
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const auto X_WL = arm.linkPoses(q);
    double angle = std::numbers::pi / 2, x = 0.0, y = 0.0;
    for (int i = 0; i < 3; ++i) {
      angle += q[i];
      x += lengths[i] * std::cos(angle);
      y += lengths[i] * std::sin(angle);
    }
    const Eigen::Vector3d tip_W(0.5 + x, 0.25 + y, 1.0);
    EXPECT_TRUE(X_WL[4].translation().isApprox(tip_W, kFkTol_m)) << "trial " << trial;
    // The last capsule runs along link_3 and ends at the tool frame.
    EXPECT_TRUE(arm.posedCapsules(q).capsules_W.back().p_B_W.isApprox(tip_W, kFkTol_m));
  }
  // Lever arms: the farthest capsule point from each joint axis, stretched out.
  EXPECT_NEAR(arm.leverArms_m()[0], 1.2 + 0.05, kFkTol_m);
  EXPECT_NEAR(arm.leverArms_m()[1], 0.7 + 0.05, kFkTol_m);
  EXPECT_NEAR(arm.leverArms_m()[2], 0.3 + 0.05, kFkTol_m);
}

TEST(RobotModel, PlanarArmFoldedOntoItselfSelfCollides) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  const auto contact = arm.firstSelfContact(arm.posedCapsules(Eigen::Vector3d(0, 2.8, 2.8)));
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(arm.links()[contact->link_a].name, "link_1");
  EXPECT_EQ(arm.links()[contact->link_b].name, "link_3");
  EXPECT_LE(contact->distance_m, 0.0);
}

TEST(RobotModel, ValidationNamesJointAndValue) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  struct Case {
    const char* description;
    Eigen::VectorXd q;
    const char* message_part;
  };
  const Case cases[] = {
      {"too few values", Eigen::Vector2d(0, 0), "has 3 joints, got a configuration of 2 values"},
      {"NaN", Eigen::Vector3d(0, NAN, 0), "joint joint_2 value is not finite (nan)"},
      {"above limit", Eigen::Vector3d(0, 0, 3.0), "joint joint_3 value 3 is outside its limits"},
      {"below limit", Eigen::Vector3d(-2.9, 0, 0), "joint joint_1 value -2.9 is outside"},
  };
  for (const Case& c : cases) {
    const std::string message = expectThrowMessage([&] { arm.linkPoses(c.q); });
    EXPECT_NE(message.find(c.message_part), std::string::npos) << c.description << ": " << message;
    EXPECT_FALSE(arm.withinLimits(c.q)) << c.description;
  }
  EXPECT_TRUE(arm.withinLimits(Eigen::Vector3d(2.8, -2.8, 0)));
}

std::string oneLinkUrdf(const std::string& geometry, const std::string& extra = "") {
  return "<robot name='probe'><link name='base'/><link name='l1'><collision>"
         "<origin xyz='0 0 0.5' rpy='0 0 0'/><geometry>" +
         geometry +
         "</geometry></collision></link>"
         "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/>"
         "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>" +
         extra + "</robot>";
}

TEST(RobotModel, EnclosingCapsulesContainTheirShapes) {
  struct Case {
    const char* description;
    std::string geometry;
    Eigen::Vector3d half_size;  // box half sizes of the shape's bounding box, for sampling
    double expected_radius_m;
    double expected_length_m;
  };
  const Case cases[] = {
      {"cylinder", "<cylinder radius='0.1' length='0.6'/>", {0.1, 0.1, 0.3}, 0.1, 0.6},
      {"box, longest along y",
       "<box size='0.2 0.8 0.1'/>",
       {0.1, 0.4, 0.05},
       std::hypot(0.1, 0.05),
       0.8},
      {"sphere", "<sphere radius='0.25'/>", {0.25, 0.25, 0.25}, 0.25, 0.0},
  };
  std::mt19937 rng(11);
  for (const Case& c : cases) {
    const RobotModel robot = parseRobot(oneLinkUrdf(c.geometry), c.description);
    ASSERT_EQ(robot.links()[1].capsules.size(), 1u) << c.description;
    const LinkCapsule& capsule = robot.links()[1].capsules[0];
    EXPECT_NEAR(capsule.radius_m, c.expected_radius_m, 1e-12) << c.description;
    EXPECT_NEAR((capsule.p_B_L - capsule.p_A_L).norm(), c.expected_length_m, 1e-12)
        << c.description;
    // Every point of the shape (sampled in its bounding box, kept if inside) is in the capsule.
    const twin::Capsule capsule_L{capsule.p_A_L, capsule.p_B_L, capsule.radius_m};
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(c.half_size);
      const bool inside = std::string(c.description) == "cylinder" ? std::hypot(p.x(), p.y()) <= 0.1
                          : std::string(c.description) == "sphere" ? p.norm() <= 0.25
                                                                   : true;
      if (!inside) continue;
      const twin::Capsule point{p + Eigen::Vector3d(0, 0, 0.5), p + Eigen::Vector3d(0, 0, 0.5),
                                0.0};
      EXPECT_LE(twin::capsuleDistance(point, capsule_L), 1e-12) << c.description << " " << p;
    }
  }
}

TEST(RobotModel, BadUrdfsAreRejectedWithReasons) {
  struct Case {
    const char* description;
    std::string urdf;
    const char* message_part;
  };
  const std::string branch =
      "<link name='l2'/><joint name='j2' type='fixed'><parent link='base'/><child link='l2'/>"
      "</joint>";
  const Case cases[] = {
      {"malformed XML", "<robot name='x'><link", "not a valid URDF"},
      {"mesh geometry", oneLinkUrdf("<mesh filename='arm.stl'/>"), "mesh collision geometry"},
      {"branching tree", oneLinkUrdf("<sphere radius='0.1'/>", branch),
       "must be a serial chain, but link base has 2 child joints"},
      {"no movable joints",
       "<robot name='rigid'><link name='a'/><link name='b'/><joint name='f' type='fixed'>"
       "<parent link='a'/><child link='b'/></joint></robot>",
       "has no movable joints"},
      {"zero radius", oneLinkUrdf("<sphere radius='0'/>"), "non-positive size"},
  };
  for (const Case& c : cases) {
    const std::string message = expectThrowMessage([&] { parseRobot(c.urdf, "test urdf"); });
    EXPECT_NE(message.find(c.message_part), std::string::npos) << c.description << ": " << message;
  }
  const std::string missing = expectThrowMessage([] { loadRobot("/nonexistent/robot.urdf"); });
  EXPECT_NE(missing.find("/nonexistent/robot.urdf: cannot open"), std::string::npos) << missing;
}

TEST(RobotModel, BasePoseMustBeRigid) {
  RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2.0;
  EXPECT_NE(expectThrowMessage([&] { arm.setBasePose(scaled); }).find("not a rigid transform"),
            std::string::npos);
  EXPECT_THROW(basePoseFromXyzYaw(0, NAN, 0, 0), Error);
}

}  // namespace
}  // namespace artisan::planning
