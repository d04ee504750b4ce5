/// Planning benchmarks: one OMPL query for the 6-DOF arm over a pipe rack, the state validity
/// check it is made of (FK + FCL + self-collision), and the ground-truth replay of the path.
#include <benchmark/benchmark.h>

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

void BM_PlanRRTConnect(benchmark::State& state) {
  const RackProblem& p = rack();
  planning::PlannerParams params;
  std::uint32_t seed = 1;
  for (auto _ : state) {
    params.seed = seed++;
    const auto result = planning::plan(p.arm, p.world, p.request, params);
    if (!result.solved()) state.SkipWithError(result.reason.c_str());
    benchmark::DoNotOptimize(result.path_length_rad);
  }
}
BENCHMARK(BM_PlanRRTConnect)->Unit(benchmark::kMillisecond);

void BM_StateValidity(benchmark::State& state) {
  const RackProblem& p = rack();
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::findCollision(p.arm, p.world, p.request.q_goal, true));
  }
}
BENCHMARK(BM_StateValidity)->Unit(benchmark::kMicrosecond);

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
