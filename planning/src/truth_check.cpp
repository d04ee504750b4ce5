#include "artisan/planning/truth_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"

namespace artisan::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this length a capsule's segment is a point: one evaluation is exact.
constexpr double kPointSegment_m = 1e-12;

std::string objectName(const scenes::Scene& scene, int index) {
  return index >= 0 ? scene.objects[static_cast<std::size_t>(index)].name : std::string();
}

}  // namespace

CapsuleClearance capsuleClearance(const scenes::Scene& scene, const twin::Capsule& capsule,
                                  double tolerance_m) {
  ARTISAN_THROW_UNLESS(std::isfinite(tolerance_m) && tolerance_m > 0.0,
                       "clearance tolerance must be > 0, got ", tolerance_m);
  const Eigen::Vector3d d_W = capsule.p_B_W - capsule.p_A_W;
  const double lipschitz_m = d_W.norm();  // |d f / d t| <= |B - A| because sdf is 1-Lipschitz
  CapsuleClearance best;
  auto f = [&](double t) {
    const scenes::SceneDistance sd = scenes::signedDistance(scene, capsule.p_A_W + t * d_W);
    ++best.evaluations;
    const double value = sd.distance_m - capsule.radius_m;
    if (value < best.clearance_m) {
      best.clearance_m = value;
      best.object_index = sd.object_index;
      best.t = t;
    }
    return value;
  };
  best.clearance_m = kInf;
  const double f0 = f(0.0);
  if (lipschitz_m < kPointSegment_m || !std::isfinite(f0)) return best;
  const double f1 = f(1.0);

  // Piyavskii-Shubert bound on [a, b] from the end values: min >= (fa + fb - L (b - a)) / 2.
  struct Interval {
    double a, b, fa, fb, lower;
    bool operator>(const Interval& other) const { return lower > other.lower; }
  };
  auto make = [&](double a, double b, double fa, double fb) {
    return Interval{a, b, fa, fb, 0.5 * (fa + fb - lipschitz_m * (b - a))};
  };
  std::priority_queue<Interval, std::vector<Interval>, std::greater<>> open;
  open.push(make(0.0, 1.0, f0, f1));
  while (!open.empty()) {
    const Interval top = open.top();
    if (top.lower >= best.clearance_m - tolerance_m) break;  // every interval is pruned
    open.pop();
    const double m = 0.5 * (top.a + top.b);
    const double fm = f(m);
    open.push(make(top.a, m, top.fa, fm));
    open.push(make(m, top.b, fm, top.fb));
  }
  return best;
}

TruthCheckResult checkPathAgainstTruth(const RobotModel& robot_in, const scenes::Scene& scene,
                                       const Path& path, const TruthCheckParams& params) {
  ARTISAN_THROW_UNLESS(std::isfinite(params.max_joint_step_rad) && params.max_joint_step_rad > 0,
                       "truth check: max_joint_step_rad must be > 0, got ",
                       params.max_joint_step_rad);
  ARTISAN_THROW_UNLESS(
      std::isfinite(params.max_link_displacement_m) && params.max_link_displacement_m > 0,
      "truth check: max_link_displacement_m must be > 0, got ", params.max_link_displacement_m);
  ARTISAN_THROW_UNLESS(
      std::isfinite(params.clearance_tolerance_m) && params.clearance_tolerance_m > 0,
      "truth check: clearance_tolerance_m must be > 0, got ", params.clearance_tolerance_m);
  ARTISAN_THROW_UNLESS(!path.waypoints.empty(), "truth check: the path has no waypoints");
  const auto names = robot_in.jointNames();
  if (path.joint_names != names) {
    std::string expected, got;
    for (const auto& n : names) expected.append(expected.empty() ? "" : ",").append(n);
    for (const auto& n : path.joint_names) got.append(got.empty() ? "" : ",").append(n);
    ARTISAN_THROW("truth check: the path's joints (", got, ") are not robot ", robot_in.name(),
                  "'s joints (", expected, ")");
  }
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    try {
      robot_in.validate(path.waypoints[i]);
    } catch (const Error& e) {
      ARTISAN_THROW("truth check: waypoint ", i, ": ", e.what());
    }
  }
  RobotModel robot = robot_in;
  robot.setBasePose(path.X_WB);

  const auto& links = robot.links();
  std::vector<bool> checked(links.size());
  TruthCheckResult result;
  result.min_clearance_m = kInf;
  std::vector<std::size_t> per_link_slot(links.size(), 0);
  std::vector<int> per_link_object(links.size(), -1);
  for (std::size_t l = 0; l < links.size(); ++l) {
    checked[l] = !links[l].capsules.empty() && (params.check_base_link || l != 0);
    if (!checked[l]) continue;
    per_link_slot[l] = result.per_link.size();
    result.per_link.push_back({links[l].name, kInf, ""});
  }

  bool previous_colliding = false;
  int min_object = -1;
  auto checkState = [&](const Eigen::VectorXd& q, std::size_t segment, double fraction) {
    const PosedCapsules posed = robot.posedCapsules(q);
    double state_min = kInf;
    for (std::size_t c = 0; c < posed.capsules_W.size(); ++c) {
      const std::size_t l = posed.link_of_capsule[c];
      if (!checked[l]) continue;
      const CapsuleClearance clearance =
          capsuleClearance(scene, posed.capsules_W[c], params.clearance_tolerance_m);
      result.distance_queries += clearance.evaluations;
      state_min = std::min(state_min, clearance.clearance_m);
      LinkClearance& link = result.per_link[per_link_slot[l]];
      if (clearance.clearance_m < link.min_clearance_m) {
        link.min_clearance_m = clearance.clearance_m;
        per_link_object[l] = clearance.object_index;
      }
      if (clearance.clearance_m < result.min_clearance_m) {
        result.min_clearance_m = clearance.clearance_m;
        result.waypoint_index = segment;
        result.segment_fraction = fraction;
        result.link = links[l].name;
        min_object = clearance.object_index;
        result.q_at_min = q;
      }
    }
    ++result.states_checked;
    const bool colliding = state_min < 0.0;
    if (colliding) {
      ++result.colliding_states;
      if (!previous_colliding) ++result.collision_events;
    }
    previous_colliding = colliding;
  };

  const Eigen::VectorXd& lever_m = robot.leverArms_m();
  checkState(path.waypoints.front(), 0, 0.0);
  for (std::size_t i = 0; i + 1 < path.waypoints.size(); ++i) {
    const Eigen::VectorXd dq = path.waypoints[i + 1] - path.waypoints[i];
    const double displacement_m = dq.cwiseAbs().dot(lever_m);
    const double steps =
        std::max({1.0, std::ceil(dq.cwiseAbs().maxCoeff() / params.max_joint_step_rad),
                  std::ceil(displacement_m / params.max_link_displacement_m)});
    const auto n = static_cast<std::size_t>(steps);
    result.max_step_displacement_m =
        std::max(result.max_step_displacement_m, displacement_m / steps);
    throwIfCancelled("the ground-truth check of the path");
    for (std::size_t k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / steps;
      const Eigen::VectorXd q = k == n ? path.waypoints[i + 1] : path.waypoints[i] + s * dq;
      checkState(q, k == n ? i + 1 : i, k == n ? 0.0 : s);
    }
  }
  // A state at the end of the last segment is reported as that segment at fraction 1.
  if (result.waypoint_index + 1 == path.waypoints.size() && path.waypoints.size() > 1) {
    result.waypoint_index -= 1;
    result.segment_fraction = 1.0;
  }
  result.object = objectName(scene, min_object);
  for (std::size_t l = 0; l < links.size(); ++l)
    if (checked[l])
      result.per_link[per_link_slot[l]].object = objectName(scene, per_link_object[l]);
  result.continuous_lower_bound_m =
      result.min_clearance_m - params.clearance_tolerance_m - 0.5 * result.max_step_displacement_m;
  return result;
}

}  // namespace artisan::planning
