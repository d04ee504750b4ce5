#pragma once
/// @file
/// Beyond the paper: each extracted cylinder is refit on the pixels its model explains, not
/// only on the region that segmentation gave it.
///
/// Which pixels end up in a pipe's region depends on their noise: region growing keeps the
/// pixels that agree with the planes and quadrics being merged and leaves out the others, most
/// often near the silhouette where neighbouring ranges differ most. Fitting the survivors is a
/// fit to a noise-selected sample, biased like any truncated sample (measured on the testbed's
/// pipe B at 6 cm noise, 16 frames: +5 mm mean radius error over seeds, 3x its stated sigma).
/// The support is therefore chosen again by the model itself: every pixel of the averaged
/// image whose ray meets the cylinder within its extent and whose range lies within a wide,
/// symmetric gate of the hit range (so no side of the noise is preferred), and the cylinder is
/// refit on those by the along-ray maximum-likelihood fit (fitCylinderAlongRays), a few
/// rounds. A pixel whose ray meets the cylinder sees the cylinder unless something is in front
/// of it, which the gate rejects.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "artisan/modeling/primitive.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {

struct SupportRefinementParams {
  bool enabled = true;
  /// Gate on |measured - hit range|, in sigmas of the pixel's range noise. > 0. Default 3.5:
  /// wide enough that the truncation of Gaussian noise moves nothing (0.05% of a pipe's own
  /// pixels fall outside), narrow enough to reject what stands in front of or behind the pipe.
  double gate_sigma = 3.5;
  /// Refit rounds (support chosen again by each round's model), >= 1.
  int rounds = 3;
  /// A refit is kept only when its support holds at least this fraction of the region's own
  /// points (the model lost the pipe otherwise). Range (0, 1].
  double min_support_fraction = 0.5;
  /// Each round may extend the cylinder along its axis by this many radii at either end, where
  /// the pipe goes on beyond its segmented region. >= 0.
  double extent_growth_radii = 1.0;
  /// Rays passing within this many pixel footprints (range x angular pitch) of the model's
  /// silhouette are left out. >= 0.
  double silhouette_band_px = 1.0;
  /// ... but only for pipes of at least this many bands' radius (6 footprints across by
  /// default); thinner ones keep their silhouette rays in every round. >= 0.
  double min_banded_radius_px = 3.0;
  /// A refit whose radius differs from the extracted cylinder's by more than this factor
  /// (either way) has lost the pipe (its support a flat patch, its radius tens of metres) and
  /// is not kept. > 1. Default 2.
  double max_radius_ratio = 2.0;
  /// A pixel that another cylinder (not one along the same line) explains better is left to
  /// it: its ray meets that cylinder within its extent, nearer to the measured range. Near a
  /// tee both the branch and the run meet the rays.
  bool leave_pixels_to_rivals = true;
  /// One view (refineCylinderSupport): after the refit, the cylinder's extent is carried on
  /// along its axis through what hides it, up to this far beyond either end (metres; 0 turns
  /// it off); the fit itself is kept (refitting on the longer support, measured on 23
  /// synthetic scans in session 9, moved pipe C by -1.4..+1.3 mm but thin pipes by up to 16
  /// mm). Only pipes whose radius is at least gate_sigma of their noise are extended: a
  /// thinner one's gate takes in the wall or floor beside it as its own surface. Walking out from
  /// each end in steps of max(radius, 2 footprints) along the axis, over the rays that meet the
  /// cylinder there (within 60 degrees of its normal): a step where the pixels measure it
  /// (within the gate) moves the end on to the farthest of them; a step where they measure
  /// something in front of it (a post, another pipe) is passed over; the walk stops at a step
  /// where more than a fifth of the rays (3 or more) measure beyond it (the pipe is not there:
  /// its true end, the wall behind), at a step no ray meets, and at a sphere, box or cone on
  /// the axis (a valve body between two pipes). A pipe behind a support otherwise ends at the
  /// support's shadow, and what lies beyond it is left to regions that segmented as planes or
  /// unclassified quadrics. (Multi-view fusion fills occluded parts from the other views.)
  double max_occluded_extension_m = 3.0;
  /// One view: the radius and position sigmas also carry what the silhouette rays do to the
  /// fit. The final model is refitted once on its core alone (the rays more than
  /// silhouette_band_px footprints inside its silhouette), and the changes of radius and of
  /// axis position are added in quadrature to sigma_radius_m and sigma_position_m, less the
  /// change the core's own noise explains (a core fit on fewer rays moves by noise of variance
  /// sigma_core^2 - sigma_all^2 even where the silhouette rays are right). The
  /// along-ray model takes a pixel's range for its centre ray's hit, which fails where the beam
  /// footprint straddles the silhouette: a ray that misses the pipe while most of its footprint
  /// is on it widens the fit to take it in, and a thin pipe's radius leans on exactly those
  /// rays. Measured on 23 synthetic scans (session 11): the 95% radius interval held the true
  /// radius for 47 of 66 cylinders found without this, 53 with the change made by a band of
  /// 0.5 footprints; `iowest` line-5-pipe-3 (r 7.62 cm, 2.4 footprints) fits 8.55 cm on every
  /// ray, 7.65 cm on its core. A core of fewer than 6 points, a failed fit, or one whose radius
  /// moved by more than max_radius_ratio adds nothing.
  bool silhouette_sensitivity = true;
  AlongRayFitParams fit;
};

/// What refineCylinderSupport did to one cylinder.
struct SupportRefinement {
  std::size_t primitive = 0;  ///< index into the primitives
  std::size_t region_points = 0;
  std::size_t support_points = 0;
  double radius_before_m = 0.0;
  double radius_after_m = 0.0;
  bool refit = false;  ///< false: kept as extracted (too little support, or the fit failed)
  /// silhouette_sensitivity: the core refit's radius, and the changes of radius and axis
  /// position added to the sigmas, each less the part the core's own noise explains (NaN and 0
  /// when it was not measured).
  double radius_core_m = std::numeric_limits<double>::quiet_NaN();
  double silhouette_radius_shift_m = 0.0;
  double silhouette_position_shift_m = 0.0;
  /// The pixels the final model explains (image pixel indices): the refit's support, or with
  /// an extension (max_occluded_extension_m) the longer model's.
  std::vector<std::size_t> pixels;
};

/// The pixels of one image that a cylinder model explains, by the rule above: the ray meets the
/// model within its extent (grown by extent_growth_radii), passes inside the silhouette band
/// (outside it too when `last_round` or the pipe is few footprints wide), its range is within
/// gate_sigma of the hit range, and no clearly nearer neighbour mixes its return.
struct CylinderSupport {
  std::vector<std::size_t> pixels;  ///< image pixel indices
  std::vector<RayPoint> points;     ///< the same pixels, with their origin and sigma
};
/// Throws artisan::Error on a non-positive sigma_m (the noise of pixels without sigma_px).
CylinderSupport collectCylinderSupport(const RangeImage& image, double sigma_m,
                                       const CylinderPrimitive& model, bool last_round,
                                       const SupportRefinementParams& params);

/// Refits every cylinder of `primitives` in place on its model-chosen support in `image` (the
/// temporally averaged range image the cylinders were extracted from; per-pixel sigma_px when
/// set, else `sigma_m`), then carries each one's extent on through what hides it
/// (max_occluded_extension_m) and refits it there. Planes and quadrics are left alone. Throws
/// artisan::Error on invalid params or a non-positive sigma_m.
std::vector<SupportRefinement> refineCylinderSupport(std::vector<Primitive>& primitives,
                                                     const RangeImage& image, double sigma_m,
                                                     const SupportRefinementParams& params);

/// The extent of `model` carried on along its axis through what hides it in `image`, by the walk
/// of SupportRefinementParams::max_occluded_extension_m; `bodies` (spheres, boxes, cones: their
/// centres and half sizes) stop it. The model's own extent when nothing extends it.
std::pair<double, double> extentThroughOcclusions(const RangeImage& image, double sigma_m,
                                                  const CylinderPrimitive& model,
                                                  const std::vector<CompactBody>& bodies,
                                                  const SupportRefinementParams& params);

/// One view's averaged image (frame F) and its range noise, for refineCylinderOnViews.
struct ViewImage {
  const RangeImage* image = nullptr;
  double sigma_m = 0.0;  ///< > 0: the noise of pixels without sigma_px
};

struct MultiViewSupportFit {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  AlongRayCylinderFit fit;
  std::vector<RayPoint> points;  ///< the final support, all views
  /// The same support per view, in `views` order: image pixel indices.
  std::vector<std::vector<std::size_t>> pixels;
};

/// The support refinement over several views: each round takes, from every view's image, the
/// pixels the current model explains (collectCylinderSupport) and refits on all of them with
/// each point's own origin and sigma (fitCylinderAlongRays). So a cylinder found in one view is
/// measured on every view that sees it, also those whose segmentation merged it with a
/// neighbour or missed it. With leave_pixels_to_rivals, a pixel that one of `others` (not
/// along the same line as `start`) explains better is left out. The rounds stop when the support is
/// below `min_points` (or 6), the fit fails, or the radius moves from `start`'s by more than
/// max_radius_ratio; the result is the last round that passed, not ok (with the reason) when
/// none did. Throws artisan::Error on invalid params or a view without an image.
MultiViewSupportFit refineCylinderOnViews(const CylinderPrimitive& start,
                                          const std::vector<ViewImage>& views,
                                          const std::vector<CylinderPrimitive>& others,
                                          std::size_t min_points,
                                          const SupportRefinementParams& params);

}  // namespace artisan::modeling
