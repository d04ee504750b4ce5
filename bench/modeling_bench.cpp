// Stages 2-6 of the modeling chain on the paper's testbed (256 x 256 Perceptron-like frame,
// 6 cm noise), one core. Target (issue 5): stages 2-6 under 50 ms in total.
#include <benchmark/benchmark.h>

#include "../tests/modeling/testbed.h"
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
void BM_ReconstructOneFrame(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(am::reconstruct(f.frame1, f.params));
}

}  // namespace

// Stages 2-6 on a full frame: averaging (16 frames), noise + smoothing, mesh, planar, quadric,
// extraction. Run: build-*/bench/modeling_bench (the CPU column is the figure on a loaded host).
BENCHMARK(BM_AverageOneFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Average16Frames)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NoiseAndSmoothing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanarSegmentation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadricSegmentation)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extraction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructOneFrame)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
