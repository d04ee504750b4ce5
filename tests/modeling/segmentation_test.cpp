// Planar segmentation (stage 4): the optimised global region growing (radix heap, per-region
// re-evaluation records, closed-form eigenvalues) must merge exactly as the plain formulation
// of the same algorithm: one binary heap of (cost, a, b) entries, lazy re-evaluation of stale
// entries, PlaneMoments and a map of the last re-evaluated version pair per region pair.
#include "artisan/modeling/segmentation.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <numeric>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "artisan/modeling/range_image.h"
#include "testbed.h"

namespace artisan::modeling {
namespace {

struct Entry {
  double cost;
  int a;
  int b;
  std::uint32_t va;
  std::uint32_t vb;
  bool operator>(const Entry& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (a != o.a) return a > o.a;
    return b > o.b;
  }
};

int root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/// The reference: labels as segmentPlanes numbers them (regions in order of first pixel).
std::vector<int> referenceLabels(const GridMesh& mesh, const PlanarSegmentationParams& params,
                                 std::size_t* merges) {
  const std::size_t n = mesh.size();
  const int w = mesh.width;
  const double threshold =
      params.merge_threshold_sigma2 * std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  double nv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (mesh.vertex(i)) {
      ref += mesh.p_FP[i];
      nv += 1;
    }
  }
  if (nv > 0) ref /= nv;
  std::vector<PlaneMoments> moments(n);
  std::vector<double> error(n, 0.0);
  std::vector<std::uint32_t> version(n, 0);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const double weight = 1.0 / (1.0 + std::popcount(mesh.links[i]));
    moments[i].add(mesh.p_FP[i] - ref, weight * mesh.weight(i));
    for (int k = 0; k < 8; ++k) {
      if (!mesh.linked(i, k)) continue;
      const std::size_t j = i + static_cast<std::size_t>(kMeshDr[k] * w + kMeshDc[k]);
      moments[i].add(mesh.p_FP[j] - ref, weight * mesh.weight(j));
    }
    error[i] = moments[i].fitError();
  }
  const auto cost = [&](int a, int b) {
    return (moments[a] + moments[b]).fitError() - error[a] - error[b];
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      if (!mesh.vertex(i) || !mesh.linked(i, k)) continue;
      const int a = static_cast<int>(i);
      const int b = a + kMeshDr[k] * w + kMeshDc[k];
      queue.push({cost(a, b), a, b, 0, 0});
    }
  }
  std::unordered_map<std::uint64_t, std::uint64_t> stamps;
  *merges = 0;
  while (!queue.empty()) {
    Entry top = queue.top();
    queue.pop();
    const int ra = root(parent, top.a);
    const int rb = root(parent, top.b);
    if (ra == rb) continue;
    if (ra != top.a || rb != top.b || version[ra] != top.va || version[rb] != top.vb) {
      const int lo = std::min(ra, rb);
      const int hi = std::max(ra, rb);
      const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | std::uint32_t(hi);
      const std::uint64_t stamp = (static_cast<std::uint64_t>(version[lo]) << 32) | version[hi];
      const auto [it, inserted] = stamps.try_emplace(key, stamp);
      if (!inserted) {
        if (it->second == stamp) continue;
        it->second = stamp;
      }
      top = {cost(ra, rb), ra, rb, version[ra], version[rb]};
      if (!queue.empty() && top.cost > queue.top().cost) {
        queue.push(top);
        continue;
      }
    }
    if (top.cost > threshold) break;
    const int keep = moments[ra].w >= moments[rb].w ? ra : rb;
    const int drop = keep == ra ? rb : ra;
    moments[keep] += moments[drop];
    error[keep] = moments[keep].fitError();
    ++version[keep];
    parent[drop] = keep;
    ++*merges;
  }
  std::vector<int> labels(n, -1);
  std::vector<int> compact(n, -1);
  int next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int r = root(parent, static_cast<int>(i));
    if (compact[r] < 0) compact[r] = next++;
    labels[i] = compact[r];
  }
  return labels;
}

GridMesh testbedMesh(int frames, double sigma_per_frame_m, unsigned seed) {
  const auto tb = testing::makeTestbed(sigma_per_frame_m);
  const auto scans = testing::scanFrames(tb.scene, tb.scanner, frames, seed);
  const PixelRect roi = resolveRoi({}, scans.front().width, scans.front().height);
  RangeImage averaged = averageFrames(scans, roi, {});
  const NoiseEstimate noise = estimateRangeNoise(averaged, {});
  setPixelSigma(averaged, noise);
  return buildMesh(smoothRange(averaged, noise.sigma_m, {}), noise.sigma_m, {});
}

TEST(PlanarSegmentation, MergesExactlyAsThePlainGlobalRegionGrowing) {
  // The benchmark's frame (16 averaged frames) and a noisier single frame; a lower threshold
  // stops in the middle of the merging instead of near its end.
  // The last case weighs the left half's vertices 4 (half the noise): single-vertex regions
  // there already have plane fits, so the initial links have costs of their own.
  for (const auto& [frames, threshold, heavy] :
       {std::tuple{16, 16.0, false}, {1, 16.0, false}, {1, 4.0, false}, {16, 16.0, true}}) {
    GridMesh mesh = testbedMesh(frames, 0.06, 1);
    if (heavy) {
      mesh.sigma_px.assign(mesh.size(), static_cast<float>(mesh.sigma_m));
      for (std::size_t i = 0; i < mesh.size(); i += 2) {
        if (static_cast<int>(i) % mesh.width < mesh.width / 2) mesh.sigma_px[i] *= 0.5f;
      }
    }
    PlanarSegmentationParams params;
    params.merge_threshold_sigma2 = threshold;
    std::size_t merges = 0;
    const std::vector<int> expected = referenceLabels(mesh, params, &merges);
    // Twice: the second call reuses the first one's scratch memory.
    for (int call = 0; call < 2; ++call) {
      const PlanarSegmentation planar = segmentPlanes(mesh, params);
      EXPECT_EQ(planar.merges, merges) << frames << " frames, threshold " << threshold;
      std::size_t differing = 0;
      for (std::size_t i = 0; i < expected.size(); ++i)
        differing += planar.labels[i] != expected[i];
      EXPECT_EQ(differing, 0U) << frames << " frames, threshold " << threshold;
    }
  }
}

}  // namespace
}  // namespace artisan::modeling

namespace artisan::modeling {
namespace {

TEST(GridMesh, VertexNormalsOnDemandEqualTheBuiltOnes) {
  // reconstruct builds its mesh without normals; extraction takes them from meshVertexNormal.
  const GridMesh mesh = testbedMesh(1, 0.06, 2);
  ASSERT_EQ(mesh.normal_F.size(), mesh.size());
  std::size_t defined = 0;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Eigen::Vector3d n = meshVertexNormal(mesh, i);
    if (!mesh.normal_F[i].allFinite()) {
      EXPECT_FALSE(n.allFinite()) << i;
      continue;
    }
    ++defined;
    EXPECT_EQ(n, mesh.normal_F[i]) << i;  // the same bits
  }
  EXPECT_GT(defined, mesh.size() / 2);
}

}  // namespace
}  // namespace artisan::modeling
