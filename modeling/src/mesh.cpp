#include "artisan/modeling/mesh.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "artisan/common/error.h"
#include "artisan/modeling/moments.h"

namespace artisan::modeling {

std::size_t GridMesh::edgeCount() const {
  std::size_t n = 0;
  for (std::uint8_t l : links) n += static_cast<std::size_t>(std::popcount(l));
  return n / 2;
}

GridMesh buildMesh(const RangeImage& image, double sigma_m, const MeshParams& params) {
  ARTISAN_THROW_UNLESS(params.spacing_factor > 0.0, "mesh: spacing_factor must be > 0, got ",
                       params.spacing_factor);
  ARTISAN_THROW_UNLESS(params.sigma_factor >= 0.0, "mesh: sigma_factor must be >= 0, got ",
                       params.sigma_factor);
  ARTISAN_THROW_UNLESS(sigma_m >= 0.0 && std::isfinite(sigma_m),
                       "mesh: sigma_m must be finite and >= 0, got ", sigma_m);
  GridMesh mesh;
  mesh.width = image.width;
  mesh.height = image.height;
  mesh.p_FS = image.p_FS;
  mesh.sigma_m = sigma_m;
  mesh.vertex_sigma_m = sigma_m * image.noise_scale;
  if (image.sigma_px.size() == image.size()) mesh.sigma_px = image.sigma_px;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mesh.p_FP.assign(image.size(), Eigen::Vector3d(nan, nan, nan));
  mesh.links.assign(image.size(), 0);
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (image.valid(i)) mesh.p_FP[i] = image.point_F(i);
  }
  const int w = image.width;
  const int h = image.height;
  const int step = params.eight_connected ? 1 : 2;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = mesh.index(r, c);
      if (!mesh.vertex(i)) continue;
      // Forward half of the neighbourhood (k = 0..3); the reverse bit is set on the partner.
      for (int k = 0; k < 4; k += step) {
        const int rr = r + kMeshDr[k];
        const int cc = c + kMeshDc[k];
        if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
        const std::size_t j = mesh.index(rr, cc);
        if (!mesh.vertex(j)) continue;
        const float half_chord = std::min(1.0f, 0.5f * (image.ray_F[i] - image.ray_F[j]).norm());
        const double range = 0.5 * (image.range_m[i] + image.range_m[j]);
        const double noise_m = params.sigma_factor * std::max(mesh.sigmaAt(i), mesh.sigmaAt(j));
        const auto threshold_m = [&](double angle_rad) {
          return params.spacing_factor * range * angle_rad + noise_m;
        };
        const double distance_m = (mesh.p_FP[i] - mesh.p_FP[j]).norm();
        // The angle between the rays is 2 asin(half_chord) >= 2 half_chord; asinf is within an
        // ulp (6e-8), so 2 half_chord (1 - 1e-6) is below the angle as computed, and rounding
        // is monotone: a pair closer than the threshold at that angle is linked, the arcsine
        // unneeded (nearly every pair of one surface). The others take the exact test.
        const bool link = distance_m < threshold_m(2.0 * half_chord * (1.0 - 1e-6)) ||
                          distance_m < threshold_m(2.0 * std::asin(half_chord));
        if (link) {
          mesh.links[i] |= static_cast<std::uint8_t>(1U << k);
          mesh.links[j] |= static_cast<std::uint8_t>(1U << (k + 4));
        }
      }
    }
  }
  if (params.vertex_normals) {
    mesh.normal_F.resize(image.size());
    for (std::size_t i = 0; i < image.size(); ++i) mesh.normal_F[i] = meshVertexNormal(mesh, i);
  }
  return mesh;
}

Eigen::Vector3d meshVertexNormal(const GridMesh& mesh, std::size_t i) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!mesh.vertex(i) || std::popcount(mesh.links[i]) < 2) return {nan, nan, nan};
  const int r = static_cast<int>(i) / mesh.width;
  const int c = static_cast<int>(i) % mesh.width;
  PlaneMoments m;
  m.add(mesh.p_FP[i] - mesh.p_FP[i]);
  for (int k = 0; k < 8; ++k) {
    if (mesh.linked(i, k))
      m.add(mesh.p_FP[mesh.index(r + kMeshDr[k], c + kMeshDc[k])] - mesh.p_FP[i]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m.scatter());
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  // Collinear ring (all neighbours on a line): the normal is undefined.
  if (eig.eigenvalues()(1) <= 1e-12 * eig.eigenvalues()(2)) return {nan, nan, nan};
  if (n.dot(mesh.p_FS - mesh.p_FP[i]) < 0) n = -n;
  return n.normalized();
}

}  // namespace artisan::modeling
