#pragma once
/// @file
/// Maximum-likelihood cylinder fit under the scanner's measurement model, from one or several
/// sensor origins, with its covariance.
///
/// A range scanner measures rho_i = rho*(ray_i) + e_i with e_i ~ N(0, sigma_i^2) ALONG the ray
/// from its own sensor origin p_FS_i (Hebert and Krotkov 1992; the Perceptron of the paper
/// "Sensor-based interior modeling", section IV). The ML estimate of a cylinder minimises
///   sum_i ((rho_i - rho_hit_i(theta)) / sigma_i)^2
/// with rho_hit_i the range at which ray i meets the cylinder theta. Points of several views
/// keep their own origins and sigmas, so one fit serves single-view refinement and multi-view
/// fusion alike. A ray the model misses is scored by extending the hit range symmetrically
/// through the tangent ray (the same square-root sensitivity on both sides of the silhouette),
/// as extractPrimitives does.
///
/// The covariance is s^2 (J'J)^-1 of the whitened residuals at the optimum with
/// s^2 = chi^2 / (n - 5) (the residual variance; ~1 when the sigmas are right), the Gauss-Newton
/// (Fisher information) approximation. It is checked against trials in
/// tests/modeling/uncertainty_test.cpp.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "artisan/modeling/primitive.h"

namespace artisan::modeling {

/// One measured point with the origin of its ray and its range noise.
struct RayPoint {
  Eigen::Vector3d p_FP = Eigen::Vector3d::Zero();  ///< measured point, metres in F
  Eigen::Vector3d p_FS = Eigen::Vector3d::Zero();  ///< sensor origin of its ray, metres in F
  double sigma_m = 0.01;                           ///< range noise of this point, metres, > 0
};

struct AlongRayFitParams {
  /// Huber threshold on the whitened residual (in sigmas), by iterative reweighting. > 0.
  /// Default 3: at most a percent of Gaussian residuals are downweighted, so the estimate and
  /// its covariance stay the Gaussian ML's while gross outliers (mixed pixels) lose influence.
  double huber_sigma = 3.0;
  /// Reweighting rounds (each a full Levenberg-Marquardt run), >= 1.
  int reweight_rounds = 3;
  /// Function evaluations per LM run (Eigen's maxfev), >= 10.
  int max_function_evaluations = 600;
};

/// Result of the along-ray fit. `covariance` is over (axis tilt 1, axis tilt 2, position 1,
/// position 2, radius): tilts in radians about the initial axis' perpendicular basis, positions
/// in metres in the plane perpendicular to the axis.
struct AlongRayCylinderFit {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  CylinderPrimitive cylinder;
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  double chi2_per_dof = 0.0;  ///< s^2: the whitened residual variance
  double rms_m = 0.0;         ///< RMS of the (unwhitened) along-ray residuals
  double sigma_radius_m = 0.0;
  double sigma_axis_rad = 0.0;    ///< sqrt(trace of the tilt block): total axis tilt
  double sigma_position_m = 0.0;  ///< sqrt(trace of the position block): total axis offset
  std::size_t point_count = 0;
};

/// Fits a cylinder to `points` starting from `initial` (axis, a point on it, radius: e.g.
/// fitCylinder's result or a view's primitive). Extents are recomputed from the points; the axis
/// point is reported at the middle of the extent. Fewer than 6 points, a non-finite start or a
/// diverged fit are results (!ok, with a reason); throws artisan::Error on invalid params or a
/// non-positive sigma.
AlongRayCylinderFit fitCylinderAlongRays(const std::vector<RayPoint>& points,
                                         const CylinderPrimitive& initial,
                                         const AlongRayFitParams& params = {});

/// The range at which the ray from `origin` along unit `u` meets the infinite cylinder
/// (point, unit axis, radius), extended through the silhouette for a miss (see the file
/// comment). The measurement model of the fit, exposed for the error prediction and tests.
double alongRayHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                        const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis,
                        double radius);

/// Where the ray from `origin` along unit `u` first meets the infinite cylinder (point, unit
/// axis, radius), without the silhouette extension: the range along the ray, the axial
/// coordinate from `axis_point`, and the outward unit normal there. nullopt for a miss, a ray
/// along the axis, a hit behind the origin, or an origin inside the cylinder.
struct RayCylinderHit {
  double range_m = 0.0;
  double axial_m = 0.0;
  Eigen::Vector3d normal_F = Eigen::Vector3d::Zero();
};
std::optional<RayCylinderHit> rayCylinderHit(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& u,
                                             const Eigen::Vector3d& axis_point,
                                             const Eigen::Vector3d& axis, double radius);

}  // namespace artisan::modeling
