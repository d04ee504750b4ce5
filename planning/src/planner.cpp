#include "artisan/planning/planner.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"

namespace artisan::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace internal {
namespace {

/// Forwards OMPL's warnings and errors to stderr, except the one OMPL prints when the seed is
/// set again after sampling started: plan() does that on purpose (see planner.h), and OMPL's
/// seed generator is still reseeded.
class OmplMessageFilter : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < ompl::msg::LOG_WARN) return;
    if (text.find("Random number generation already started") != std::string::npos) return;
    std::fprintf(stderr, "ompl: %s\n", text.c_str());
  }
};

void installOmplMessageFilter() {
  static std::once_flag once;
  static OmplMessageFilter filter;
  std::call_once(once, [] {
    ompl::msg::useOutputHandler(&filter);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

template <typename P>
ob::PlannerPtr withRange(const ob::SpaceInformationPtr& si, double range_rad) {
  auto planner = std::make_shared<P>(si);
  if (range_rad > 0.0) planner->setRange(range_rad);
  return planner;
}

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&, double)>;

const std::map<std::string, PlannerFactory>& plannerFactories() {
  static const std::map<std::string, PlannerFactory> factories = {
      {"RRTConnect", withRange<og::RRTConnect>},
      {"RRT", withRange<og::RRT>},
      {"RRTstar", withRange<og::RRTstar>},
      {"EST", withRange<og::EST>},
      {"KPIECE1", withRange<og::KPIECE1>},
      {"BKPIECE1", withRange<og::BKPIECE1>},
      {"LBKPIECE1", withRange<og::LBKPIECE1>},
      {"SBL", withRange<og::SBL>},
      {"PRM",
       [](const ob::SpaceInformationPtr& si, double) -> ob::PlannerPtr {
         return std::make_shared<og::PRM>(si);
       }},
      {"BITstar",
       [](const ob::SpaceInformationPtr& si, double) -> ob::PlannerPtr {
         // OMPL reserves "BITstar" for the r-disc variant; the default is k-nearest.
         return std::make_shared<og::BITstar>(si, "kBITstar");
       }},
  };
  return factories;
}

Eigen::VectorXd toEigen(const ob::State* state, std::size_t dof) {
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(values, static_cast<Eigen::Index>(dof));
}

/// The first capsule of a moving link (one behind a movable joint) that leaves the observed
/// space, if any.
std::optional<std::size_t> firstUnobservedMoving(const RobotModel& robot,
                                                 const PosedCapsules& posed,
                                                 const twin::ObservedSpace& observed) {
  for (std::size_t k = 0; k < posed.capsules_W.size(); ++k) {
    if (robot.links()[posed.link_of_capsule[k]].movable_joints == 0) continue;
    if (!observed.capsuleObserved(posed.capsules_W[k])) return k;
  }
  return std::nullopt;
}

/// Valid = no link capsule touches the world, every moving link is in the observed space (when
/// given), no self-collision pair touches. Const and thread-safe: RobotModel, CollisionWorld
/// and ObservedSpace queries are.
class ArmValidityChecker : public ob::StateValidityChecker {
 public:
  ArmValidityChecker(const ob::SpaceInformationPtr& si, const RobotModel& robot,
                     const twin::CollisionWorld& world, bool check_self_collision,
                     const twin::ObservedSpace* observed)
      : ob::StateValidityChecker(si),
        robot_(robot),
        world_(world),
        check_self_(check_self_collision),
        observed_(observed) {}

  bool isValid(const ob::State* state) const override {
    const Eigen::VectorXd q = toEigen(state, robot_.dof());
    if (!robot_.withinLimits(q)) return false;
    const PosedCapsules posed = robot_.posedCapsules(q);
    if (check_self_ && robot_.firstSelfContact(posed)) return false;
    if (world_.collides(posed.capsules_W)) return false;
    return observed_ == nullptr || !firstUnobservedMoving(robot_, posed, *observed_);
  }

 private:
  const RobotModel& robot_;
  const twin::CollisionWorld& world_;
  bool check_self_;
  const twin::ObservedSpace* observed_;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string describe(const CollisionReport& report) {
  if (!report.other_link.empty())
    return ::artisan::internal::concat(report.link, " touches ", report.other_link,
                                       " (self-collision)");
  return ::artisan::internal::concat(report.link, " touches ", report.obstacle);
}

}  // namespace
}  // namespace internal

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : internal::plannerFactories()) names.push_back(name);
  return names;
}

std::string toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case PlanStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

std::optional<CollisionReport> findCollision(const RobotModel& robot,
                                             const twin::CollisionWorld& world,
                                             const Eigen::VectorXd& q, bool check_self_collision,
                                             const twin::ObservedSpace* observed) {
  const PosedCapsules posed = robot.posedCapsules(q);  // validates q
  if (const auto contact = world.firstContact(posed.capsules_W)) {
    return CollisionReport{robot.links()[posed.link_of_capsule[contact->capsule_index]].name,
                           contact->obstacle_id, ""};
  }
  if (observed != nullptr) {
    if (const auto k = internal::firstUnobservedMoving(robot, posed, *observed)) {
      return CollisionReport{robot.links()[posed.link_of_capsule[*k]].name,
                             twin::kUnobservedSpaceId, ""};
    }
  }
  if (check_self_collision) {
    if (const auto self = robot.firstSelfContact(posed))
      return CollisionReport{robot.links()[self->link_a].name, "",
                             robot.links()[self->link_b].name};
  }
  return std::nullopt;
}

PlanResult plan(const RobotModel& robot, const twin::CollisionWorld& world,
                const PlanRequest& request, const PlannerParams& params) {
  const auto factory = internal::plannerFactories().find(params.planner);
  if (factory == internal::plannerFactories().end()) {
    std::string known;
    for (const auto& name : plannerNames()) known.append(known.empty() ? "" : ", ").append(name);
    ARTISAN_THROW("unknown planner '", params.planner, "' (known: ", known, ")");
  }
  ARTISAN_THROW_UNLESS(std::isfinite(params.timeout_s) && params.timeout_s > 0.0,
                       "planner timeout_s must be > 0, got ", params.timeout_s);
  ARTISAN_THROW_UNLESS(std::isfinite(params.simplify_timeout_s) && params.simplify_timeout_s >= 0,
                       "planner simplify_timeout_s must be >= 0, got ", params.simplify_timeout_s);
  ARTISAN_THROW_UNLESS(
      std::isfinite(params.motion_resolution_rad) && params.motion_resolution_rad > 0.0,
      "planner motion_resolution_rad must be > 0, got ", params.motion_resolution_rad);
  ARTISAN_THROW_UNLESS(std::isfinite(params.range_rad) && params.range_rad >= 0.0,
                       "planner range_rad must be >= 0, got ", params.range_rad);
  ARTISAN_THROW_UNLESS(params.seed > 0, "planner seed must be > 0 (OMPL ignores 0)");
  robot.validate(request.q_start);
  robot.validate(request.q_goal);

  PlanResult result;
  result.path.robot = robot.name();
  result.path.robot_file = robot.sourcePath().string();
  result.path.X_WB = robot.X_WB();
  result.path.joint_names = robot.jointNames();
  result.path.planner = params.planner;

  const twin::ObservedSpace* observed = params.observed_space.get();
  if (auto hit =
          findCollision(robot, world, request.q_start, params.check_self_collision, observed)) {
    result.status = PlanStatus::kStartInCollision;
    result.reason = ::artisan::internal::concat("start in collision: ", internal::describe(*hit));
    result.collision = std::move(hit);
    return result;
  }
  if (auto hit =
          findCollision(robot, world, request.q_goal, params.check_self_collision, observed)) {
    result.status = PlanStatus::kGoalInCollision;
    result.reason = ::artisan::internal::concat("goal in collision: ", internal::describe(*hit));
    result.collision = std::move(hit);
    return result;
  }

  internal::installOmplMessageFilter();
  ompl::RNG::setSeed(params.seed);

  const auto dof = static_cast<unsigned int>(robot.dof());
  auto space = std::make_shared<ob::RealVectorStateSpace>(dof);
  ob::RealVectorBounds bounds(dof);
  for (unsigned int i = 0; i < dof; ++i) {
    bounds.setLow(i, robot.joints()[i].lower);
    bounds.setHigh(i, robot.joints()[i].upper);
  }
  space->setBounds(bounds);
  space->setLongestValidSegmentFraction(params.motion_resolution_rad / space->getMaximumExtent());

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<internal::ArmValidityChecker>(
      si, robot, world, params.check_self_collision, observed));
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (unsigned int i = 0; i < dof; ++i) {
    start[i] = request.q_start[i];
    goal[i] = request.q_goal[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);

  ob::PlannerPtr planner = factory->second(si, params.range_rad);
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto solve_start = std::chrono::steady_clock::now();
  // The planning budget, or Ctrl-C / the command's time limit, whichever comes first.
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(params.timeout_s),
      ob::PlannerTerminationCondition([] { return cancelReason() != CancelReason::kNone; })));
  throwIfCancelled("motion planning");
  result.planning_time_s = internal::secondsSince(solve_start);
  result.path.planning_time_s = result.planning_time_s;

  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = PlanStatus::kTimeout;
    std::string detail = status.asString();
    if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
      detail = ::artisan::internal::concat(detail, ", closest state ",
                                           pdef->getSolutionDifference(), " rad from the goal");
    result.reason = ::artisan::internal::concat("no solution within ", params.timeout_s, " s with ",
                                                params.planner, " (", detail, ")");
    return result;
  }

  auto& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
  result.raw_waypoints = solution.getStateCount();
  if (params.simplify && params.simplify_timeout_s > 0.0) {
    const auto simplify_start = std::chrono::steady_clock::now();
    og::PathSimplifier simplifier(si);
    simplifier.simplify(solution, params.simplify_timeout_s);
    result.simplification_time_s = internal::secondsSince(simplify_start);
  }
  for (std::size_t i = 0; i < solution.getStateCount(); ++i)
    result.path.waypoints.push_back(internal::toEigen(solution.getState(i), robot.dof()));
  // The exact goal, in case the planner stopped within its goal threshold of it.
  // Within this the last state is the goal up to rounding, rad.
  constexpr double kSameState_rad = 1e-9;
  const double goal_gap_rad = (result.path.waypoints.back() - request.q_goal).norm();
  if (goal_gap_rad <= kSameState_rad) {
    result.path.waypoints.back() = request.q_goal;
  } else {
    ARTISAN_DEMAND(si->checkMotion(solution.getState(solution.getStateCount() - 1), goal.get()));
    result.path.waypoints.push_back(request.q_goal);
  }
  result.path_length_rad = pathLength(result.path);
  result.status = PlanStatus::kSolved;
  result.reason =
      ::artisan::internal::concat("solved by ", params.planner, " in ", result.planning_time_s,
                                  " s, ", result.path.waypoints.size(), " waypoints");
  return result;
}

}  // namespace artisan::planning
