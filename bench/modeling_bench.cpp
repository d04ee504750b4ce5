// Stages 2-6 of the modeling chain on the paper's testbed (256 x 256 Perceptron-like frame,
// 6 cm noise), one core. Target (issue 5): stages 2-6 under 50 ms in total.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "../tests/modeling/testbed.h"
#include "artisan/common/memory.h"
#include "artisan/modeling/reconstruct.h"

namespace am = artisan::modeling;

namespace {

struct Fixture {
  std::vector<artisan::OrganizedScan> frames16;
  std::vector<artisan::OrganizedScan> frame1;
  am::ReconstructionParams params;
  am::PixelRect roi;
  am::RangeImage averaged;
  double sigma_m = 0;
  am::RangeImage smoothed;
  am::GridMesh mesh;
  am::PlanarSegmentation planar;
  am::QuadricSegmentation quadric;

  Fixture() {
    const auto tb = am::testing::makeTestbed(0.06);
    frames16 = am::testing::scanFrames(tb.scene, tb.scanner, 16, 1);
    frame1 = {frames16.front()};
    roi = am::resolveRoi(params.roi, 256, 256);
    averaged = am::averageFrames(frames16, roi, params.averaging);
    const am::NoiseEstimate noise = am::estimateRangeNoise(averaged, params.noise);
    sigma_m = noise.sigma_m;
    am::setPixelSigma(averaged, noise);  // as reconstruct does (range_dependent_noise)
    smoothed = am::smoothRange(averaged, sigma_m, params.smoothing);
    mesh = am::buildMesh(smoothed, sigma_m, params.mesh);
    planar = am::segmentPlanes(mesh, params.planar);
    quadric = am::segmentQuadrics(mesh, planar, params.quadric);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_AverageOneFrame(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(am::averageFrames(f.frame1, f.roi, f.params.averaging));
}
void BM_Average16Frames(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(am::averageFrames(f.frames16, f.roi, f.params.averaging));
}
void BM_NoiseAndSmoothing(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) {
    const am::NoiseEstimate noise = am::estimateRangeNoise(f.averaged, f.params.noise);
    benchmark::DoNotOptimize(am::smoothRange(f.averaged, noise.sigma_m, f.params.smoothing));
  }
}
void BM_Mesh(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(am::buildMesh(f.smoothed, f.sigma_m, f.params.mesh));
}
void BM_PlanarSegmentation(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(am::segmentPlanes(f.mesh, f.params.planar));
}
void BM_QuadricSegmentation(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(am::segmentQuadrics(f.mesh, f.planar, f.params.quadric));
  }
}
void BM_Extraction(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        am::extractPrimitives(f.mesh, f.quadric, f.params.extraction, &f.averaged, f.sigma_m));
  }
}
// The whole chain on one full frame, with the CPU time of each stage (ModelResult::timings, this
// thread's CPU clock) as counters, milliseconds per frame, and their sum.
void BM_ReconstructOneFrame(benchmark::State& state) {
  auto& f = fixture();
  std::vector<std::pair<std::string, double>> stage_cpu_s;
  for (auto _ : state) {
    const am::ModelResult result = am::reconstruct(f.frame1, f.params);
    for (std::size_t k = 0; k < result.timings.size(); ++k) {
      if (stage_cpu_s.size() <= k) stage_cpu_s.emplace_back(result.timings[k].stage, 0.0);
      stage_cpu_s[k].second += result.timings[k].cpu_seconds;
    }
    benchmark::DoNotOptimize(result);
  }
  double total_s = 0.0;
  for (const auto& [stage, seconds] : stage_cpu_s) {
    std::string name = stage;
    std::replace(name.begin(), name.end(), ' ', '_');
    state.counters[name + "_ms"] =
        benchmark::Counter(1e3 * seconds, benchmark::Counter::kAvgIterations);
    total_s += seconds;
  }
  state.counters["stages_total_ms"] =
      benchmark::Counter(1e3 * total_s, benchmark::Counter::kAvgIterations);
}

}  // namespace

// Stages 2-6 on a full frame: averaging (16 frames), noise + smoothing, mesh, planar, quadric,
// extraction; BM_ReconstructOneFrame runs them all on one frame (as a single-frame scan is
// modelled: its planar stage has more to merge than the 16-frame average the stage benchmarks
// use) and reports each stage's CPU time per frame and stages_total_ms, the figure of issue 5.
// Run: build-*/bench/modeling_bench (the CPU column is the figure on a loaded host).
BENCHMARK(BM_AverageOneFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Average16Frames)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NoiseAndSmoothing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanarSegmentation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadricSegmentation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extraction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructOneFrame)->Unit(benchmark::kMillisecond);
// As the artisan command line does (retainFreedMemory): the stages' buffers are reused, not
// mapped and faulted in afresh every frame.
int main(int argc, char** argv) {
  artisan::retainFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
