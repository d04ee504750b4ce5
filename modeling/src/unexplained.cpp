#include "artisan/modeling/unexplained.h"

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
  const RangeImage& image = result.smoothed;
  const std::vector<int>& labels = result.quadric_labels;
  ARTISAN_DEMAND(labels.size() == image.size());
  std::unordered_set<int> explained;
  for (const Primitive& p : result.primitives) {
    explained.insert(p.region);
    if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
      explained.insert(box->face_regions.begin(), box->face_regions.end());
    }
  }
  std::unordered_map<int, std::size_t> region_size;
  for (int label : labels) {
    if (label >= 0) ++region_size[label];
  }
  // Voxel key: three 21-bit signed cell indices (+-1e6 cells of voxel_m: +-50 km at 5 cm).
  auto key = [&](const Eigen::Vector3d& p) {
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const auto cell = static_cast<std::int64_t>(std::floor(p[a] / params.voxel_m));
      k = (k << 21) | (static_cast<std::uint64_t>(cell + (1 << 20)) & ((1u << 21) - 1));
    }
    return k;
  };
  std::unordered_set<std::uint64_t> occupied;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!image.valid(i)) continue;
    const int label = labels[i];
    if (label >= 0 && explained.count(label) > 0) continue;
    if (label >= 0 && region_size[label] < params.min_region_points) continue;
    if (label < 0 && params.min_region_points > 1) continue;  // an isolated pixel: a speck
    const Eigen::Vector3d p_F = image.point_F(i);
    if (!p_F.allFinite() || std::abs(p_F.maxCoeff()) > 1e4 || std::abs(p_F.minCoeff()) > 1e4) {
      continue;
    }
    if (occupied.insert(key(p_F)).second) points.push_back(p_F);
  }
  return points;
}

}  // namespace artisan::modeling
