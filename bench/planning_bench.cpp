/// Planning benchmarks: one OMPL query for the 6-DOF arm over a pipe rack, the state validity
/// check it is made of (FK + FCL + self-collision), the same with the observed-space test of a
/// 256 x 256 view (twin/observed_space.h), and the ground-truth replay of the path.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "artisan/planning/planner.h"
#include "artisan/planning/robot_model.h"
#include "artisan/planning/truth_check.h"
#include "artisan/scenes/scene.h"

namespace {

using namespace artisan;

struct RackProblem {
  planning::RobotModel arm;
  twin::CollisionWorld world;
  scenes::Scene truth;
  planning::PlanRequest request;

  RackProblem() {
    arm = planning::loadRobot(std::string(ARTISAN_SOURCE_DIR) + "/robots/artisan_arm.urdf");
    arm.setBasePose(planning::basePoseFromXyzYaw(0, 0, 0.1, 0));
    twin::WorldModel model;
    modeling::PlanePrimitive floor;
    floor.normal_F = Eigen::Vector3d::UnitZ();
    floor.boundary_F = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
    model.primitives.push_back({{"pl-floor", floor}, twin::Status::kAccepted, {}});
    for (int i = 0; i < 3; ++i) {
      modeling::CylinderPrimitive pipe;
      pipe.axis_point_F = {0.7, 0, 0.9 + 0.25 * i};
      pipe.axis_direction_F = Eigen::Vector3d::UnitY();
      pipe.radius_m = 0.05;
      pipe.extent_min_m = -1.0;
      pipe.extent_max_m = 1.0;
      model.primitives.push_back({{"cyl-" + std::to_string(i), pipe}, twin::Status::kAccepted, {}});
      scenes::Object object;
      object.name = "pipe-" + std::to_string(i);
      object.X_WO = Eigen::Translation3d(0.7, 0, 0.9 + 0.25 * i) *
                    Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
      object.shape = scenes::Cylinder{0.05, 2.0, true};
      truth.objects.push_back(object);
    }
    scenes::Object ground;
    ground.name = "floor";
    ground.shape = scenes::PlanePatch{{2, 2}};
    truth.objects.push_back(ground);
    twin::CollisionWorldParams params;
    params.safety_margin_m = 0.01;
    world = twin::buildCollisionWorld(model, params);
    request.q_start = Eigen::VectorXd(6);
    request.q_goal = Eigen::VectorXd(6);
    request.q_start << 0.0, 1.2, 0.9, 0.0, 0.6, 0.0;
    request.q_goal << 0.0, 0.4, 0.3, 0.0, 0.3, 0.0;
  }
};

const RackProblem& rack() {
  static const RackProblem problem;
  return problem;
}

/// The rack seen by a Perceptron-like view (256 x 256 rays over 60 x 60 degrees) from 2.5 m
/// behind the arm, 1.5 m up: rays end on the pipes (as cylinders), the floor or a wall at
/// x = 3 m; 1.5 cm range noise (a 4.5 cm margin).
std::shared_ptr<const twin::ObservedSpace> rackView() {
  static const std::shared_ptr<const twin::ObservedSpace> space = [] {
    const Eigen::Vector3d p_WS(-2.5, 0.0, 1.5);
    modeling::RangeImage image;
    image.width = image.height = 256;
    image.p_FS = p_WS;
    for (int r = 0; r < 256; ++r) {
      for (int c = 0; c < 256; ++c) {
        const double az = (c / 255.0 - 0.5) * M_PI / 3;
        const double el = (0.5 - r / 255.0) * M_PI / 3;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        double t = (3.0 - p_WS.x()) / d.x();                // the wall
        if (d.z() < 0) t = std::min(t, -p_WS.z() / d.z());  // the floor
        for (int i = 0; i < 3; ++i) {  // the pipes: along y at x = 0.7, z = 0.9 + 0.25 i
          const Eigen::Vector2d o(p_WS.x() - 0.7, p_WS.z() - (0.9 + 0.25 * i));
          const Eigen::Vector2d u(d.x(), d.z());
          const double a = u.squaredNorm();
          const double b = 2 * o.dot(u);
          const double disc = b * b - 4 * a * (o.squaredNorm() - 0.05 * 0.05);
          if (disc >= 0) t = std::min(t, (-b - std::sqrt(disc)) / (2 * a));
        }
        image.ray_F.push_back(d.cast<float>());
        image.range_m.push_back(static_cast<float>(t));
      }
    }
    auto view = std::make_shared<twin::ObservedSpace>();
    view->addView(image, 0.015);
    return view;
  }();
  return space;
}

/// RRTConnect queries on the rack, a new seed each.
void planQueries(benchmark::State& state, planning::PlannerParams params) {
  const RackProblem& p = rack();
  std::uint32_t seed = 1;
  for (auto _ : state) {
    params.seed = seed++;
    const auto result = planning::plan(p.arm, p.world, p.request, params);
    if (!result.solved()) state.SkipWithError(result.reason.c_str());
    benchmark::DoNotOptimize(result.path_length_rad);
  }
}

void BM_PlanRRTConnect(benchmark::State& state) { planQueries(state, {}); }
BENCHMARK(BM_PlanRRTConnect)->Unit(benchmark::kMillisecond);

void BM_StateValidity(benchmark::State& state) {
  const RackProblem& p = rack();
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::findCollision(p.arm, p.world, p.request.q_goal, true));
  }
}
BENCHMARK(BM_StateValidity)->Unit(benchmark::kMicrosecond);

void BM_StateValidityObserved(benchmark::State& state) {
  const RackProblem& p = rack();
  const auto view = rackView();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        planning::findCollision(p.arm, p.world, p.request.q_goal, true, view.get()));
  }
}
BENCHMARK(BM_StateValidityObserved)->Unit(benchmark::kMicrosecond);

void BM_PlanRRTConnectObserved(benchmark::State& state) {
  planning::PlannerParams params;
  params.observed_space = rackView();
  planQueries(state, params);
}
BENCHMARK(BM_PlanRRTConnectObserved)->Unit(benchmark::kMillisecond);

void BM_TruthCheck(benchmark::State& state) {
  const RackProblem& p = rack();
  planning::PlannerParams params;
  const auto result = planning::plan(p.arm, p.world, p.request, params);
  if (!result.solved()) {
    state.SkipWithError(result.reason.c_str());
    return;
  }
  std::size_t states = 0;
  for (auto _ : state) {
    const auto check = planning::checkPathAgainstTruth(p.arm, p.truth, result.path, {});
    states = check.states_checked;
    benchmark::DoNotOptimize(check.min_clearance_m);
  }
  state.counters["states"] = static_cast<double>(states);
}
BENCHMARK(BM_TruthCheck)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
