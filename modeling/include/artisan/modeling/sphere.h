#pragma once
/// @file
/// Spheres in curved regions (issue 6). A non-flat quadric region whose cylinder was rejected is
/// tried as a sphere: its general quadric must be an ellipsoid whose three eigenvalues have the
/// same sign and similar magnitudes; the sphere is then refined by maximum likelihood along
/// the sensor's rays (residual = measured range - range where the pixel's ray meets the
/// sphere, analytic; a ray that misses is scored through the tangent ray, as the cylinder fit
/// in modeling/uncertainty.h does) with a Huber loss (Eigen's unsupported Levenberg-Marquardt,
/// iteratively reweighted). The sphere is kept only when it explains the points (RMS within
/// a few sigma) and explains them significantly better than the plane and than the best
/// cylinder through the same points (the tests of extractPrimitives' cylinder).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "artisan/modeling/primitive.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {

struct ExtractionParams;

struct SphereParams {
  bool enabled = true;
  std::size_t min_points = 30;  ///< fewer points: no sphere (>= 5)
  /// Quadric eigen test: the three eigenvalues of the 3x3 part have one sign and
  /// min |lambda| / max |lambda| at least this. Range (0, 1].
  double min_eigen_ratio = 0.3;
  double min_radius_m = 0.02;  ///< > 0
  double max_radius_m = 2.0;   ///< > min_radius_m
  /// The refined sphere must explain the points: RMS along the rays <= this many sigma. > 0.
  double max_rms_sigma = 3.0;
  /// ... and significantly better than the plane and than the cylinder through the same
  /// points: n (rms_rival^2 - s^2) / s^2 with s = max(rms_sphere, region noise) above this
  /// (the significance of ExtractionParams::min_cylinder_gain). > 0.
  double min_gain = 30.0;
  double huber_sigma = 2.0;  ///< Huber threshold, in sigma, > 0
  int max_iterations = 100;  ///< LM iterations per reweighting round, >= 1
  /// The iterations run on at most this many points (an even subsample); 0 = all.
  std::size_t max_refinement_points = 1500;
  /// Two spheres whose centres are closer than this fraction of the smaller radius, with radii
  /// within the same fraction, are one ball split into two regions (two solid balls cannot
  /// overlap so): they are merged and refitted on both regions' points. Range [0, 1).
  double merge_fraction = 0.25;
};

/// The sphere of a general quadric fit, when its eigen-structure is one: centre -A^-1 b / 2
/// and radius^2 = -Q(centre) / mean eigenvalue. !ok with the reason otherwise.
struct QuadricSphere {
  bool ok = false;
  std::string reason;
  SpherePrimitive sphere;
  double eigen_ratio = 0.0;  ///< min |lambda| / max |lambda| (0 when signs differ)
};
QuadricSphere quadricSphere(const std::vector<Eigen::Vector3d>& points_F,
                            const SphereParams& params);

/// A sphere fitted along the rays from the sensor origin p_FS.
struct SphereFitResult {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  SpherePrimitive sphere;
  double rms_m = 0.0;  ///< RMS of the along-ray residuals over all points
  double sigma_radius_m = 0.0;
  double sigma_position_m = 0.0;  ///< sqrt(trace of the centre's covariance)
};

/// Along-ray ML fit of a sphere to `points_F` from `initial` (radius > 0). Tests only the fit
/// itself (finite, radius within params, RMS <= max_rms_sigma * sigma_m), not the rivals.
/// Throws artisan::Error on invalid params or sigma_m <= 0.
SphereFitResult fitSphere(const std::vector<Eigen::Vector3d>& points_F, const Eigen::Vector3d& p_FS,
                          double sigma_m, const SpherePrimitive& initial,
                          const SphereParams& params);

/// The same fit on points of several views (multi-view fusion): each point along its own ray
/// from its own sensor origin, its residual whitened by its own sigma_m; the RMS test is on
/// the whitened residuals (max_rms_sigma), the concavity test per point against its own
/// sensor. fitSphere is this with one origin and one sigma. Throws artisan::Error on invalid
/// params or a point's sigma_m <= 0.
SphereFitResult fitSphereAlongRays(const std::vector<RayPoint>& points,
                                   const SpherePrimitive& initial, const SphereParams& params);

/// The range at which the ray from `origin` along unit `u` meets the sphere, extended through
/// the tangent ray for a miss (the measurement model of fitSphere).
double sphereHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& center, double radius);

/// The whole sphere hypothesis for one region (extractPrimitives' hook): quadric gate, fit,
/// and the gain tests against `plane_rms_m` (the plane's RMS on the same points) and against
/// the best cylinder of fitCylinder (with its acceptance tests relaxed: only its RMS counts),
/// both measured against noise `cmp_sigma_m`. `candidate` says whether the quadric gate
/// passed (a failed candidate is worth reporting; a region that is no ellipsoid is not).
struct SphereDecision {
  bool ok = false;
  bool candidate = false;
  std::string reason;
  Primitive primitive;  ///< shape, fit_rms_m, sigmas (id, region, point_count: the caller's)
};
SphereDecision classifySphere(const std::vector<Eigen::Vector3d>& points_F,
                              const Eigen::Vector3d& p_FS, double sigma_m, double plane_rms_m,
                              double cmp_sigma_m, const ExtractionParams& params,
                              const std::vector<Eigen::Vector3d>* normals_F = nullptr);

/// Merges `candidate` (a sphere of classifySphere, with its region set) into a sphere already
/// in `primitives` that is the same ball (SphereParams::merge_fraction): refitted on both
/// regions' points (`region_points`, indexed by region label), or, if that fit fails, the one
/// with more points is kept. Returns true when merged (the candidate is then not to be added).
bool mergeSameSphere(std::vector<Primitive>& primitives, const Primitive& candidate,
                     const std::vector<std::vector<Eigen::Vector3d>>& region_points,
                     const Eigen::Vector3d& p_FS, double sigma_m, const SphereParams& params);

}  // namespace artisan::modeling
