#pragma once
/// @file
/// Stage 6 (paper section IV.F): primitives from the quadric patches. Each patch is classified
/// as a plane, a cylinder or an unclassified quadric. A cylinder's axis comes from the
/// eigen-structure of the quadric's 3x3 part and its radius from the quadric parameters (the
/// paper's estimate, kept as radius_quadric_m), then a geometric refinement: a
/// Levenberg-Marquardt fit (Eigen's unsupported NonLinearOptimization) of the residuals along
/// each ray from the sensor origin, the maximum-likelihood estimate for range noise, with a
/// Huber loss by iteratively reweighting.
///
/// Expected failures are results: a candidate that fails a test is reported in `rejected` with
/// its reason; no primitive ever carries NaN parameters.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "artisan/modeling/cone.h"
#include "artisan/modeling/mesh.h"
#include "artisan/modeling/primitive.h"
#include "artisan/modeling/segmentation.h"
#include "artisan/modeling/sphere.h"

namespace artisan::modeling {

enum class CylinderRefinement {
  kNone,        ///< keep the quadric-derived cylinder
  kOrthogonal,  ///< residual = distance to the axis - radius
  kAlongRay,    ///< residual = measured range - range of the ray's hit (ML for range noise)
};

struct ExtractionParams {
  std::size_t min_plane_points = 30;     ///< fewer points: no plane (range >= 3)
  std::size_t min_cylinder_points = 30;  ///< fewer points: no cylinder (range >= 9)
  /// Regions smaller than this are dropped silently (noise specks), not reported as rejected.
  std::size_t min_reported_points = 15;
  /// Quadric eigen test for a cylinder: |lambda_axis| / |lambda_max| below this. Range (0, 1).
  double max_axis_eigen_ratio = 0.3;
  /// The two cross-section eigenvalues: same sign and min/max above this. Range (0, 1].
  double min_cross_section_ratio = 0.2;
  double min_radius_m = 0.005;  ///< > 0
  double max_radius_m = 2.0;    ///< > min_radius_m: "radius absurd" beyond
  /// Smallest visible arc of the cross-section (largest angular gap subtracted), radians.
  double min_arc_rad = 0.6;
  /// Smallest axial extent relative to the radius (a ring is not a pipe). Range >= 0.
  double min_length_over_radius = 1.0;
  /// The refined cylinder must explain the points: RMS residual <= this many sigma. > 0.
  double max_cylinder_rms_sigma = 3.0;
  /// ... and its points must determine the radius: the fit's sigma of the radius (from its
  /// covariance) at most this fraction of the radius, i.e. the curvature 1 / r is non-zero at
  /// 1 / ratio sigmas. A strip of pixels one or two wide along a thin pipe, or a few dozen points
  /// on a wall, is explained by any radius from the true one to metres (a line is tangent to
  /// every cylinder); the fit then settles anywhere in that valley. Measured on the testbed at
  /// the paper's noise (seeds 1-3, session 7): such fits had sigma_r / r of 0.25-1.5 (a 1" pipe
  /// fitted at r 11.7-17 cm, 30 wall points at r 20 cm); every pipe found had 0.08 or less.
  /// Range > 0; infinity turns the test off. Default 1/3 (3 sigma). A singular covariance
  /// (NaN sigma) is not judged here: requiring a finite sigma rejected a noise-free fit in
  /// FitCylinder.RecoversRadiusAlongRays, whose numerical Jacobian came out rank-deficient.
  double max_radius_sigma_ratio = 1.0 / 3.0;
  /// ... and significantly better than the plane through the same points: the residual
  /// reduction n (rms_plane^2 - s^2) / s^2 with s = max(rms_cyl, region noise) (a chi-square
  /// with 2 extra parameters under the plane hypothesis; the noise bound keeps a cylinder fitted
  /// into correlated noise from looking significant) must exceed this. Range > 0. Default 30.
  double min_cylinder_gain = 30.0;
  /// The noise those comparisons (and the corner test below) are made against: the band's
  /// spatial estimate (the median over the region's pixels of their sigma) or, on (default)
  /// for an averaged sequence whose mesh shows no correlated error (GridMesh::waviness_rms_m2
  /// 0), the region's own frame-to-frame noise where that is lower: the median over its pixels
  /// of RangeImage::temporal_var_m2, corrected to a mean. The spatial estimate is a median
  /// over windows, which in a cluttered scene hold curvature and edges: 3-5% above the noise
  /// on the testbed, 76% above it in the IODOX cell (8.8 mm against 5.0 mm at 2 cm, 16
  /// frames), where a pipe a few pixels across deviates from its plane by less than that.
  bool temporal_noise_reference = true;
  /// The plane of that comparison is fitted and measured along the rays from the sensor, like
  /// the cylinder (kAlongRay; the maximum-likelihood plane for range noise). False: the
  /// orthogonal least-squares plane, whose residuals are the range noise times the incidence
  /// cosine, so that a pipe's oblique flanks made it look flatter than the noise the cylinder
  /// is judged against. Ignored (orthogonal) for the other refinements. Default false (the
  /// orthogonal plane): along the rays, measured on synthetic scans (session 6), found 9 more
  /// of the testbed's 48 visible pipes over seeds 1-12 but 9 more false cylinders (a 1" pipe
  /// at r 11.7 cm, a 10 cm square post as r 18 cm), so it is opt-in
  /// (`artisan model --plane-along-rays`).
  bool plane_residuals_along_rays = false;
  /// ... and not explained significantly better by two planes meeting at a corner (a box's or
  /// an I-beam's edge seen obliquely), compared in the cylinder's cross-section: the cylinder
  /// is rejected when its own cross-section RMS is above the region noise and
  /// n (rms_arc^2 - rms_corner^2) / s^2, s = max(rms_corner, region noise), exceeds this.
  /// Range > 0. Default 30 (the same significance as min_cylinder_gain).
  double max_corner_gain = 30.0;
  /// The corner rival measured along the rays (kAlongRay only), as the cylinder's own fit is:
  /// each of the two planes (parallel to the cylinder's axis, split where the points ordered
  /// by angle about the axis change face) is fitted along the rays, and the cylinder is
  /// rejected when n (rms_cylinder^2 - rms_corner^2) / s^2, s = max(rms_corner, region noise),
  /// exceeds max_corner_gain_along_rays, whether or not the cylinder's own RMS is above the
  /// noise. The cross-section test above measures orthogonal residuals, which on a pipe's
  /// flanks are below the range noise, so it never runs on a 10 cm square post seen nearly
  /// face-on (one face and a grazing sliver of the next), which a r 5 cm cylinder fits within
  /// the noise along the rays. Default false: measured (session 8, README "Opt-in
  /// detectors") it takes out the testbed's posts that `--region-split` splits off, but also
  /// thin pipes (4.8 cm pipe A and the 1" pipe D, 2-5 pixels across at 5.5 m), where two
  /// lines fit the few columns as well as an arc (`artisan model --corner-along-rays`).
  bool corner_residuals_along_rays = false;
  /// Range > 0. Default 10: the testbed's posts gave 6-34, pipes B and C -5 to -154, pipe A
  /// 0.4-69 (6 cm noise, 16 frames, seeds 1-12).
  double max_corner_gain_along_rays = 10.0;
  /// A cylinder is the rounded edge of a flat face (a carton's or a box's edge smoothed by the
  /// sensor, a "fillet"), not a pipe, when a plane mesh-connected to its region along at least
  /// `min_fillet_links` links is parallel to its axis (normal within fillet_max_angle_rad of
  /// perpendicular to it), tangent to it with the axis behind the plane (signed distance of the
  /// axis -radius, within max(fillet_tolerance_radii * radius, 3 region sigma)), and extends
  /// beyond it (fewer than half of the plane's points lie on the cylinder's surface; a strip of
  /// a large tank that segmented as a plane lies on it), and meets it at the tangent line (the
  /// mean radial direction of the shared boundary within fillet_max_boundary_angle_rad of the
  /// plane's normal), along the edge (the cylinder's pixels on the shared boundary cover at
  /// least fillet_min_axial_coverage of its extent along the axis, gaps up to three times their
  /// median spacing bridged: a face rounds into an edge along the edge's length, while support
  /// posts touching a pipe from below meet it over the posts' widths only). A pipe beside a wall
  /// or on a floor has its axis in front of that plane, so it passes. Set `reject_fillets`
  /// false to keep them.
  bool reject_fillets = true;
  double fillet_max_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;           ///< (0, pi/2)
  double fillet_tolerance_radii = 0.25;                                          ///< > 0
  double fillet_max_boundary_angle_rad = 30.0 * 3.14159265358979323846 / 180.0;  ///< (0, pi)
  std::size_t min_fillet_links = 3;                                              ///< >= 1
  double fillet_min_axial_coverage = 0.5;                                        ///< (0, 1]
  /// A non-flat region whose plane RMS is within this many vertex sigmas
  /// (GridMesh::vertex_sigma_m) is reported as a plane. > 0.
  double max_plane_rms_sigma = 2.0;
  /// ... and so is one that a plane explains once its stray points are trimmed: at least this
  /// fraction of its points within 3 vertex sigmas of the plane (three rounds of least squares
  /// on the inliers), their RMS within max_plane_rms_sigma vertex sigmas; the plane, its outline,
  /// point count and RMS are the inliers'. Mixed pixels along a pipe's silhouette and the
  /// smoothing's bend at a depth edge had made such regions fail the untrimmed test, and they
  /// were reported as unclassified quadrics: on the testbed at the paper's noise (seeds 1-12,
  /// session 9) 20.9k points of wall in quadrics of up to 2357 points, some with a plane RMS
  /// of 2.7 vertex sigmas whose inliers' RMS is within the noise. The box faces' test
  /// (BoxParams::min_inlier_fraction). Range (0, 1]; above 1 turns it off.
  double min_plane_inlier_fraction = 0.85;
  CylinderRefinement refinement = CylinderRefinement::kAlongRay;
  /// Huber threshold of the refinement, in sigma. > 0.
  double huber_sigma = 2.0;
  int max_iterations = 100;  ///< LM iterations per reweighting round, >= 1
  /// The refinement iterates on at most this many points (an even subsample of larger regions;
  /// final RMS, weights and covariance use all points). 0 = all. Default 1500: the fit's
  /// precision is limited by the arc and the noise long before that.
  std::size_t max_refinement_points = 1500;
  /// Leftover outliers (a strip of a support post or a tee's branch that the quadric merge
  /// joined to a pipe's region): a cylinder rejected by its own fit's tests (radius absurd or
  /// too small, not explaining the points, radius undetermined, arc or length too short) is
  /// fitted again by fitCylinderTrimmed, and that fit is judged by the same tests on the points
  /// it explains, the plane and corner rivals included. Measured on the testbed at the paper's
  /// noise: a 42-pixel strip of a post below pipe B (748 points) pulled the least-squares fit
  /// to a radius of 562 m. On by default since session 13, with trimmed_end_zone_fraction.
  /// Also (session 14) a cylinder that passes its own tests but loses to the plane while its
  /// RMS is above max_trimmed_rms_sigma times the noise (a strip of what lies behind the pipe
  /// lifts it to the plane's): refitted, it is kept when it beats the plane on its inliers and
  /// they are at least 2 min_cylinder_points (a second chance needs twice the support; below
  /// that, the fits that came back were elbows' bends). Measured on 45 scans (testbed at 6 cm,
  /// generated cells and IODOX at 2 and 6 cm): measurable cylinders found 136 -> 142 of 219,
  /// false cylinders 14 -> 14.
  bool trimmed_refit = true;
  /// ... and a trimmed fit is rejected when most of its stray points lie at an end: beyond the
  /// first or last this fraction of its inliers along the axis. Strays from something that
  /// crosses the pipe (a post, a support, a branch) lie along it; strays that continue past an
  /// end are where the pipe turns or ends (an elbow's bend, a reducer, a flange), and the
  /// trimmed cylinder would run on into them. Range [0, 0.5); 0 turns the test off. Default
  /// 0.1 (tests/e2e/elbow.yaml: all 10 strays of the horizontal pipe's region at its bend end;
  /// the testbed's pipe B: its post strip within its length).
  double trimmed_end_zone_fraction = 0.1;
  /// ... when they are at least this many: fewer are the pipe's own mixed pixels at its end
  /// (the testbed's pipe A at the paper's noise: 2 strays of 174 points, both at its ends,
  /// had rejected it on seeds 14, 16 and 18; found now on 14, on 16 and 18 it then falls short
  /// of min_cylinder_gain, 26.6), not the surface it turns into (the elbow's bend
  /// in tests/e2e/elbow.yaml: 10). Range >= 1. Default 5 (45 scans: measurable cylinders found
  /// 142 -> 145 of 219, false cylinders 14 -> 14).
  std::size_t trimmed_end_min_strays = 5;
  /// Its gate: points farther than this many sigmas of their noise from the trimmed fit's model
  /// are left out of it. > huber_sigma. Default 4: a Gaussian residual passes it but for 6e-5.
  double trim_sigma = 4.0;
  /// ... and the fit is kept only when at least this fraction of the region's points pass the
  /// gate: stray points left over, not a second surface. Range (0, 1]. Default 0.85.
  double min_trimmed_inlier_fraction = 0.75;
  /// ... and its inliers must be explained at their noise: RMS at most this many sigmas (the
  /// part within trim_sigma of a Gaussian has an RMS of 0.9997 sigma; the margin is for the
  /// noise estimate's own error). > 0. Default 1.25.
  double max_trimmed_rms_sigma = 1.25;
  /// Its start: the best of this many circles through three points (fixed-seed samples) in
  /// the cross-section about each axis candidate. >= 1.
  int trimmed_samples = 128;
  QuadricNormalization normalization = QuadricNormalization::kTaubin;
  /// A non-flat region whose cylinder is rejected is tried as a sphere (modeling/sphere.h).
  SphereParams sphere;
  /// A curved region's cylinder, accepted or rejected for not explaining the points, is tried
  /// as a cone (modeling/cone.h) and replaced by it only when the taper is significant.
  ConeParams cone;
};

struct RejectedCandidate {
  int region = -1;     ///< quadric region label
  std::string kind;    ///< "plane", "cylinder", "sphere", "cone"
  std::string reason;  ///< e.g. "arc too short: 0.31 rad < 0.6 rad"
  std::size_t point_count = 0;
};

struct Extraction {
  std::vector<Primitive> primitives;
  std::vector<RejectedCandidate> rejected;
};

/// Classifies each quadric region of `quadrics` and fits its primitive. Tests use the mesh's
/// noise (mesh.sigma_m). When `unsmoothed` (the averaged image before spatial smoothing, same
/// pixel grid) is given, cylinders are refined on its points (smoothing flattens curvature)
/// with its noise `unsmoothed_sigma_m`.
Extraction extractPrimitives(const GridMesh& mesh, const QuadricSegmentation& quadrics,
                             const ExtractionParams& params, const RangeImage* unsmoothed = nullptr,
                             double unsmoothed_sigma_m = 0.0);

/// A cylinder fit to points seen from `p_FS`, for callers and tests.
struct CylinderFitResult {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  CylinderPrimitive cylinder;
  double rms_m = 0.0;    ///< RMS of the final residuals (the refinement's kind)
  double arc_rad = 0.0;  ///< visible arc of the cross-section
  double sigma_radius_m = 0.0;
  double sigma_axis_rad = 0.0;
  double sigma_position_m = 0.0;
  /// fitCylinderTrimmed: 1 for each point the cylinder explains (within its trimming gate), 0
  /// for the stray ones left out of its fit, RMS, arc and extent. Empty for fitCylinder (all).
  std::vector<std::uint8_t> inlier;
};

/// The paper's cylinder from a general quadric fit (section IV.F): axis = eigenvector of the
/// smallest |eigenvalue| of the 3x3 part, radius^2 = -Q(x0) / mean(cross-section eigenvalues)
/// with x0 the centre. radius_m is NaN (with a reason) when the eigen-structure is not a
/// cylinder's; axis_F is always the smallest-|eigenvalue| direction when the fit is ok.
struct QuadricCylinder {
  QuadricFit quadric;
  Eigen::Vector3d axis_F = Eigen::Vector3d::UnitZ();
  double radius_m = std::numeric_limits<double>::quiet_NaN();
  std::string reason;
};
QuadricCylinder quadricCylinder(const std::vector<Eigen::Vector3d>& points_F,
                                const ExtractionParams& params);

/// Cylinder fit of `points_F` seen from the sensor origin p_FS. The general quadric is fitted
/// first; when its eigen-structure is a cylinder (one near-zero eigenvalue, two of one sign)
/// its radius is cylinder.radius_quadric_m (the paper's estimate; NaN otherwise). The
/// refinement starts from a circle fit about each axis candidate, the quadric's
/// smallest-|eigenvalue| direction and, when `normals_F` is given, the direction most
/// perpendicular to the surface normals (robust when the partial-view quadric is not a
/// cylinder at high noise), and keeps the lowest RMS.
/// `params` with fitCylinder's acceptance tests off (any arc, length, radius, RMS and radius
/// sigma; at least `n_points` points): for a rival or starting cylinder, judged only by how
/// well it explains the points.
ExtractionParams withCylinderAcceptanceOff(ExtractionParams params, std::size_t n_points);

CylinderFitResult fitCylinder(const std::vector<Eigen::Vector3d>& points_F,
                              const Eigen::Vector3d& p_FS, double sigma_m,
                              const ExtractionParams& params,
                              const std::vector<Eigen::Vector3d>* normals_F = nullptr);

/// fitCylinder robust to a minority of stray points: each axis candidate's start is the
/// circle in its cross-section that the most points lie within 2 sigma of (circles through
/// three points), and the refinement leaves out the points beyond params.trim_sigma sigma of
/// the current model in every round (weights from the start on, so they never pull the fit).
/// The candidate of least trimmed loss (mean of min(residual^2, (trim_sigma sigma)^2)) is
/// kept; it is rejected when fewer than params.min_trimmed_inlier_fraction of the points pass
/// the gate, and otherwise judged as fitCylinder's is, on its inliers (result.inlier).
CylinderFitResult fitCylinderTrimmed(const std::vector<Eigen::Vector3d>& points_F,
                                     const Eigen::Vector3d& p_FS, double sigma_m,
                                     const ExtractionParams& params,
                                     const std::vector<Eigen::Vector3d>* normals_F = nullptr);

}  // namespace artisan::modeling
