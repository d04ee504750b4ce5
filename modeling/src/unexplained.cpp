#include "artisan/modeling/unexplained.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <variant>

#include "artisan/common/error.h"

namespace artisan::modeling {

std::vector<Eigen::Vector3d> unexplainedPoints(const ModelResult& result,
                                               const UnexplainedPointsParams& params) {
  ARTISAN_THROW_UNLESS(std::isfinite(params.voxel_m) && params.voxel_m > 0,
                       "unexplained points: voxel_m must be > 0, got ", params.voxel_m);
  ARTISAN_THROW_UNLESS(params.support_window_px >= 1,
                       "unexplained points: support_window_px must be >= 1, got ",
                       params.support_window_px);
  ARTISAN_THROW_UNLESS(std::isfinite(params.support_sigmas) && params.support_sigmas > 0,
                       "unexplained points: support_sigmas must be > 0, got ",
                       params.support_sigmas);
  const RangeImage& image = result.smoothed;
  const std::vector<int>& labels = result.quadric_labels;
  ARTISAN_DEMAND(labels.size() == image.size());
  // Regions whose primitive is geometry the collision world holds; an unclassified quadric is
  // only an equation, so its returns stay obstacles.
  std::unordered_set<int> explained;
  for (const Primitive& p : result.primitives) {
    if (std::holds_alternative<QuadricPrimitive>(p.shape)) continue;
    explained.insert(p.region);
    if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
      explained.insert(box->face_regions.begin(), box->face_regions.end());
    }
  }
  std::unordered_map<int, std::size_t> region_size;
  for (int label : labels) {
    if (label >= 0) ++region_size[label];
  }
  const double sigma_m =
      result.sigma_smoothed_m > 0.0 ? result.sigma_smoothed_m : std::max(result.sigma_m, 0.0);
  const double range_tol_m = params.support_sigmas * sigma_m;
  // Whether pixel i's surface continues into a neighbouring return (it is no speck).
  const auto supported = [&](std::size_t i) {
    const int row = static_cast<int>(i) / image.width;
    const int col = static_cast<int>(i) % image.width;
    const double r_i = image.range_m[i];
    const Eigen::Vector3f& ray_i = image.ray_F[i];
    const int k = params.support_window_px;
    for (int r = std::max(0, row - k); r <= std::min(image.height - 1, row + k); ++r) {
      for (int c = std::max(0, col - k); c <= std::min(image.width - 1, col + k); ++c) {
        const std::size_t j = image.index(r, c);
        if (j == i || !image.valid(j)) continue;
        const double lateral_m =
            r_i * static_cast<double>((ray_i - image.ray_F[j]).norm());  // chord ~ angle
        if (std::abs(r_i - image.range_m[j]) <= range_tol_m + 2.0 * lateral_m) return true;
      }
    }
    return false;
  };
  // Voxel key: three 21-bit signed cell indices (+-1e6 cells of voxel_m: +-50 km at 5 cm).
  std::unordered_set<std::uint64_t> occupied;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!image.valid(i)) continue;
    const int label = labels[i];
    if (label >= 0 && explained.count(label) > 0) continue;
    const bool surface = label >= 0 && region_size[label] >= params.min_region_points;
    if (!surface && params.min_region_points > 1 && !supported(i)) continue;  // a speck
    const Eigen::Vector3d p_F = image.point_F(i);
    if (!p_F.allFinite() || std::abs(p_F.maxCoeff()) > 1e4 || std::abs(p_F.minCoeff()) > 1e4) {
      continue;
    }
    Eigen::Vector3d cell;
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      cell[a] = std::floor(p_F[a] / params.voxel_m);
      const auto index = static_cast<std::int64_t>(cell[a]);
      key = (key << 21) | (static_cast<std::uint64_t>(index + (1 << 20)) & ((1u << 21) - 1));
    }
    if (occupied.insert(key).second)
      points.push_back(((cell.array() + 0.5) * params.voxel_m).matrix());
  }
  return points;
}

}  // namespace artisan::modeling
