#include "artisan/modeling/registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <vector>

#include "artisan/common/error.h"

namespace artisan::modeling {

namespace {

/// The fixed view's points, for nanoflann.
struct Cloud {
  std::vector<Eigen::Vector3d> points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points.size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return points[i](static_cast<Eigen::Index>(dim));
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*bb*/) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3>;

/// Surface normal at a valid pixel: the smallest principal direction of its neighbours within
/// `radius` pixels on the same surface (range within `max_jump` x range x pixel distance of its
/// own); NaN with fewer than 8 of them or a degenerate spread. A window, not a cross product of
/// two differences: at 1.5 cm noise on a 2 cm pixel spacing neighbour differences point
/// anywhere.
Eigen::Vector3d windowNormal(const RangeImage& image, int r0, int c0, int radius, double max_jump) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t i = image.index(r0, c0);
  const double rho = image.range_m[i];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  int n = 0;
  for (int r = std::max(0, r0 - radius); r <= std::min(image.height - 1, r0 + radius); ++r) {
    for (int c = std::max(0, c0 - radius); c <= std::min(image.width - 1, c0 + radius); ++c) {
      const std::size_t j = image.index(r, c);
      if (!image.valid(j)) continue;
      const double steps = std::max(std::abs(r - r0), std::abs(c - c0));
      if (std::abs(image.range_m[j] - rho) > max_jump * rho * steps + 1e-9) continue;
      const Eigen::Vector3d p = image.point_F(j);
      sum += p;
      sum_sq.noalias() += p * p.transpose();
      ++n;
    }
  }
  if (n < 8) return {nan, nan, nan};
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = sum_sq / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  if (!(eig.eigenvalues()(1) > 4.0 * std::max(eig.eigenvalues()(0), 0.0))) return {nan, nan, nan};
  return eig.eigenvectors().col(0).normalized();
}

}  // namespace

Registration registerViews(const RangeImage& fixed, const RangeImage& moving,
                           const RegistrationParams& params) {
  ARTISAN_THROW_UNLESS(params.max_iterations >= 1,
                       "registration: max_iterations must be >= 1, got ", params.max_iterations);
  ARTISAN_THROW_UNLESS(params.max_correspondence_m > 0 && params.min_correspondence_m > 0 &&
                           params.gate_rms_factor > 0,
                       "registration: correspondence gates must be > 0, got ",
                       params.max_correspondence_m, ", ", params.min_correspondence_m, ", ",
                       params.gate_rms_factor);
  ARTISAN_THROW_UNLESS(params.max_points >= 10, "registration: max_points must be >= 10, got ",
                       params.max_points);
  ARTISAN_THROW_UNLESS(params.min_correspondences >= 6,
                       "registration: min_correspondences must be >= 6, got ",
                       params.min_correspondences);
  ARTISAN_THROW_UNLESS(params.min_information_ratio > 0 && params.min_information_ratio < 1,
                       "registration: min_information_ratio must be in (0, 1), got ",
                       params.min_information_ratio);
  Registration out;
  // Per-pixel angular pitch, for the normals' depth-jump test.
  double pitch = 0.0;
  if (fixed.width > 1) {
    const std::size_t i = fixed.index(fixed.height / 2, fixed.width / 2 - 1);
    const Eigen::Vector3f& a = fixed.ray_F[i];
    const Eigen::Vector3f& b = fixed.ray_F[i + 1];
    if (a.allFinite() && b.allFinite()) {
      pitch = std::acos(std::clamp(static_cast<double>(a.dot(b)), -1.0, 1.0));
    }
  }
  const double max_jump = std::max(4.0 * pitch, 1e-3);
  Cloud cloud;
  std::vector<Eigen::Vector3d> normals;
  for (int r = 0; r < fixed.height; ++r) {
    for (int c = 0; c < fixed.width; ++c) {
      if (!fixed.valid(fixed.index(r, c))) continue;
      const Eigen::Vector3d n = windowNormal(fixed, r, c, 4, max_jump);
      if (!n.allFinite()) continue;
      cloud.points.push_back(fixed.point_F(fixed.index(r, c)));
      normals.push_back(n);
    }
  }
  std::vector<Eigen::Vector3d> src;
  for (std::size_t i = 0; i < moving.size(); ++i) {
    if (moving.valid(i)) src.push_back(moving.point_F(i));
  }
  if (cloud.points.size() < params.min_correspondences || src.size() < params.min_correspondences) {
    out.reason = "too few points: " + std::to_string(cloud.points.size()) + " fixed, " +
                 std::to_string(src.size()) + " moving";
    return out;
  }
  if (src.size() > params.max_points) {
    std::vector<Eigen::Vector3d> sub;
    const double step = static_cast<double>(src.size()) / static_cast<double>(params.max_points);
    for (std::size_t k = 0; k < params.max_points; ++k) {
      sub.push_back(src[static_cast<std::size_t>(static_cast<double>(k) * step)]);
    }
    src = std::move(sub);
  }
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double gate = params.max_correspondence_m;
  for (int it = 0; it < params.max_iterations; ++it) {
    out.iterations = it + 1;
    // Normal equations of r = n . (R p + t - q) in the increment (omega, dt).
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    std::size_t pairs = 0;
    double sum_sq = 0;
    for (const Eigen::Vector3d& p0 : src) {
      const Eigen::Vector3d p = T * p0;
      std::uint32_t index = 0;
      double dist2 = 0;
      if (tree.knnSearch(p.data(), 1, &index, &dist2) != 1 || dist2 > gate * gate) continue;
      const Eigen::Vector3d& n = normals[index];
      const double res = n.dot(p - cloud.points[index]);
      Eigen::Matrix<double, 6, 1> j;
      j << p.cross(n), n;
      h.noalias() += j * j.transpose();
      g.noalias() += j * res;
      sum_sq += res * res;
      ++pairs;
    }
    out.correspondences = pairs;
    if (pairs < params.min_correspondences) {
      out.reason = "too little overlap: " + std::to_string(pairs) + " pairs within " +
                   std::to_string(gate) + " m < " + std::to_string(params.min_correspondences);
      return out;
    }
    out.rms_m = std::sqrt(sum_sq / static_cast<double>(pairs));
    // Conditioning, in units where rotations and translations are comparable (the points'
    // spread as the lever arm).
    {
      Eigen::Matrix<double, 6, 6> hn = h;
      const double lever = std::sqrt(std::max(
          h.block<3, 3>(0, 0).trace() / std::max(h.block<3, 3>(3, 3).trace(), 1e-12), 1e-12));
      hn.block<3, 3>(0, 0) /= lever * lever;
      hn.block<3, 3>(0, 3) /= lever;
      hn.block<3, 3>(3, 0) /= lever;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(hn);
      const double ratio = eig.eigenvalues()(0) / std::max(eig.eigenvalues()(5), 1e-300);
      if (!(ratio > params.min_information_ratio)) {
        out.reason = "the geometry does not fix the pose (information ratio " +
                     std::to_string(ratio) + "): one plane, parallel planes or one cylinder";
        return out;
      }
    }
    // Uncertainty of the pose from this iteration's pairs: s^2 H^-1, s the residual RMS.
    {
      const Eigen::Matrix<double, 6, 6> cov =
          out.rms_m * out.rms_m * h.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
      out.sigma_rotation_rad = std::sqrt(std::max(0.0, cov.block<3, 3>(0, 0).trace()));
      out.sigma_translation_m = std::sqrt(std::max(0.0, cov.block<3, 3>(3, 3).trace()));
    }
    const Eigen::Matrix<double, 6, 1> x = h.ldlt().solve(-g);
    if (!x.allFinite()) {
      out.reason = "singular normal equations";
      return out;
    }
    const Eigen::Vector3d omega = x.head<3>();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (omega.norm() > 0) {
      step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    }
    step.translation() = x.tail<3>();
    T = step * T;
    gate = std::max(params.min_correspondence_m, params.gate_rms_factor * out.rms_m);
    if (x.tail<3>().norm() < params.converged_translation_m &&
        omega.norm() < params.converged_rotation_rad) {
      break;
    }
  }
  out.ok = true;
  out.X_FF = T;
  out.translation_m = T.translation().norm();
  out.rotation_rad = Eigen::AngleAxisd(T.linear()).angle();
  return out;
}

}  // namespace artisan::modeling
