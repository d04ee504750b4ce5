#pragma once
/// @file
/// Joint-space motion planning with OMPL 1.5 against the twin's FCL collision world.
///
/// The state space is a RealVectorStateSpace bounded by the joint limits. A state is valid when
/// no link capsule touches an obstacle of the collision world and no self-collision pair
/// touches (robot_model.h). Motions are checked by OMPL's DiscreteMotionValidator at states no
/// more than `motion_resolution_rad` apart (Euclidean norm in joint space); between those
/// states a link can move up to resolution x its lever arm, so give the collision world a
/// safety margin at least that large if the gaps matter (artisan check measures the real
/// clearance against the ground truth afterwards).
///
/// Determinism: OMPL's random seed is process-global; plan() reseeds it with `seed` on every
/// call, so a given (robot, world, request, params) gives the same path when calls are not
/// concurrent and the planner stops on its own (RRTConnect, RRT, EST, KPIECE1 stop at the first
/// solution; the time limit only matters when it is reached).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "artisan/planning/path_io.h"
#include "artisan/planning/robot_model.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/observed_space.h"

namespace artisan::planning {

struct PlanRequest {
  Eigen::VectorXd q_start;  ///< rad (m for prismatic), robot.dof() values within limits
  Eigen::VectorXd q_goal;
};

struct PlannerParams {
  /// One of plannerNames(): "RRTConnect" (default), "RRT", "RRTstar", "PRM", "EST", "KPIECE1",
  /// "BKPIECE1", "LBKPIECE1", "SBL", "BITstar".
  std::string planner = "RRTConnect";
  double timeout_s = 5.0;  ///< wall-clock budget for solve(), > 0
  std::uint32_t seed = 1;  ///< OMPL seed, > 0
  /// Shortcut and smooth the solution (OMPL PathSimplifier: reduce vertices, shortcut, collapse
  /// close vertices), within `simplify_timeout_s`.
  bool simplify = true;
  double simplify_timeout_s = 1.0;
  /// Largest joint-space step (Euclidean, rad) between states checked along a motion, > 0.
  double motion_resolution_rad = 0.01;
  /// Tree extension range (rad) for planners that have one; 0 keeps OMPL's default (20% of the
  /// space's extent).
  double range_rad = 0.0;
  bool check_self_collision = true;
  /// The space the scans observed empty (twin/observed_space.h), or none. With it a state is
  /// valid only when every moving link (one behind a movable joint) lies in that space; the
  /// links fixed to the base are exempt (they stand where the robot was placed, on the floor
  /// it rests on). A link outside it is reported as touching twin::kUnobservedSpaceId.
  std::shared_ptr<const twin::ObservedSpace> observed_space;
};

/// The planner names accepted in PlannerParams::planner.
std::vector<std::string> plannerNames();

enum class PlanStatus {
  kSolved,
  kStartInCollision,
  kGoalInCollision,
  kTimeout,  ///< no exact solution within timeout_s
};
std::string toString(PlanStatus status);

/// What a configuration touches: an obstacle of the world, or another link.
struct CollisionReport {
  std::string link;
  std::string obstacle;    ///< world obstacle id ("" for a self-collision)
  std::string other_link;  ///< the other link of a self-collision ("" otherwise)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeout;
  std::string reason;  ///< one line for humans, e.g. "start in collision: link_3 touches cyl-2"
  std::optional<CollisionReport> collision;  ///< for kStartInCollision / kGoalInCollision
  Path path;                                 ///< waypoints start..goal when solved, else empty
  double planning_time_s = 0.0;              ///< solve() time, excluding simplification
  double simplification_time_s = 0.0;
  std::size_t raw_waypoints = 0;  ///< before simplification
  double path_length_rad = 0.0;   ///< joint-space length of the returned path
  bool solved() const { return status == PlanStatus::kSolved; }
};

/// Plans from q_start to q_goal. Bad input (wrong size, NaN, outside limits, unknown planner,
/// bad params) throws artisan::Error; start or goal in collision and timeouts are results.
PlanResult plan(const RobotModel& robot, const twin::CollisionWorld& world,
                const PlanRequest& request, const PlannerParams& params);

/// Whether configuration q is valid as the planner sees it, and if not what it touches: the
/// world, then (with `observed`) the observed space (PlannerParams::observed_space), then the
/// robot itself.
std::optional<CollisionReport> findCollision(const RobotModel& robot,
                                             const twin::CollisionWorld& world,
                                             const Eigen::VectorXd& q, bool check_self_collision,
                                             const twin::ObservedSpace* observed = nullptr);

}  // namespace artisan::planning
