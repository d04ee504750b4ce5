#include "artisan/planning/robot_model.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <numbers>
#include <sstream>

#include "artisan/common/error.h"

namespace artisan::planning {

namespace {

// Joint values may exceed their limits by this much from rounding (interpolation, JSON text).
constexpr double kLimitTol = 1e-9;

Eigen::Isometry3d toEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = frame.M(r, c);
    X.translation()(r) = frame.p(r);
  }
  return X;
}

KDL::Frame toKdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

Eigen::Isometry3d toEigen(const urdf::Pose& pose) { return toEigen(toKdl(pose)); }

// The capsule enclosing one URDF collision shape, in the link frame (see robot_model.h).
LinkCapsule enclosingCapsule(const urdf::Collision& collision, const std::string& link,
                             const std::string& origin) {
  const Eigen::Isometry3d X_LC = toEigen(collision.origin);
  ARTISAN_THROW_UNLESS(collision.geometry != nullptr, origin, ": link ", link,
                       " has a collision without geometry");
  Eigen::Vector3d half_C = Eigen::Vector3d::Zero();  // segment from -half_C to +half_C in C
  double radius_m = 0.0;
  switch (collision.geometry->type) {
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      half_C = {0, 0, 0.5 * cylinder.length};
      radius_m = cylinder.radius;
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      const Eigen::Vector3d size(box.dim.x, box.dim.y, box.dim.z);
      int longest = 0;
      size.maxCoeff(&longest);
      half_C[longest] = 0.5 * size[longest];
      Eigen::Vector3d cross = 0.5 * size;
      cross[longest] = 0.0;
      radius_m = cross.norm();
      break;
    }
    case urdf::Geometry::SPHERE:
      radius_m = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    case urdf::Geometry::MESH:
      ARTISAN_THROW(origin, ": link ", link,
                    " has mesh collision geometry, which is not supported (use cylinders, boxes "
                    "or spheres)");
  }
  ARTISAN_THROW_UNLESS(std::isfinite(radius_m) && radius_m > 0.0 && half_C.allFinite(), origin,
                       ": link ", link, " has a collision shape of non-positive size (radius ",
                       radius_m, " m)");
  return LinkCapsule{X_LC * (-half_C), X_LC * half_C, radius_m};
}

}  // namespace

/// One KDL segment per URDF joint (fixed ones included), in chain order; segment k moves
/// link k + 1.
struct RobotModel::Kinematics {
  KDL::Chain chain;
  std::vector<int> movable_index;  // per segment: index into q, or -1 for a fixed joint
};

RobotModel::RobotModel() = default;
RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::RobotModel(const RobotModel& other)
    : name_(other.name_),
      source_path_(other.source_path_),
      joints_(other.joints_),
      links_(other.links_),
      self_pairs_(other.self_pairs_),
      lever_arms_m_(other.lever_arms_m_),
      X_WB_(other.X_WB_),
      kinematics_(other.kinematics_ ? std::make_unique<Kinematics>(*other.kinematics_) : nullptr) {}
RobotModel& RobotModel::operator=(const RobotModel& other) {
  if (this != &other) *this = RobotModel(other);
  return *this;
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  for (const auto& joint : joints_) names.push_back(joint.name);
  return names;
}

Eigen::VectorXd RobotModel::lowerLimits() const {
  Eigen::VectorXd q(dof());
  for (std::size_t i = 0; i < dof(); ++i) q[static_cast<Eigen::Index>(i)] = joints_[i].lower;
  return q;
}

Eigen::VectorXd RobotModel::upperLimits() const {
  Eigen::VectorXd q(dof());
  for (std::size_t i = 0; i < dof(); ++i) q[static_cast<Eigen::Index>(i)] = joints_[i].upper;
  return q;
}

std::size_t RobotModel::linkIndex(const std::string& link_name) const {
  std::string known;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == link_name) return i;
    known.append(i ? ", " : "").append(links_[i].name);
  }
  ARTISAN_THROW("robot ", name_, " has no link '", link_name, "' (links: ", known, ")");
}

void RobotModel::setBasePose(const Eigen::Isometry3d& X_WB) {
  ARTISAN_THROW_UNLESS(X_WB.matrix().allFinite(), "robot base pose X_WB is not finite");
  const double orthonormality =
      (X_WB.linear().transpose() * X_WB.linear() - Eigen::Matrix3d::Identity())
          .cwiseAbs()
          .maxCoeff();
  ARTISAN_THROW_UNLESS(orthonormality < 1e-6 && X_WB.linear().determinant() > 0,
                       "robot base pose X_WB is not a rigid transform (rotation error ",
                       orthonormality, ")");
  X_WB_ = X_WB;
}

bool RobotModel::withinLimits(const Eigen::VectorXd& q) const {
  if (static_cast<std::size_t>(q.size()) != dof()) return false;
  for (std::size_t i = 0; i < dof(); ++i) {
    const double v = q[static_cast<Eigen::Index>(i)];
    if (!std::isfinite(v) || v < joints_[i].lower - kLimitTol || v > joints_[i].upper + kLimitTol)
      return false;
  }
  return true;
}

void RobotModel::validate(const Eigen::VectorXd& q) const {
  ARTISAN_THROW_UNLESS(static_cast<std::size_t>(q.size()) == dof(), "robot ", name_, " has ", dof(),
                       " joints, got a configuration of ", q.size(), " values");
  for (std::size_t i = 0; i < dof(); ++i) {
    const double v = q[static_cast<Eigen::Index>(i)];
    const Joint& joint = joints_[i];
    ARTISAN_THROW_UNLESS(std::isfinite(v), "robot ", name_, ": joint ", joint.name,
                         " value is not finite (", v, ")");
    ARTISAN_THROW_UNLESS(v >= joint.lower - kLimitTol && v <= joint.upper + kLimitTol, "robot ",
                         name_, ": joint ", joint.name, " value ", v, " is outside its limits [",
                         joint.lower, ", ", joint.upper, "]");
  }
}

std::vector<Eigen::Isometry3d> RobotModel::linkPoses(const Eigen::VectorXd& q) const {
  validate(q);
  ARTISAN_DEMAND(kinematics_ != nullptr);
  std::vector<Eigen::Isometry3d> X_WL;
  X_WL.reserve(links_.size());
  X_WL.push_back(X_WB_);
  KDL::Frame X_BL = KDL::Frame::Identity();
  const KDL::Chain& chain = kinematics_->chain;
  for (unsigned int k = 0; k < chain.getNrOfSegments(); ++k) {
    const int i = kinematics_->movable_index[k];
    X_BL = X_BL * chain.getSegment(k).pose(i >= 0 ? q[i] : 0.0);
    X_WL.push_back(X_WB_ * toEigen(X_BL));
  }
  return X_WL;
}

PosedCapsules RobotModel::posedCapsules(const Eigen::VectorXd& q) const {
  const auto X_WL = linkPoses(q);
  PosedCapsules posed;
  for (std::size_t l = 0; l < links_.size(); ++l) {
    for (const LinkCapsule& c : links_[l].capsules) {
      posed.capsules_W.push_back({X_WL[l] * c.p_A_L, X_WL[l] * c.p_B_L, c.radius_m});
      posed.link_of_capsule.push_back(l);
    }
  }
  return posed;
}

std::optional<SelfContact> RobotModel::firstSelfContact(const PosedCapsules& posed) const {
  if (self_pairs_.empty()) return std::nullopt;
  const std::size_t n = posed.capsules_W.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      std::size_t la = posed.link_of_capsule[a], lb = posed.link_of_capsule[b];
      if (la > lb) std::swap(la, lb);
      if (la == lb) continue;
      if (!std::binary_search(self_pairs_.begin(), self_pairs_.end(), std::make_pair(la, lb)))
        continue;
      const double d_m = twin::capsuleDistance(posed.capsules_W[a], posed.capsules_W[b]);
      if (d_m <= 0.0) return SelfContact{la, lb, d_m};
    }
  }
  return std::nullopt;
}

RobotModel parseRobot(const std::string& urdf_xml, const std::string& origin) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  ARTISAN_THROW_UNLESS(model != nullptr, origin,
                       ": not a valid URDF (urdfdom could not parse it; see its messages above)");
  urdf::LinkConstSharedPtr root = model->getRoot();
  ARTISAN_THROW_UNLESS(root != nullptr, origin, ": URDF has no root link");

  RobotModel robot;
  robot.name_ = model->getName();
  robot.kinematics_ = std::make_unique<RobotModel::Kinematics>();
  auto& kin = *robot.kinematics_;

  auto addLink = [&](const urdf::Link& link, int parent, int movable_joints) {
    Link out;
    out.name = link.name;
    out.parent = parent;
    out.movable_joints = movable_joints;
    for (const auto& collision : link.collision_array) {
      ARTISAN_THROW_UNLESS(collision != nullptr, origin, ": link ", link.name,
                           " has an empty collision");
      out.capsules.push_back(enclosingCapsule(*collision, link.name, origin));
    }
    robot.links_.push_back(std::move(out));
  };
  addLink(*root, -1, 0);

  // Walk the chain: every link has at most one child joint.
  urdf::LinkConstSharedPtr link = root;
  std::vector<double> segment_offset_m;  // |origin translation| of each segment
  while (!link->child_joints.empty()) {
    ARTISAN_THROW_UNLESS(link->child_joints.size() == 1, origin,
                         ": the robot must be a serial chain, but link ", link->name, " has ",
                         link->child_joints.size(), " child joints");
    const urdf::Joint& joint = *link->child_joints.front();
    const KDL::Frame X_PJ = toKdl(joint.parent_to_joint_origin_transform);
    const KDL::Vector axis_J(joint.axis.x, joint.axis.y, joint.axis.z);
    const int parent_index = static_cast<int>(robot.links_.size()) - 1;
    int movable = robot.links_.back().movable_joints;
    if (joint.type == urdf::Joint::FIXED) {
      kin.chain.addSegment(KDL::Segment(joint.child_link_name, KDL::Joint(joint.name), X_PJ));
      kin.movable_index.push_back(-1);
    } else {
      ARTISAN_THROW_UNLESS(joint.type == urdf::Joint::REVOLUTE ||
                               joint.type == urdf::Joint::CONTINUOUS ||
                               joint.type == urdf::Joint::PRISMATIC,
                           origin, ": joint ", joint.name,
                           " has an unsupported type (only revolute, continuous, prismatic and "
                           "fixed joints)");
      ARTISAN_THROW_UNLESS(std::abs(axis_J.Norm() - 1.0) < 1e-6, origin, ": joint ", joint.name,
                           " axis is not unit (norm ", axis_J.Norm(), ")");
      Joint out;
      out.name = joint.name;
      if (joint.type == urdf::Joint::CONTINUOUS) {
        out.type = JointType::kContinuous;
        out.lower = -std::numbers::pi;
        out.upper = std::numbers::pi;
        out.max_velocity = joint.limits ? joint.limits->velocity : 0.0;
      } else {
        out.type =
            joint.type == urdf::Joint::REVOLUTE ? JointType::kRevolute : JointType::kPrismatic;
        ARTISAN_THROW_UNLESS(joint.limits != nullptr, origin, ": joint ", joint.name,
                             " has no <limit>");
        out.lower = joint.limits->lower;
        out.upper = joint.limits->upper;
        out.max_velocity = joint.limits->velocity;
        ARTISAN_THROW_UNLESS(
            std::isfinite(out.lower) && std::isfinite(out.upper) && out.lower < out.upper, origin,
            ": joint ", joint.name, " has empty limits [", out.lower, ", ", out.upper, "]");
      }
      // kdl_parser's construction: the joint sits at the joint origin with its axis expressed
      // in the parent link; the segment's tip frame is the joint origin, so
      // pose(q) = X_PJ * motion(axis_J, q) = the child link frame in the parent.
      const KDL::Joint::JointType type =
          out.type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
      kin.chain.addSegment(KDL::Segment(
          joint.child_link_name, KDL::Joint(joint.name, X_PJ.p, X_PJ.M * axis_J, type), X_PJ));
      kin.movable_index.push_back(static_cast<int>(robot.joints_.size()));
      out.child_link = parent_index + 1;
      robot.joints_.push_back(out);
      ++movable;
    }
    segment_offset_m.push_back(X_PJ.p.Norm());
    link = model->getLink(joint.child_link_name);
    ARTISAN_THROW_UNLESS(link != nullptr, origin, ": joint ", joint.name,
                         " names a missing child link ", joint.child_link_name);
    addLink(*link, parent_index, movable);
  }
  ARTISAN_THROW_UNLESS(!robot.joints_.empty(), origin, ": robot ", robot.name_,
                       " has no movable joints");

  // Self-collision pairs: both links have geometry, they are not parent and child, and at
  // least one movable joint lies between them.
  const std::size_t n = robot.links_.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const Link& la = robot.links_[a];
      const Link& lb = robot.links_[b];
      if (la.capsules.empty() || lb.capsules.empty()) continue;
      if (lb.parent == static_cast<int>(a)) continue;
      if (lb.movable_joints == la.movable_joints) continue;
      robot.self_pairs_.emplace_back(a, b);
    }
  }

  // Lever arms: a point of link m is at most sum(segment offsets from joint i's segment to m)
  // + (farthest capsule point of m from its frame) from joint i's axis.
  std::vector<double> reach_m(n, 0.0);
  for (std::size_t m = 0; m < n; ++m) {
    for (const auto& c : robot.links_[m].capsules)
      reach_m[m] = std::max({reach_m[m], c.p_A_L.norm() + c.radius_m, c.p_B_L.norm() + c.radius_m});
  }
  robot.lever_arms_m_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.dof()));
  for (std::size_t j = 0; j < robot.dof(); ++j) {
    const auto& joint = robot.joints_[j];
    if (joint.type == JointType::kPrismatic) {
      robot.lever_arms_m_[static_cast<Eigen::Index>(j)] = 1.0;
      continue;
    }
    // Segment k moves link k + 1; joint j's segment moves link child_link.
    const std::size_t first = static_cast<std::size_t>(joint.child_link);
    double offsets_m = 0.0, lever_m = 0.0;
    for (std::size_t m = first; m < n; ++m) {
      if (m > first) offsets_m += segment_offset_m[m - 1];
      lever_m = std::max(lever_m, offsets_m + reach_m[m]);
    }
    robot.lever_arms_m_[static_cast<Eigen::Index>(j)] = lever_m;
  }
  return robot;
}

RobotModel loadRobot(const std::filesystem::path& urdf_path) {
  std::ifstream in(urdf_path);
  ARTISAN_THROW_UNLESS(in.good(), "robot file ", urdf_path.string(), ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  RobotModel robot =
      parseRobot(text.str(), ::artisan::internal::concat("robot file ", urdf_path.string()));
  robot.source_path_ = urdf_path;
  return robot;
}

std::filesystem::path resolveRobot(const std::string& name_or_path,
                                   const std::filesystem::path& source_dir) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  const fs::path dir = source_dir / "robots";
  for (const fs::path& candidate :
       {dir / ::artisan::internal::concat(name_or_path, ".urdf"),
        dir / ::artisan::internal::concat("artisan_", name_or_path, ".urdf")}) {
    if (fs::is_regular_file(candidate)) return candidate;
  }
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".urdf") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string known;
  for (const auto& name : names) known.append(known.empty() ? "" : ", ").append(name);
  ARTISAN_THROW("robot '", name_or_path, "' is neither a file nor a bundled robot (bundled in ",
                dir.string(), ": ", known.empty() ? "none" : known, "; \"arm\" = artisan_arm)");
}

Eigen::Isometry3d basePoseFromXyzYaw(double x_m, double y_m, double z_m, double yaw_rad) {
  ARTISAN_THROW_UNLESS(
      std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(z_m) && std::isfinite(yaw_rad),
      "base pose must be finite, got ", x_m, ",", y_m, ",", z_m, ",", yaw_rad);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WB.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return X_WB;
}

}  // namespace artisan::planning
