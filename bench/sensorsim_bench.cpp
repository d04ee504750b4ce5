/// Google Benchmark: one 256x256 Perceptron frame (issue 4's target: >= 200 frames/s on one
/// core for the analytic IODOX scene), with 1 and 2 threads and with growing scene size.
///   build-*/bench/sensorsim_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"

namespace {

using artisan::scenes::Object;
using artisan::scenes::Scene;
using artisan::sensorsim::Scanner;
using artisan::sensorsim::ScannerParams;

/// A room (floor, walls) with n random primitives of every analytic kind in front of the
/// sensor, seeded so every run scans the same scene.
Scene randomScene(int n) {
  Scene scene;
  scene.name = "random-" + std::to_string(n);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> x(5, 25), y(-8, 8), z(-2, 6), size(0.1, 1.0),
      angle(-3.14159, 3.14159);
  artisan::scenes::Box wall;
  wall.half_size_m = {0.2, 30, 15};
  Object back;
  back.name = "back-wall";
  back.shape = wall;
  back.X_WO.translation() = Eigen::Vector3d(30, 0, 5);
  scene.objects.push_back(back);
  artisan::scenes::PlanePatch floor;
  floor.half_size_m = {40, 40};
  Object floor_object;
  floor_object.name = "floor";
  floor_object.shape = floor;
  floor_object.X_WO.translation() = Eigen::Vector3d(15, 0, -3);
  scene.objects.push_back(floor_object);
  for (int i = 0; i < n; ++i) {
    Object o;
    o.name = "obj-" + std::to_string(i);
    const double s = size(rng);
    switch (i % 6) {
      case 0:
        o.shape = artisan::scenes::Box{Eigen::Vector3d(s, 0.5 * s, 2 * s)};
        break;
      case 1:
        o.shape = artisan::scenes::Cylinder{0.3 * s, 6 * s, true};
        break;
      case 2:
        o.shape = artisan::scenes::Sphere{s};
        break;
      case 3:
        o.shape = artisan::scenes::Cone{s, 0.3 * s, 2 * s};
        break;
      case 4:
        o.shape = artisan::scenes::TorusSegment{2 * s, 0.3 * s, 1.57};
        break;
      default:
        o.shape = artisan::scenes::Cylinder{0.2 * s, 8 * s, false};
        break;
    }
    o.X_WO = Eigen::Translation3d(x(rng), y(rng), z(rng)) *
             Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(x(rng), y(rng), z(rng)).normalized());
    scene.objects.push_back(o);
  }
  scene.sensor_poses.push_back({"origin", Eigen::Isometry3d::Identity()});
  return scene;
}

void scanFrames(benchmark::State& state, const Scene& scene, const Eigen::Isometry3d& X_WS,
                bool ideal = false) {
  ScannerParams params;  // Perceptron defaults, every artefact on
  if (ideal) params = params.ideal();
  params.num_threads = static_cast<int>(state.range(0));
  const Scanner scanner(scene, params);
  int frame = 0;
  std::size_t valid = 0;
  for (auto _ : state) {
    const auto result = scanner.scanFrame(X_WS, 1, frame++);
    valid = result.scan.countValid();
    benchmark::DoNotOptimize(result.range_m.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["objects"] = static_cast<double>(scene.objects.size());
  state.counters["valid_px"] = static_cast<double>(valid);
}

void iodoxFrames(benchmark::State& state, bool ideal) {
  const std::filesystem::path path =
      std::filesystem::path(ARTISAN_SOURCE_DIR) / "scenes" / "iodox" / "iodox.yaml";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("scenes/iodox/iodox.yaml not present");
    return;
  }
  const Scene scene = artisan::scenes::loadScene(path);
  scanFrames(state, scene, artisan::scenes::findSensorPose(scene).X_WS, ideal);
}

/// The IODOX cell from its first named pose with every artefact on (Perceptron defaults).
void BM_IodoxFrame(benchmark::State& state) { iodoxFrames(state, /*ideal=*/false); }
BENCHMARK(BM_IodoxFrame)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

/// The IODOX cell, exact ranges (`--ideal`): centre rays only.
void BM_IodoxFrameIdeal(benchmark::State& state) { iodoxFrames(state, /*ideal=*/true); }
BENCHMARK(BM_IodoxFrameIdeal)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_RandomSceneFrame(benchmark::State& state) {
  const Scene scene = randomScene(static_cast<int>(state.range(1)));
  scanFrames(state, scene, Eigen::Isometry3d::Identity());
}
BENCHMARK(BM_RandomSceneFrame)
    ->ArgsProduct({{1, 2}, {10, 100, 1000}})
    ->ArgNames({"threads", "n"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// Centre rays only (no mixed-pixel sub-beams, no noise): the pure ray-casting cost.
void BM_RandomSceneFrameIdeal(benchmark::State& state) {
  const Scene scene = randomScene(static_cast<int>(state.range(1)));
  scanFrames(state, scene, Eigen::Isometry3d::Identity(), /*ideal=*/true);
}
BENCHMARK(BM_RandomSceneFrameIdeal)
    ->ArgsProduct({{1, 2}, {10, 100, 1000}})
    ->ArgNames({"threads", "n"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
