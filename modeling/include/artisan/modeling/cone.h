#pragma once
/// @file
/// Cones (pipe reducers, nozzles) in curved regions (issue 6). A cone is a cylinder with a
/// nonzero taper, so it is tried where extractPrimitives has a curved region's cylinder, whether
/// that cylinder was accepted (a slight taper it still explains within its RMS test) or rejected
/// (a reducer's taper leaves residuals no cylinder explains). The cone is refined by maximum
/// likelihood along the sensor's rays (residual = measured range - range where the pixel's ray
/// from the sensor origin meets the cone, a quadratic; a ray that misses is scored through the
/// tangent, as the cylinder fit of modeling/uncertainty.h does) with a Huber loss (Eigen's
/// unsupported Levenberg-Marquardt, iteratively reweighted), starting from the cylinder with
/// the slope of the points' distance to its axis against the axis parameter.
///
/// The cone nests the cylinder (slope 0), and false cones on ordinary pipes are the risk, so a
/// cone is kept only when all of these hold (ConeParams): the taper is statistically
/// significant (a likelihood ratio of the cone over the cylinder on the same points and the
/// same residuals, and a Wald test of the radius change against its own sigma), physically
/// meaningful (radius change over the extent and half-angle above stated minima: a real reducer
/// changes the radius by >= 6 mm at >= 5 deg, a pipe does not taper at all), and the cone
/// explains the points within the noise. Otherwise the cylinder is kept unchanged.
///
/// Tie-breaks and edge cases: the parameters are (two axis tilts, two axis offsets, the radius at
/// the points' centroid plane, the slope dr/dt); a hit on the far nappe (radius < 0 there) is
/// not a hit; a ray nearly parallel to the cone's surface lines (the quadratic's leading
/// coefficient ~0) is scored by the orthogonal distance instead. Not merged across views by
/// fusion.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "artisan/modeling/primitive.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {

struct ExtractionParams;
struct CylinderFitResult;

struct ConeParams {
  bool enabled = true;
  std::size_t min_points = 40;  ///< fewer points: no cone (>= 7)
  /// Likelihood-ratio test of the taper (1 extra parameter over the cylinder): the residual
  /// reduction n (rms_cyl^2 - rms_cone^2) / s^2, s = max(rms_cone, region noise), must exceed
  /// this. Under "it is a cylinder" it is chi-square with 1 degree of freedom: 15 is a false
  /// alarm probability of 1e-4 per region, before the Wald and physical tests below, which a
  /// pipe must fail too. Lower than min_cylinder_gain (30) because a one-sided view of a cone
  /// is nearly a tilted cylinder: the e2e reducer (144 points at 5 mm) scores 20. > 0.
  double min_gain = 15.0;
  /// Wald test: |radius change over the extent| / its 1-sigma must be at least this. > 0.
  /// Default 5 (two-sided 6e-7): the covariance is the Gauss-Newton one, close but not exact.
  double min_taper_sigma = 5.0;
  /// Physically meaningful taper, metres: |radius_max_end - radius_min_end| at least this.
  /// Default 5 mm: the smallest standard concentric reducer step (2" x 1 1/2", OD 60.3 ->
  /// 48.3 mm) changes the radius by 6 mm; anything smaller is a pipe. > 0.
  double min_radius_change_m = 0.005;
  /// ... and the half-angle at least this, radians. Default 2 deg: reducers are 5-20 deg,
  /// nozzles more; a long pipe's few-mm radius drift from range-dependent bias is far less. > 0.
  double min_half_angle_rad = 0.035;
  /// The larger end radius must be within [min_radius_m, max_radius_m]; the smaller end >= 0.
  double min_radius_m = 0.01;
  double max_radius_m = 2.0;
  /// Smallest axial extent relative to the mean radius (a ring is not a reducer). >= 0.
  double min_length_over_radius = 0.5;
  /// Smallest visible arc about the axis, radians (the cylinder's min_arc_rad). >= 0.
  double min_arc_rad = 0.6;
  /// The refined cone must explain the points: RMS along the rays <= this many sigma. > 0.
  double max_rms_sigma = 3.0;
  /// ... and leave no structure: the points are binned along the axis (8 bins) and around it
  /// (8 bins); in each binning, sum n_b mean_b^2 / s^2 over the bins (s = the region's noise,
  /// not the cone's RMS), chi-square with ~8 degrees of freedom for a right model, divided by the
  /// bins, must be at most this. Default 4 (chi-square(8) > 32: p ~ 1e-4). A pipe with its reducer
  /// in one region, fitted by one cone, fails it. > 0.
  double max_lack_of_fit = 4.0;
  double huber_sigma = 2.0;  ///< Huber threshold, in sigma, > 0
  int max_iterations = 100;  ///< LM iterations per reweighting round, >= 1
  /// The iterations run on at most this many points (an even subsample); 0 = all.
  std::size_t max_refinement_points = 1500;
};

/// The range at which the ray from `origin` along unit `u` meets the double cone whose radius
/// is `radius_m` + `slope` t at axis parameter t from `axis_point` (unit `axis`), on the
/// nappe where that radius is >= 0, extended through the tangent ray for a miss (the
/// measurement model of fitCone; slope 0 is alongRayHitRange's cylinder). NaN when the ray is
/// (nearly) parallel to the cone's surface lines, where the quadratic degenerates.
double coneHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis, double radius_m,
                    double slope);

struct ConeFitResult {
  bool ok = false;
  std::string reason;   ///< why not, when !ok (the cone below is still the fit, when one ran)
  bool fitted = false;  ///< the refinement converged to finite parameters (cone is meaningful)
  ConePrimitive cone;
  double rms_m = 0.0;                  ///< RMS of the along-ray residuals over all points
  double cylinder_rms_m = 0.0;         ///< the same for the starting cylinder (slope 0)
  double arc_rad = 0.0;                ///< visible arc about the axis
  double half_angle_rad = 0.0;         ///< atan(|slope|)
  double sigma_radius_m = 0.0;         ///< 1-sigma of the radius at the middle of the extent
  double sigma_radius_change_m = 0.0;  ///< 1-sigma of radius_max_end - radius_min_end
  double sigma_axis_rad = 0.0;         ///< sqrt of the tilt block's trace
  double sigma_position_m = 0.0;       ///< sqrt of the axis offset block's trace
  /// Per point: along-ray residual (m), axis parameter (m from the final axis point) and angle
  /// about the axis (rad), for the lack-of-fit test.
  std::vector<Eigen::Vector3d> residual_t_angle;
};

/// Along-ray ML fit of a cone to `points_F` seen from p_FS, from a cylinder (its slope is
/// first estimated from the points). Tests only the fit itself (finite, radii, arc, length,
/// RMS <= max_rms_sigma * sigma_m, convex side), not the taper's significance.
/// Throws artisan::Error on invalid params or sigma_m <= 0.
ConeFitResult fitCone(const std::vector<Eigen::Vector3d>& points_F, const Eigen::Vector3d& p_FS,
                      double sigma_m, const CylinderPrimitive& initial, const ConeParams& params);

/// The same fit on points of several views (multi-view fusion), started from a cone (the
/// best-supported view's): each point's residual along its own ray from its own sensor
/// origin, whitened by its own sigma_m (the multi-origin ML fit, as fitCylinderAlongRays and
/// fitTorusAlongRays). The RMS test is on the whitened residuals (<= max_rms_sigma), the
/// concavity test per point against its own sensor; `rms_m` is the unwhitened along-ray RMS and
/// `cylinder_rms_m` is not computed (0). The taper's significance is not tested again: the
/// views found the cone. Throws artisan::Error on invalid params or a sigma_m <= 0.
ConeFitResult fitConeAlongRays(const std::vector<RayPoint>& points, const ConePrimitive& initial,
                               const ConeParams& params);

/// The whole cone hypothesis for one curved region (extractPrimitives' hook): the fit from
/// `cylinder` (an accepted cylinder, or the relaxed fit of a rejected one) and the taper tests
/// against noise `cmp_sigma_m`. `candidate`: a cone fit converged (worth a rejection line when
/// the cylinder was rejected too).
struct ConeDecision {
  bool ok = false;
  bool candidate = false;
  std::string reason;
  ConeFitResult fit;
  double gain = 0.0;    ///< the likelihood-ratio statistic of the taper (0 when no fit)
  Primitive primitive;  ///< shape, fit_rms_m, sigmas (id, region, point_count: the caller's)
};
ConeDecision classifyCone(const std::vector<Eigen::Vector3d>& points_F, const Eigen::Vector3d& p_FS,
                          double sigma_m, double cmp_sigma_m, const CylinderPrimitive& cylinder,
                          const ConeParams& params);

/// The best cylinder through `points_F` with fitCylinder's acceptance tests relaxed (only how
/// well it explains the points counts): the start of a cone where the cylinder was rejected.
CylinderFitResult relaxedCylinder(const std::vector<Eigen::Vector3d>& points_F,
                                  const Eigen::Vector3d& p_FS, double sigma_m,
                                  const ExtractionParams& params,
                                  const std::vector<Eigen::Vector3d>* normals_F = nullptr);

}  // namespace artisan::modeling
