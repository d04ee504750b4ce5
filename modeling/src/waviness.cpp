#include "artisan/modeling/waviness.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/modeling/moments.h"
#include "small_util.h"

namespace artisan::modeling {

namespace {

/// Median of chi^2 with 3 degrees of freedom.
constexpr double kChi2Median3 = 2.365974;

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

double Waviness::excessAt(double range_m) const {
  return detail::interpolateBands(band_range_m, band_excess_m2, excess_m2, range_m);
}

Waviness estimateWaviness(const GridMesh& mesh, const WavinessParams& params) {
  ARTISAN_THROW_UNLESS(params.block_px == 0 || (params.block_px >= 4 && params.block_px <= 64),
                       "waviness: block_px must be 0 or in [4, 64], got ", params.block_px);
  ARTISAN_THROW_UNLESS(params.min_pairs >= 1, "waviness: min_pairs must be >= 1");
  ARTISAN_THROW_UNLESS(params.max_bands >= 1 && params.max_bands <= 32,
                       "waviness: max_bands must be in [1, 32], got ", params.max_bands);
  ARTISAN_THROW_UNLESS(params.min_pairs_per_band >= params.min_pairs,
                       "waviness: min_pairs_per_band must be >= min_pairs, got ",
                       params.min_pairs_per_band);
  Waviness out;
  const int s = params.block_px;
  if (s == 0 || mesh.width < 2 * s || mesh.height < s) return out;
  const int bw = mesh.width / s;
  const int bh = mesh.height / s;
  // One surface per block: every vertex present, linked right and down inside the block.
  std::vector<PlaneMoments> blocks(static_cast<std::size_t>(bw) * bh);
  std::vector<bool> whole(blocks.size(), false);
  for (int br = 0; br < bh; ++br) {
    for (int bc = 0; bc < bw; ++bc) {
      const std::size_t b = static_cast<std::size_t>(br) * bw + bc;
      const Eigen::Vector3d ref = mesh.p_FP[mesh.index(br * s, bc * s)];
      if (!ref.allFinite()) continue;
      bool ok = true;
      PlaneMoments m;
      for (int r = br * s; r < (br + 1) * s && ok; ++r) {
        for (int c = bc * s; c < (bc + 1) * s; ++c) {
          const std::size_t i = mesh.index(r, c);
          if (!mesh.vertex(i) || (c + 1 < (bc + 1) * s && !mesh.linked(i, 0)) ||
              (r + 1 < (br + 1) * s && !mesh.linked(i, 2))) {
            ok = false;
            break;
          }
          m.add(mesh.p_FP[i] - ref, mesh.weight(i));
        }
      }
      blocks[b] = m;
      whole[b] = ok;
    }
  }
  const double sigma2 = std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);
  std::vector<double> excess;
  std::vector<double> et;
  std::vector<double> rms_excess;
  std::vector<double> pair_range;  // the pair's centroid's distance from the sensor
  const double vertex_sigma2 = mesh.vertex_sigma_m * mesh.vertex_sigma_m;
  // Block b and its right (k = 0) or lower (k = 2) neighbour, joined along the whole edge.
  const auto pair = [&](int br, int bc, int k) {
    const int nr = k == 0 ? br : br + 1;
    const int nc = k == 0 ? bc + 1 : bc;
    if (nr >= bh || nc >= bw) return;
    const std::size_t a = static_cast<std::size_t>(br) * bw + bc;
    const std::size_t b = static_cast<std::size_t>(nr) * bw + nc;
    if (!whole[a] || !whole[b]) return;
    for (int t = 0; t < s; ++t) {
      const int r = k == 0 ? br * s + t : (br + 1) * s - 1;
      const int c = k == 0 ? (bc + 1) * s - 1 : bc * s + t;
      if (!mesh.linked(mesh.index(r, c), k)) return;
    }
    const Eigen::Vector3d origin = mesh.p_FP[mesh.index(br * s, bc * s)];
    // Both blocks' moments about the same point.
    PlaneMoments ma = blocks[a];
    PlaneMoments mb = blocks[b];
    const Eigen::Vector3d shift =
        mesh.p_FP[mesh.index(nr * s, nc * s)] - mesh.p_FP[mesh.index(br * s, bc * s)];
    mb.ss += shift * mb.s.transpose() + mb.s * shift.transpose() + mb.w * shift * shift.transpose();
    mb.s += mb.w * shift;
    PlaneMoments u = ma;
    u += mb;
    const double e = std::max(0.0, u.fitError() - ma.fitError() - mb.fitError());
    et.push_back(e / sigma2);
    // In range units (the noise is along the rays): the plane's distances over cos^2 of the
    // incidence at the pair's centroid.
    const Eigen::Vector3d centroid = origin + u.s / std::max(u.w, 1e-12);
    pair_range.push_back((centroid - mesh.p_FS).norm());
    const Eigen::Vector3d ray = (centroid - mesh.p_FS).normalized();
    const double cos2 = std::max(0.1, std::pow(u.fit().normal_F.dot(ray), 2));
    rms_excess.push_back(u.fitError() / (std::max(1.0, u.w) * cos2) - vertex_sigma2);
    excess.push_back((e / kChi2Median3 - sigma2) / std::max(1.0, std::min(ma.w, mb.w)));
  };
  for (int br = 0; br < bh; ++br) {
    for (int bc = 0; bc < bw; ++bc) {
      pair(br, bc, 0);
      pair(br, bc, 2);
    }
  }
  out.pairs = excess.size();
  if (excess.size() < params.min_pairs) return out;
  // Per band below: the pairs in order of range (the image's medians do not depend on it).
  std::vector<std::size_t> order(excess.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return pair_range[a] < pair_range[b] || (pair_range[a] == pair_range[b] && a < b);
  });
  std::vector<double> by_range(excess.size());
  for (std::size_t k = 0; k < order.size(); ++k) by_range[k] = excess[order[k]];
  out.median_et_sigma2 = median(et);
  out.excess_m2 = std::max(0.0, median(excess));
  out.rms_m2 = out.excess_m2 > 0.0 ? std::max(0.0, median(rms_excess)) : 0.0;
  if (out.excess_m2 <= 0.0) return out;
  const std::size_t bands = std::clamp<std::size_t>(by_range.size() / params.min_pairs_per_band, 1,
                                                    static_cast<std::size_t>(params.max_bands));
  if (bands < 2) return out;
  for (std::size_t b = 0; b < bands; ++b) {
    const std::size_t lo = by_range.size() * b / bands;
    const std::size_t hi = by_range.size() * (b + 1) / bands;
    const double range_m = pair_range[order[(lo + hi) / 2]];
    std::vector<double> band(by_range.begin() + static_cast<std::ptrdiff_t>(lo),
                             by_range.begin() + static_cast<std::ptrdiff_t>(hi));
    const double v = std::max(out.excess_m2, median(band));
    if (!out.band_range_m.empty() && range_m - out.band_range_m.back() < 1e-6) {
      out.band_excess_m2.back() = 0.5 * (out.band_excess_m2.back() + v);
      continue;
    }
    out.band_range_m.push_back(range_m);
    out.band_excess_m2.push_back(v);
  }
  if (out.band_range_m.size() < 2) {
    out.band_range_m.clear();
    out.band_excess_m2.clear();
  }
  return out;
}

}  // namespace artisan::modeling
