#pragma once
/// @file
/// A serial robot arm from a URDF file: joints with limits, forward kinematics of every link
/// (an Orocos KDL chain built from the urdfdom model), and collision geometry as capsules.
///
/// Frames: W world, B the robot's base (its URDF root link), L a link. X_WB is settable (the arm
/// stands on a mobile base). Joint values q_rad in chain order (radians; metres for prismatic).
///
/// Collision geometry: every URDF <collision> shape of a link is replaced by a capsule that
/// ENCLOSES it, so every collision and clearance answer is conservative (never reports free
/// space that the URDF shape occupies):
///  - cylinder (r, l): the segment along its axis of length l, radius r (the rim circles are at
///    distance r from the segment's ends);
///  - box (a, b, c full sizes, c the longest): the segment of length c along that axis, radius
///    sqrt(a^2 + b^2) / 2 (the half-diagonal of the cross-section);
///  - sphere (r): a zero-length capsule of radius r.
/// Meshes are rejected (not supported). Self-collision is checked between link pairs that are
/// not parent and child and not rigidly attached (no movable joint between them).

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "artisan/twin/collision_world.h"

namespace artisan::planning {

/// A capsule fixed in a link frame L.
struct LinkCapsule {
  Eigen::Vector3d p_A_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_L = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct Link {
  std::string name;
  int parent = -1;                    ///< index of the parent link, -1 for the root
  int movable_joints = 0;             ///< number of movable joints between the root and this link
  std::vector<LinkCapsule> capsules;  ///< enclosing capsules of its URDF collision shapes
};

enum class JointType { kRevolute, kContinuous, kPrismatic };

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  double lower = 0.0;  ///< rad (m for prismatic); continuous joints get [-pi, pi]
  double upper = 0.0;
  double max_velocity = 0.0;  ///< rad/s (m/s), from the URDF <limit velocity>
  int child_link = -1;        ///< index of the link it moves
};

/// Where a configuration is in collision with itself.
struct SelfContact {
  std::size_t link_a = 0;
  std::size_t link_b = 0;
  double distance_m = 0.0;  ///< capsule distance, <= 0
};

/// Capsules of a configuration in W, and which link each belongs to.
struct PosedCapsules {
  std::vector<twin::Capsule> capsules_W;
  std::vector<std::size_t> link_of_capsule;
};

class RobotModel {
 public:
  RobotModel();
  ~RobotModel();
  RobotModel(const RobotModel&);
  RobotModel& operator=(const RobotModel&);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;

  const std::string& name() const { return name_; }
  /// The file it was loaded from ("" when parsed from a string).
  const std::filesystem::path& sourcePath() const { return source_path_; }
  std::size_t dof() const { return joints_.size(); }
  /// Movable joints in chain order (fixed joints are folded into the link frames).
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<std::string> jointNames() const;
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  /// Links in chain order, the root (base) first.
  const std::vector<Link>& links() const { return links_; }
  /// Index of the link with this name; throws artisan::Error listing the links if none.
  std::size_t linkIndex(const std::string& link_name) const;

  const Eigen::Isometry3d& X_WB() const { return X_WB_; }
  void setBasePose(const Eigen::Isometry3d& X_WB);

  /// Throws artisan::Error unless q has dof() entries, all finite and within the limits
  /// (a tolerance of 1e-9 absorbs rounding of interpolated or stored values); the message
  /// names the joint and the value.
  void validate(const Eigen::VectorXd& q) const;
  bool withinLimits(const Eigen::VectorXd& q) const;

  /// X_WL of every link, in links() order. Validates q.
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::VectorXd& q) const;
  /// All link capsules in W. Validates q.
  PosedCapsules posedCapsules(const Eigen::VectorXd& q) const;
  /// Link index pairs checked for self-collision.
  const std::vector<std::pair<std::size_t, std::size_t>>& selfCollisionPairs() const {
    return self_pairs_;
  }
  /// The first self-collision pair in contact (capsule distance <= 0), if any.
  std::optional<SelfContact> firstSelfContact(const PosedCapsules& posed) const;
  /// Largest distance any point of link capsules can move per unit of |dq_i|, per joint: an
  /// upper bound on the lever arm (metres per radian) used to bound Cartesian displacement.
  const Eigen::VectorXd& leverArms_m() const { return lever_arms_m_; }

  struct Kinematics;  // the KDL chain (internal, robot_model.cpp)

 private:
  friend RobotModel parseRobot(const std::string&, const std::string&);
  std::string name_;
  std::filesystem::path source_path_;
  std::vector<Joint> joints_;
  std::vector<Link> links_;
  std::vector<std::pair<std::size_t, std::size_t>> self_pairs_;
  Eigen::VectorXd lever_arms_m_;
  Eigen::Isometry3d X_WB_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<Kinematics> kinematics_;
  friend RobotModel loadRobot(const std::filesystem::path&);
};

/// Parses a URDF file (urdfdom) and builds the chain. Throws artisan::Error naming the file on
/// a missing or malformed file, a non-serial tree, a joint without limits, mesh collision
/// geometry, or non-finite values.
RobotModel loadRobot(const std::filesystem::path& urdf_path);
/// The same from URDF text; `origin` names it in messages.
RobotModel parseRobot(const std::string& urdf_xml, const std::string& origin);

/// Maps a robot argument to a URDF file: an existing file is itself; otherwise a bundled name,
/// <source_dir>/robots/<name>.urdf or <source_dir>/robots/artisan_<name>.urdf ("arm" is the
/// 6-DOF artisan_arm). Throws artisan::Error listing the bundled robots when neither matches.
std::filesystem::path resolveRobot(const std::string& name_or_path,
                                   const std::filesystem::path& source_dir);

/// X_WB from x, y, z (m) and yaw about z (rad): a mobile base on a level floor.
Eigen::Isometry3d basePoseFromXyzYaw(double x_m, double y_m, double z_m, double yaw_rad);

}  // namespace artisan::planning
