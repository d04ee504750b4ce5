#pragma once
/// @file
/// Replaying a planned path against the ground-truth scene: how close does the robot really
/// come to the real objects, not to the reconstructed twin?
///
/// Method.
///  1. Dense interpolation: every straight joint-space segment between waypoints is split into
///     n equal steps, n the smallest count with, per step, max |dq_i| <= max_joint_step_rad and
///     sum_i |dq_i| * lever_i <= max_link_displacement_m, where lever_i bounds the distance of
///     any link point from joint i's axis (RobotModel::leverArms_m). So no point of the robot
///     moves more than max_link_displacement_m between two checked states.
///  2. At each state, each link capsule's clearance min_{t in [0,1]} sdf(A + t (B - A)) - r,
///     with sdf = scenes::signedDistance (exact Euclidean distance to the nearest object,
///     negative inside solids). sdf is 1-Lipschitz, so along the segment it is |B - A|-Lipschitz
///     in t, and a branch-and-bound over t (evaluate at interval midpoints, prune intervals
///     whose bound f(mid) - |B - A| (b - a) / 2 cannot beat the best value by more than
///     `clearance_tolerance_m`) finds the minimum to within that tolerance: the true clearance
///     of the state lies in [value - tolerance, value].
///  3. Between two checked states each link point moves at most d <= max_link_displacement_m,
///     so along the whole continuous motion the clearance is at least
///     min(state values) - tolerance - d / 2 (`continuous_lower_bound_m`).
///
/// Conservative geometry: links are their ENCLOSING capsules (robot_model.h), so the clearance
/// reported is a lower bound of the URDF shapes' clearance (exact for cylinder links' sides and
/// sphere links, an underestimate by up to the capsule's end caps for cylinders and by the
/// corner gap for boxes). Shapes without an inside in the scene (plane patches, open tubes,
/// meshes) give unsigned distances: a link crossing them still reaches clearance <= -radius.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "artisan/planning/path_io.h"
#include "artisan/planning/robot_model.h"
#include "artisan/scenes/scene.h"

namespace artisan::planning {

struct TruthCheckParams {
  /// Largest change of any one joint between checked states, rad (m), > 0.
  double max_joint_step_rad = 0.01;
  /// Largest displacement of any robot point between checked states, metres, > 0.
  double max_link_displacement_m = 0.01;
  /// Accuracy of each capsule clearance, metres, > 0 (branch-and-bound stopping rule).
  double clearance_tolerance_m = 0.001;
  bool check_base_link = true;  ///< include the root link (it does not move along the path)
};

/// Minimum clearance of one link over the path.
struct LinkClearance {
  std::string link;
  double min_clearance_m = 0.0;
  std::string object;  ///< nearest scene object at that minimum
};

struct TruthCheckResult {
  /// Minimum clearance over all checked states and links, metres (to clearance_tolerance_m);
  /// negative = penetration depth of the enclosing capsule. +inf for an empty scene.
  double min_clearance_m = 0.0;
  /// Lower bound of the clearance along the whole continuous motion (see the file comment).
  double continuous_lower_bound_m = 0.0;
  /// Where the minimum is: segment from waypoint `waypoint_index` to the next, at fraction
  /// `segment_fraction` in [0, 1] (a single-waypoint path has segment 0, fraction 0).
  std::size_t waypoint_index = 0;
  double segment_fraction = 0.0;
  std::string link;
  std::string object;  ///< scene object name nearest to the link at the minimum
  Eigen::VectorXd q_at_min;
  /// Checked states whose clearance is < 0 (some link penetrates an object), and the number of
  /// maximal runs of consecutive such states (separate contact events).
  std::size_t colliding_states = 0;
  std::size_t collision_events = 0;
  std::size_t states_checked = 0;
  std::size_t distance_queries = 0;      ///< scenes::signedDistance calls
  double max_step_displacement_m = 0.0;  ///< the d of the file comment, over the path
  std::vector<LinkClearance> per_link;   ///< links with geometry, in chain order
  bool collision_free() const { return colliding_states == 0; }
};

/// Checks `path` for `robot` (its base pose is taken from path.X_WB) against `scene`.
/// Throws artisan::Error when the path's joint names differ from the robot's, a waypoint is
/// outside the limits or NaN, or params are out of range.
TruthCheckResult checkPathAgainstTruth(const RobotModel& robot, const scenes::Scene& scene,
                                       const Path& path, const TruthCheckParams& params);

/// The clearance of one capsule against the scene by Lipschitz branch-and-bound (step 2 of the
/// file comment): value within `tolerance_m` above the true minimum, and the nearest object
/// (index into scene.objects, -1 for an empty scene).
struct CapsuleClearance {
  double clearance_m = 0.0;
  int object_index = -1;
  double t = 0.0;               ///< segment parameter of the minimum
  std::size_t evaluations = 0;  ///< signedDistance calls
};
CapsuleClearance capsuleClearance(const scenes::Scene& scene, const twin::Capsule& capsule,
                                  double tolerance_m);

}  // namespace artisan::planning
