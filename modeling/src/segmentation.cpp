#include "artisan/modeling/segmentation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <utility>

#include "artisan/common/error.h"

namespace artisan::modeling {

namespace {

struct QueueEntry {
  double cost;
  int a;
  int b;
  std::uint32_t va;
  std::uint32_t vb;
  bool operator>(const QueueEntry& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (a != o.a) return a > o.a;
    return b > o.b;
  }
};
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

/// The version pair of the newest queue entry of each region pair (open addressing, linear
/// probing, keys never removed). The planar queue starts with one entry per mesh edge, so two
/// regions sharing a boundary of k edges hold k entries; without this record each of them would
/// be re-evaluated and re-pushed when popped stale (the former 926k pops / 670k re-pushes for
/// 65.5k merges on 256 x 256). With it, a stale entry is dropped when an entry of the same pair
/// at the current versions is already queued.
class PairStamps {
 public:
  explicit PairStamps(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    keys_.assign(cap, kEmpty);
    values_.assign(cap, 0);
  }
  /// Records (key -> value); returns false when key already maps to value.
  bool update(std::uint64_t key, std::uint64_t value) {
    std::size_t slot = find(key);
    if (keys_[slot] == key) {
      if (values_[slot] == value) return false;
      values_[slot] = value;
      return true;
    }
    keys_[slot] = key;
    values_[slot] = value;
    if (2 * ++size_ > keys_.size()) grow();
    return true;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  [[nodiscard]] std::size_t find(std::uint64_t key) const {
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  }
  void grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<std::uint64_t> values = std::move(values_);
    keys_.assign(2 * keys.size(), kEmpty);
    values_.assign(2 * keys.size(), 0);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (keys[k] == kEmpty) continue;
      const std::size_t slot = find(keys[k]);
      keys_[slot] = keys[k];
      values_[slot] = values[k];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint64_t> values_;
  std::size_t size_ = 0;
};

std::uint64_t pairKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

PlanarSegmentation segmentPlanes(const GridMesh& mesh, const PlanarSegmentationParams& params) {
  ARTISAN_THROW_UNLESS(params.merge_threshold_sigma2 > 0.0,
                       "planar segmentation: merge_threshold_sigma2 must be > 0, got ",
                       params.merge_threshold_sigma2);
  const std::size_t n = mesh.size();
  const int w = mesh.width;
  const double threshold =
      params.merge_threshold_sigma2 * std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);

  // Reference point for numerical conditioning of the moments.
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  std::size_t nv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (mesh.vertex(i)) {
      ref += mesh.p_FP[i];
      ++nv;
    }
  }
  if (nv > 0) ref /= static_cast<double>(nv);

  std::vector<PlaneMoments> moments(n);
  std::vector<double> error(n, 0.0);
  std::vector<std::uint32_t> version(n, 0);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    const int degree = std::popcount(mesh.links[i]);
    const double weight = 1.0 / (1.0 + degree);
    moments[i].add(mesh.p_FP[i] - ref, weight * mesh.weight(i));
    for (int k = 0; k < 8; ++k) {
      if (mesh.linked(i, k)) {
        const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
        moments[i].add(mesh.p_FP[j] - ref, weight * mesh.weight(j));
      }
    }
    error[i] = moments[i].fitError();
  }

  std::vector<QueueEntry> initial;
  initial.reserve(mesh.edgeCount());
  const auto cost = [&](int a, int b) {
    return (moments[a] + moments[b]).fitError() - error[a] - error[b];
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    for (int k = 0; k < 4; ++k) {
      if (!mesh.linked(i, k)) continue;
      const int j = static_cast<int>(mesh.index(r + kMeshDr[k], c + kMeshDc[k]));
      const int a = static_cast<int>(i);
      initial.push_back({cost(a, j), a, j, 0, 0});
    }
  }
  MinQueue queue(std::greater<>{}, std::move(initial));

  PlanarSegmentation out;
  PairStamps stamps(queue.size());
  while (!queue.empty()) {
    QueueEntry top = queue.top();
    queue.pop();
    const int ra = findRoot(parent, top.a);
    const int rb = findRoot(parent, top.b);
    if (ra == rb) continue;
    if (ra != top.a || rb != top.b || version[ra] != top.va || version[rb] != top.vb) {
      // Stale. An entry of this pair at the current versions already queued: drop this one.
      const std::uint32_t va = version[ra];
      const std::uint32_t vb = version[rb];
      const std::uint64_t stamp = ra < rb ? (static_cast<std::uint64_t>(va) << 32) | vb
                                          : (static_cast<std::uint64_t>(vb) << 32) | va;
      if (!stamps.update(pairKey(ra, rb), stamp)) continue;
      // Re-evaluate. Still the cheapest? Then it is current and merges now.
      top = {cost(ra, rb), ra, rb, va, vb};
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
    ++out.merges;
  }

  out.labels.assign(n, -1);
  std::vector<int> compact(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int root = findRoot(parent, static_cast<int>(i));
    if (compact[root] < 0) {
      compact[root] = static_cast<int>(out.regions.size());
      out.regions.emplace_back();
    }
    const int label = compact[root];
    out.labels[i] = label;
    out.regions[label].moments.add(mesh.p_FP[i], mesh.weight(i));
    ++out.regions[label].count;
  }
  for (PlanarRegion& region : out.regions) {
    // Refit about the centroid for precision.
    PlaneMoments centred;
    centred.w = region.moments.w;
    centred.ss = region.moments.scatter();
    region.plane = centred.fit();
    const Eigen::Vector3d mean = region.moments.s / region.moments.w;
    if (region.plane.normal_F.dot(mesh.p_FS - mean) < 0) region.plane.normal_F *= -1.0;
    region.plane.offset_m = region.plane.normal_F.dot(mean);
    region.rms_m = std::sqrt(region.plane.sum_sq_m2 / region.moments.w);
  }
  return out;
}

namespace {

/// Normal at pixel i fitted to the points of its own planar region within the window.
Eigen::Vector3d oneSidedNormal(const GridMesh& mesh, const std::vector<int>& labels, std::size_t i,
                               int radius) {
  const int w = mesh.width;
  const int h = mesh.height;
  const int r0 = static_cast<int>(i) / w;
  const int c0 = static_cast<int>(i) % w;
  const int label = labels[i];
  PlaneMoments m;
  for (int dr = -radius; dr <= radius; ++dr) {
    for (int dc = -radius; dc <= radius; ++dc) {
      const int r = r0 + dr;
      const int c = c0 + dc;
      if (r < 0 || r >= h || c < 0 || c >= w) continue;
      const std::size_t j = mesh.index(r, c);
      if (labels[j] != label) continue;
      m.add(mesh.p_FP[j] - mesh.p_FP[i]);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (m.w < 4) return {nan, nan, nan};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m.scatter());
  if (eig.eigenvalues()(1) <= 1e-9 * eig.eigenvalues()(2)) return {nan, nan, nan};
  return eig.eigenvectors().col(0).normalized();
}

struct Boundary {
  std::size_t edges = 0;
  std::size_t continuous = 0;
  Boundary& operator+=(const Boundary& o) {
    edges += o.edges;
    continuous += o.continuous;
    return *this;
  }
};

}  // namespace

QuadricSegmentation segmentQuadrics(const GridMesh& mesh, const PlanarSegmentation& planar,
                                    const QuadricSegmentationParams& params) {
  ARTISAN_THROW_UNLESS(params.flat_rms_sigma > 0.0,
                       "quadric segmentation: flat_rms_sigma must be > 0, got ",
                       params.flat_rms_sigma);
  ARTISAN_THROW_UNLESS(params.min_patch_points >= 9,
                       "quadric segmentation: min_patch_points must be >= 9, got ",
                       params.min_patch_points);
  ARTISAN_THROW_UNLESS(params.merge_threshold_sigma2 > 0.0,
                       "quadric segmentation: merge_threshold_sigma2 must be > 0, got ",
                       params.merge_threshold_sigma2);
  ARTISAN_THROW_UNLESS(params.max_boundary_normal_angle_rad > 0.0 &&
                           params.max_boundary_normal_angle_rad <= 1.5707963267948966,
                       "quadric segmentation: max_boundary_normal_angle_rad must be in (0, pi/2], "
                       "got ",
                       params.max_boundary_normal_angle_rad);
  ARTISAN_THROW_UNLESS(params.normal_window_px >= 1 && params.normal_window_px <= 4,
                       "quadric segmentation: normal_window_px must be in [1, 4], got ",
                       params.normal_window_px);
  ARTISAN_THROW_UNLESS(params.min_boundary_edges >= 1,
                       "quadric segmentation: min_boundary_edges must be >= 1");
  ARTISAN_THROW_UNLESS(planar.labels.size() == mesh.size(),
                       "quadric segmentation: planar labels do not match the mesh");
  const std::size_t n = mesh.size();
  const int w = mesh.width;
  const int np = static_cast<int>(planar.regions.size());
  const double sigma2 = std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);

  // Shared moment frame: centroid and RMS extent of all vertices.
  MomentFrame frame;
  {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mesh.vertex(i)) {
        sum += mesh.p_FP[i];
        count += 1;
      }
    }
    if (count > 0) frame.origin_F = sum / count;
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mesh.vertex(i)) ss += (mesh.p_FP[i] - frame.origin_F).squaredNorm();
    }
    frame.scale_m = count > 0 ? std::max(std::sqrt(ss / count), 1e-6) : 1.0;
  }

  std::vector<QuadricMoments> qm(static_cast<std::size_t>(np));
  for (std::size_t i = 0; i < n; ++i) {
    const int label = planar.labels[i];
    if (label < 0 || planar.regions[label].count < params.min_patch_points) continue;
    qm[label].add(frame.toLocal(mesh.p_FP[i]), mesh.weight(i));
  }
  std::vector<bool> in_graph(static_cast<std::size_t>(np), false);
  std::vector<bool> flat(static_cast<std::size_t>(np), false);
  std::vector<double> error(static_cast<std::size_t>(np), 0.0);
  for (int k = 0; k < np; ++k) {
    const PlanarRegion& region = planar.regions[k];
    if (region.count < params.min_patch_points) continue;
    // A single patch's error is its plane fit error: a Taubin quadric fitted to a (nearly)
    // flat noisy patch degenerates into a pair of parallel planes hugging the noise band and
    // reports about half the true error, which would inflate every E_T.
    error[k] = params.normalization == QuadricNormalization::kTaubin
                   ? region.plane.sum_sq_m2
                   : qm[k].fitError(frame, params.normalization);
    flat[k] = region.rms_m <= params.flat_rms_sigma * mesh.vertex_sigma_m;
    in_graph[k] = true;
  }

  // Boundaries between graph patches, with the normal continuity test per edge.
  std::map<std::pair<int, int>, Boundary> boundaries;
  std::vector<Eigen::Vector3d> normal_cache(n, Eigen::Vector3d::Constant(2.0));
  const auto normalAt = [&](std::size_t i) {
    if (normal_cache[i].x() > 1.5) {
      normal_cache[i] = oneSidedNormal(mesh, planar.labels, i, params.normal_window_px);
    }
    return normal_cache[i];
  };
  const double cos_max = std::cos(params.max_boundary_normal_angle_rad);
  for (std::size_t i = 0; i < n; ++i) {
    const int li = planar.labels[i];
    if (li < 0 || !in_graph[li]) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    for (int k = 0; k < 4; ++k) {
      if (!mesh.linked(i, k)) continue;
      const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
      const int lj = planar.labels[j];
      if (lj == li || lj < 0 || !in_graph[lj]) continue;
      Boundary& b = boundaries[{std::min(li, lj), std::max(li, lj)}];
      ++b.edges;
      const Eigen::Vector3d ni = normalAt(i);
      const Eigen::Vector3d nj = normalAt(j);
      if (ni.allFinite() && nj.allFinite() && std::abs(ni.dot(nj)) >= cos_max) ++b.continuous;
    }
  }

  // Graph over patches; adjacency maps are small (tens of neighbours), updated eagerly.
  std::vector<std::map<int, Boundary>> adjacency(static_cast<std::size_t>(np));
  for (const auto& [key, b] : boundaries) {
    adjacency[key.first][key.second] = b;
    adjacency[key.second][key.first] = b;
  }
  std::vector<std::uint32_t> version(static_cast<std::size_t>(np), 0);
  std::vector<int> parent(static_cast<std::size_t>(np));
  std::iota(parent.begin(), parent.end(), 0);
  QuadricSegmentation out;
  const auto admissible = [&](const Boundary& b) {
    return b.edges >= params.min_boundary_edges && 2 * b.continuous >= b.edges;
  };
  MinQueue queue;
  const auto pushLink = [&](int a, int b, const Boundary& boundary) {
    if (!admissible(boundary)) {
      ++out.links_rejected_by_boundary;
      return;
    }
    // Far points of a range-dependent sensor weigh less than 1: a union whose weight is below
    // a quadric's 9 parameters has no defined fit error.
    if (qm[a].n + qm[b].n < 9.0) return;
    const double e = (qm[a] + qm[b]).fitError(frame, params.normalization);
    queue.push({e - error[a] - error[b], a, b, version[a], version[b]});
  };
  for (const auto& [key, b] : boundaries) pushLink(key.first, key.second, b);
  const double threshold = params.merge_threshold_sigma2 * sigma2;
  while (!queue.empty()) {
    const QueueEntry top = queue.top();
    queue.pop();
    if (parent[top.a] != top.a || parent[top.b] != top.b) continue;
    if (version[top.a] != top.va || version[top.b] != top.vb) continue;
    if (top.cost > threshold) break;
    const int keep = qm[top.a].n >= qm[top.b].n ? top.a : top.b;
    const int drop = keep == top.a ? top.b : top.a;
    qm[keep] += qm[drop];
    error[keep] = qm[keep].fitError(frame, params.normalization);
    ++version[keep];
    parent[drop] = keep;
    ++out.merges;
    adjacency[keep].erase(drop);
    for (const auto& [other, b] : adjacency[drop]) {
      if (other == keep) continue;
      adjacency[keep][other] += b;
      adjacency[other].erase(drop);
      adjacency[other][keep] = adjacency[keep][other];
    }
    adjacency[drop].clear();
    for (const auto& [other, b] : adjacency[keep]) pushLink(keep, other, b);
  }

  out.region_of_planar.assign(static_cast<std::size_t>(np), -1);
  std::vector<int> compact(static_cast<std::size_t>(np), -1);
  for (int k = 0; k < np; ++k) {
    const int root = findRoot(parent, k);
    if (compact[root] < 0) {
      compact[root] = static_cast<int>(out.regions.size());
      out.regions.emplace_back();
      out.regions.back().flat = true;
    }
    QuadricRegion& region = out.regions[compact[root]];
    region.planar_regions.push_back(k);
    region.flat = region.flat && (flat[k] || !in_graph[k]);
    region.count += planar.regions[k].count;
    out.region_of_planar[k] = compact[root];
  }
  // A region is flat when all its patches are and so is their union (merged coplanar pieces
  // of one plane); anything else is a curved-surface candidate.
  for (QuadricRegion& region : out.regions) {
    if (!region.flat || region.planar_regions.size() < 2) continue;
    PlaneMoments sum;
    for (int k : region.planar_regions) sum += planar.regions[k].moments;
    region.flat = std::sqrt(sum.fitError() / sum.w) <= params.flat_rms_sigma * mesh.vertex_sigma_m;
  }
  out.labels.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (planar.labels[i] >= 0) out.labels[i] = out.region_of_planar[planar.labels[i]];
  }
  return out;
}

}  // namespace artisan::modeling
