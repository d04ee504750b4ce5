#pragma once
/// @file
/// Stage 3 (paper section IV.C): the surface mesh from the pixel grid. Neighbouring pixels are
/// connected when their 3-D distance is below a threshold that scales with range and with the
/// angle between their two rays (measured from the data, so any organized scan works), which
/// keeps range discontinuities open.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "artisan/modeling/range_image.h"

namespace artisan::modeling {

struct MeshParams {
  /// 8-neighbour (true) or 4-neighbour (false) connectivity. Default 8.
  bool eight_connected = true;
  /// Connect p, q when |p - q| < spacing_factor * range * angle(ray_p, ray_q)
  /// + sigma_factor * sigma. spacing_factor 4 admits surfaces up to 76 deg incidence.
  double spacing_factor = 4.0;  ///< > 0
  double sigma_factor = 3.0;    ///< >= 0
  /// Fill GridMesh::normal_F (a 3x3 eigen decomposition per vertex, about two thirds of the
  /// stage). reconstruct turns it off: extraction computes the normals it needs (curved
  /// regions' vertices) with meshVertexNormal, the same vectors.
  bool vertex_normals = true;
};

/// Neighbour k of pixel (r, c) is (r + kMeshDr[k], c + kMeshDc[k]); k and k+4 are opposite.
inline constexpr std::array<int, 8> kMeshDr = {0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr std::array<int, 8> kMeshDc = {1, 1, 0, -1, -1, -1, 0, 1};

/// A mesh on the pixel grid: one vertex per valid pixel.
struct GridMesh {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3d> p_FP;  ///< vertex per pixel, metres in F (NaN = none)
  std::vector<std::uint8_t> links;    ///< bit k set: connected to neighbour k
  /// Unit normal per vertex from its 1-ring (towards the sensor), NaN when the ring is
  /// degenerate (fewer than 2 neighbours); empty when MeshParams::vertex_normals is off
  /// (meshVertexNormal gives any of them).
  std::vector<Eigen::Vector3d> normal_F;
  Eigen::Vector3d p_FS = Eigen::Vector3d::Zero();  ///< sensor origin
  /// Range noise of the averaged (unsmoothed) image, metres: the unit of the segmentation
  /// thresholds (smoothing correlates neighbouring vertices, so fit-error increments of the
  /// smoothed vertices scale with this sigma, not with the vertices' own smaller sigma).
  double sigma_m = 0.0;
  /// Noise of the vertices themselves (sigma_m times the smoothing's noise_scale), metres.
  double vertex_sigma_m = 0.0;
  /// Range-dependent sensors: per vertex, the averaged image's noise at that pixel, metres
  /// (RangeImage::sigma_px); empty = sigma_m everywhere.
  std::vector<float> sigma_px;
  /// Correlated error of the surfaces at the scale of regions (waviness.h): the excess variance
  /// per point (weight 1) of a region's plane over the white noise, m^2. 0 (default, and for
  /// white noise) leaves the segmentation's tests as they are; reconstruct sets it from
  /// estimateWaviness.
  double waviness_m2 = 0.0;
  /// Range-dependent correlated error: per vertex, the excess at its range (Waviness::excessAt),
  /// m^2 at weight 1; empty = waviness_m2 everywhere. Only read when waviness_m2 > 0, and only
  /// by segmentPlanes (segmentQuadrics and the flatness and extraction noise keep the image's
  /// figures, see segmentQuadrics).
  std::vector<float> waviness_px;
  /// ... and what it adds to the mean square distance of a region's points from its plane (or
  /// any smooth model of it), m^2 at weight 1 (Waviness::rms_m2); 0 = none.
  double waviness_rms_m2 = 0.0;

  /// Correlated excess variance per point at vertex i, m^2 at weight 1 (waviness_m2 when
  /// there is no per-vertex figure).
  [[nodiscard]] double wavinessAt(std::size_t i) const {
    return waviness_px.size() == size() ? waviness_px[i] : waviness_m2;
  }
  /// Noise of vertex i's averaged range, metres.
  [[nodiscard]] double sigmaAt(std::size_t i) const {
    return sigma_px.size() == size() && std::isfinite(sigma_px[i]) ? sigma_px[i] : sigma_m;
  }
  /// Least-squares weight of vertex i, (sigma_m / sigmaAt(i))^2: weighted fit errors are in
  /// units of sigma_m^2 everywhere in the image, so one threshold serves near and far points.
  [[nodiscard]] double weight(std::size_t i) const {
    const double s = sigmaAt(i);
    return s > 0.0 ? (sigma_m * sigma_m) / (s * s) : 1.0;
  }

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(width) * height; }
  [[nodiscard]] std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * width + col;
  }
  [[nodiscard]] bool vertex(std::size_t i) const { return std::isfinite(p_FP[i].x()); }
  [[nodiscard]] bool linked(std::size_t i, int k) const { return (links[i] >> k) & 1U; }
  [[nodiscard]] std::size_t edgeCount() const;
};

/// Builds the grid mesh of a range image whose noise is sigma_m.
GridMesh buildMesh(const RangeImage& image, double sigma_m, const MeshParams& params);

/// Vertex i's unit normal from its 1-ring, towards the sensor (GridMesh::normal_F[i] as
/// buildMesh computes it); NaN when i is no vertex or its ring is degenerate.
Eigen::Vector3d meshVertexNormal(const GridMesh& mesh, std::size_t i);

}  // namespace artisan::modeling
