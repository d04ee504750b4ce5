#pragma once
/// @file
/// Torus segments: pipe elbows (issue 6). Extraction leaves a bend as two cylinders whose ends
/// meet at an angle (findPipeJoints reports a kElbow joint), or, as often, as one cylinder whose
/// end runs into a curved region that no cylinder or sphere explains (segmentation merges the
/// bend with the other pipe, or splits that pipe lengthwise). Each elbow joint and each free
/// cylinder end seeds a torus: the bend leaves the pipe tangentially, minor radius the pipe's,
/// bend direction (the joint's plane, or a search about the axis), major radius and start (a
/// search) scored on the unexplained pixels near the end; seedTorusFromElbow gives the arc
/// tangent to both axes of a joint.
/// The pixels of the averaged image whose rays meet the seeded tube within a gate, and that
/// neither cylinder explains better, are fitted by maximum likelihood along the sensor's rays
/// (residual = measured range - range where the pixel's ray meets the torus; Huber loss by
/// reweighting; Eigen's unsupported Levenberg-Marquardt), with the covariance of the Jacobian
/// at the optimum scaled by the residual. The torus is kept only when it explains its pixels
/// within the noise and significantly better than the rivals: the two cylinders extended
/// through the bend, a plane, and the best single cylinder through the same pixels.
///
/// Ray-torus intersection (torusHitRange): modeling does not depend on scenes/ and its exact
/// quartic, so it has its own, on the exact signed distance to the tube (distance to the arc
/// minus the minor radius): the ray is sampled over the torus' bounding sphere at steps well
/// under the tube's diameter, the first sign change is bracketed and solved by the Illinois
/// (regula falsi) method to 1e-10 m. A ray that misses the tube is scored through its closest
/// approach (golden-section search between the samples) with the local tube's tangent-ray
/// extension t_c + sqrt(d^2 - r^2) / sin(angle to the tube): the same square-root sensitivity
/// the cylinder and sphere fits use (modeling/uncertainty.h, sphere.h), so a tube too thin for
/// its silhouette rays is penalised and the residual is continuous at the silhouette.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "artisan/modeling/primitive.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {

struct TorusParams {
  bool enabled = true;
  /// Fewer pixels in the bend than this: no torus (a bend seen over a handful of pixels cannot
  /// be told from the pipes' ends). >= 8.
  std::size_t min_points = 40;
  /// The two cylinders' radii may differ by at most this ratio (larger / smaller, >= 1):
  /// beyond it the joint is a reducer, not an elbow.
  double max_radius_ratio = 1.3;
  /// Seeded and fitted major radius over minor radius must lie in [min, max]: a real elbow's
  /// centre line radius is 1-1.5 pipe diameters (2-3 tube radii); a "bend" tighter than the
  /// tube itself is not a torus. Butt-welded elbows (ASME B16.9) are short-radius (R = D = 2 r)
  /// or long-radius (R = 1.5 D = 3 r; all of IODOX's); larger bends are bent pipe, rare in a
  /// cell, and the testbed's clutter fits R = 5.4 r. Defaults 1.2 and 4.
  double min_major_over_minor = 1.2;
  double max_major_over_minor = 4.0;
  /// Pixel selection gate on |measured - hit range|: this many sigmas of the pixel's noise in
  /// the refit rounds (3.5, as the cylinders' support refinement: the Gaussian truncation moves
  /// nothing) ...
  double gate_sigma = 3.5;
  /// ... and in the first round, around the seed, at least this fraction of the minor radius
  /// (the seed's major radius comes from where the straight ends stopped: a few cm off).
  double seed_gate_minor_fraction = 0.5;
  /// The selected angles may extend beyond the seed's sweep by this much at either end, radians
  /// (>= 0), so a seed from ends that stopped early still sees the whole bend.
  double sweep_margin_rad = 0.2;
  int rounds = 3;  ///< selection + fit rounds, >= 1
  /// A free bend's window in the next round ends this far beyond the angle where its pixels
  /// leave the arc for the straight pipe after it (radians, >= 0).
  double end_margin_rad = 0.05;
  /// Also look for a bend at every cylinder end that no joint uses (the other pipe is often
  /// not a cylinder of its own: segmentation merges it with the bend into one region that no
  /// quadric explains). The bend's direction about the axis is then searched over
  /// search_bend_directions, ...
  bool search_free_ends = true;
  int search_bend_directions = 24;  ///< >= 1
  /// ... the major radius over search_major_steps from min to max_major_over_minor tube radii
  /// (both searches score the unclaimed pixels within max(gate, r / 4) of the tube), ...
  int search_major_steps = 14;  ///< >= 2
  /// ... and the bend's start from the pipe's end back along its axis in steps of one tube
  /// radius up to this many (>= 0): the support refinement grows a pipe by up to 3 radii where
  /// its bend goes on (SupportRefinementParams: 3 rounds of 1 radius).
  int search_start_back_radii = 3;
  /// ... and the sweep up to this (radians, (0, 2 pi]): 90 degree elbows and a margin.
  double search_sweep_rad = 1.5707963267948966 + 0.35;
  /// The fitted torus must continue its pipe: its tube radius within this ratio of the pipe's
  /// (>= 1; the fits agree within 2% on 10 cm pipes at 5 m; a false start on a 22 cm clutter
  /// "cylinder" in IODOX gave 1.29), ...
  double max_continuation_ratio = 1.15;
  /// ... its centre line within this many tube radii of the
  /// pipe's end (the pipe's extent may have grown into the bend by a radius) ...
  double max_end_offset_minor = 1.5;  ///< > 0
  /// ... and leaving it within this angle of the axis, radians. Default 15 degrees.
  double max_end_angle_rad = 0.2617993877991494;
  /// The fitted torus must explain its pixels: RMS along the rays <= this many sigma. > 0.
  /// With >= min_points pixels the RMS of a right model is sigma (1 +- 0.11); 2 leaves room for
  /// mixed pixels at the silhouette and rejects a torus bent onto a tank's dished head (IODOX:
  /// 3 sigma there).
  double max_rms_sigma = 2.0;
  /// Elbows are looked for on pipes, not on tanks and vessels: cylinders of a larger radius
  /// (metres, > 0) seed no torus. Default 0.3 m (a 24 inch pipe's outside radius): IODOX's
  /// tanks (r 0.5 m) have dished heads whose knuckle a torus fits.
  double max_minor_radius_m = 0.3;
  /// ... and significantly better than each rival on the same pixels: the likelihood-ratio
  /// statistic n (rms_rival^2 - s^2) / s^2, s = max(rms_torus, sigma), above this. The torus has
  /// two parameters more than a cylinder: under "the rival is as good" the statistic is about
  /// chi^2(2), and 30 is p ~ 3e-7 (the cylinder's and sphere's min_gain). > 0.
  double min_gain = 30.0;
  double huber_sigma = 2.0;  ///< Huber threshold, in sigma, > 0
  int max_iterations = 100;  ///< LM iterations per reweighting round, >= 1
  /// The iterations run on at most this many pixels (an even subsample); 0 = all. The final
  /// RMS and covariance use all of them.
  std::size_t max_refinement_points = 800;
  /// Also test every accepted cylinder for being an elbow's bend itself (replaceBentCylinders):
  /// a region that is mostly a bend passes a cylinder's tests with an inflated radius and an
  /// axis along the bend's chord.
  bool replace_bent_cylinders = true;
  /// ... and when no torus explains such a region but its halves' axes are this far apart
  /// (radians) and 3 of their sigmas, it is no straight pipe either: reported as an
  /// unclassified quadric. Default 15 degrees: the halves of a 30 degree bend; the straight
  /// pipes of the 45 scans in docs/accuracy.md section 12 came out within 8.6 degrees.
  double min_bent_halves_angle_rad = 15.0 * std::numbers::pi / 180.0;
  /// Cylinders of fewer pixels are not tested (>= 8). Default 30, a cylinder's own minimum
  /// (ExtractionParams::min_cylinder_points): from 30 to min_points - 1 pixels a region can
  /// only be found bent (fitTorus needs min_points), not replaced by a torus. Measured: 40
  /// instead left generated cell 8's 31-pixel elbow cylinder (halves 24.5 degrees apart).
  std::size_t min_bent_cylinder_points = 30;
  /// mergeDuplicateTori: the largest rise in chi^2 (sigma^2 units) of two tori fitted as one.
  /// Default 26.1, the 99.9% quantile of chi^2 with 8 degrees of freedom (a torus segment's
  /// parameters: centre, bend normal, both radii, both ends of the sweep). > 0.
  double max_duplicate_error_sigma2 = 26.1;
};

/// The range at which the ray from `origin` along unit `u` first meets the tube of `torus`
/// (open ends; the arc's angle clamped to [0, sweep] so the ends are closed by half-balls for
/// the fit's continuity), extended through the closest approach for a miss (file comment).
/// `hit` (optional) says whether the ray really meets the tube, `in_sweep` whether that hit
/// lies within the segment's sweep (not on a closing half-ball).
struct TorusHit {
  double range_m = 0.0;
  bool hit = false;
  bool in_sweep = false;
};
TorusHit torusHitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                       const TorusSegmentPrimitive& torus);

/// Distance from p_F to the torus segment's centre-line arc minus the minor radius: the signed
/// distance to the tube closed by half-balls (negative inside).
double torusSignedDistance(const TorusSegmentPrimitive& torus, const Eigen::Vector3d& p_F);

struct TorusFitResult {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  TorusSegmentPrimitive torus;
  double rms_m = 0.0;  ///< RMS of the along-ray residuals over all points
  double sigma_minor_radius_m = 0.0;
  double sigma_major_radius_m = 0.0;
  double sigma_position_m = 0.0;  ///< sqrt(trace of the centre's covariance)
  double sigma_axis_rad = 0.0;    ///< sqrt(trace of the bend normal's tilt block)
};

/// Along-ray ML fit of a torus to `points_F` seen from the sensor origin p_FS, starting from
/// `initial` (radii > 0, sweep in (0, 2 pi]). Fitted: the centre, the bend plane's normal
/// (2 tilts), the major and the minor radius; the sweep is kept in the bend plane (the frame's
/// x_T follows the tilted plane) and then set to the angles the points cover. Tests only the
/// fit itself (finite, radii within params, RMS <= max_rms_sigma * sigma_m), not the rivals.
/// Throws artisan::Error on invalid params or sigma_m <= 0.
TorusFitResult fitTorus(const std::vector<Eigen::Vector3d>& points_F, const Eigen::Vector3d& p_FS,
                        double sigma_m, const TorusSegmentPrimitive& initial,
                        const TorusParams& params);

/// The same fit on points of several views (multi-view fusion): each point along its own ray
/// from its own sensor origin, its residual whitened by its own sigma_m; the RMS test is on the
/// whitened residuals, the concavity test per point against its own sensor. fitTorus is this
/// with one origin and one sigma. Throws artisan::Error on invalid params or sigma_m <= 0.
TorusFitResult fitTorusAlongRays(const std::vector<RayPoint>& points,
                                 const TorusSegmentPrimitive& initial, const TorusParams& params);

/// The torus an elbow between cylinders `a` and `b` suggests: bend plane through both axes,
/// minor radius their mean, the arc tangent to both axes at the mean distance of their near
/// ends from the axes' meeting point. !ok with a reason when they do not make an elbow.
struct TorusSeed {
  bool ok = false;
  std::string reason;
  TorusSegmentPrimitive torus;
};
TorusSeed seedTorusFromElbow(const CylinderPrimitive& a, const CylinderPrimitive& b,
                             const TorusParams& params);

/// What replaceBentCylinders decided for one cylinder.
struct BentCylinderDecision {
  std::string cylinder_id;  ///< the cylinder's id before the decision
  std::string torus_id;     ///< the torus that replaced it, when replaced
  std::string quadric_id;   ///< the unclassified quadric it became (bent, no torus), or empty
  bool replaced = false;
  std::string reason;             ///< "a bend" or why the cylinder stays
  double halves_angle_rad = 0.0;  ///< angle between the axes of its two halves' cylinders
  double halves_sigma_rad = 0.0;  ///< ... and its sigma (the halves' axis sigmas combined)
  double gain = 0.0;  ///< the torus' likelihood-ratio statistic over the cylinder (min_gain)
};

/// A "cylinder" that is an elbow's bend: the region's pixels (labels == its region, points of
/// `image`) are split at the median of their axis coordinate and each half is fitted by a
/// cylinder; when their radii agree within max_radius_ratio, the circle through the halves'
/// axis midpoints, tangent to the first half's axis, seeds a torus (minor radius the halves'
/// mean) that is fitted along the rays (fitTorus, all the region's pixels). The cylinder is
/// replaced by the torus (id "tor-k", same region and pixels) when the torus passes its own
/// tests (radii ratio, RMS), its tube radius is the halves' within max_continuation_ratio, and
/// it beats the cylinder on those pixels by min_gain (the likelihood-ratio statistic of
/// findTorusSegments, the cylinder's RMS along the rays as the rival's). When the torus fails
/// its own tests while the halves' axes are min_bent_halves_angle_rad and 3 sigma apart, the
/// cylinder becomes an unclassified quadric (id "quad-k", quadric_id). Cylinders with fewer
/// than min_bent_cylinder_points pixels or longer than a bend can be ((max_major_over_minor
/// search_sweep_rad + 2) radii: the arc of the largest bend and a radius at either end) are
/// left alone; a torus thicker than max_minor_radius_m replaces none (a vessel's head). Throws
/// artisan::Error on invalid params, sigma_m <= 0 or labels of the wrong size.
std::vector<BentCylinderDecision> replaceBentCylinders(std::vector<Primitive>& primitives,
                                                       const RangeImage& image, double sigma_m,
                                                       const std::vector<int>& labels,
                                                       const TorusParams& params);

/// One elbow in two tori: the torus `absorbed_id` (its region `absorbed_region`) was merged
/// into `kept_id`, refitted on both regions' pixels.
struct TorusMerge {
  std::string kept_id;
  std::string absorbed_id;
  int absorbed_region = -1;
  /// (n rms^2 - n_a rms_a^2 - n_b rms_b^2) / sigma^2 of the merge, along the rays.
  double error_increase_sigma2 = 0.0;
};

/// Tori of one elbow: a bend that the quadric stage left in two regions (strips along its
/// sweep, each a "cylinder" along its chord) becomes two tori in replaceBentCylinders. Each
/// pair of torus segments with regions (>= 0) that touch in the image (4-neighbour pixels of
/// `labels`) and whose tubes agree within max_continuation_ratio is fitted as one (fitTorus on
/// both regions' pixels, from the torus of more pixels); the pair is merged into that torus
/// when the union's torus passes its own tests, its tube stays within max_continuation_ratio
/// of both, and it explains both as well as the two do apart: the rise in chi^2 along the
/// rays, at the pixels' median noise, within max_duplicate_error_sigma2. The absorbed
/// primitive is removed; the caller relabels its region. Throws artisan::Error on invalid
/// params, sigma_m <= 0 or labels of the wrong size.
std::vector<TorusMerge> mergeDuplicateTori(std::vector<Primitive>& primitives,
                                           const RangeImage& image, double sigma_m,
                                           const std::vector<int>& labels,
                                           const TorusParams& params);

/// What findTorusSegments decided for each elbow joint.
struct TorusDecision {
  std::string a, b;  ///< the cylinders' ids
  bool ok = false;
  std::string reason;  ///< "accepted" or why not
  std::size_t points = 0;
  double rms_m = 0.0;
  double gain_over_cylinders = 0.0;  ///< likelihood-ratio statistics (TorusParams::min_gain)
  double gain_over_plane = 0.0;
  double gain_over_cylinder = 0.0;
};

/// For every kElbow joint between two cylinders of `primitives` (findPipeJoints), and with
/// search_free_ends for every cylinder end no joint uses: seed (the best of the hypotheses of
/// TorusParams' search on the pixels near the end), select the bend's pixels in `image` (the
/// averaged range image the cylinders came from; per-pixel sigma_px when set, else sigma_m)
/// among those no plane, cylinder, sphere or box claims by `labels` (the quadric region label
/// per pixel of `image`, as ModelResult::quadric_labels; empty = no pixel is claimed), fit and
/// test; accepted tori are appended to `primitives` with ids "tor-1", ... (region -1;
/// point_count = their pixels). Throws artisan::Error on invalid params, sigma_m <= 0 or
/// labels of the wrong size.
std::vector<TorusDecision> findTorusSegments(std::vector<Primitive>& primitives,
                                             const RangeImage& image, double sigma_m,
                                             const std::vector<int>& labels,
                                             const TorusParams& params);

}  // namespace artisan::modeling
