#pragma once
/// @file
/// Multi-view fusion: the primitives reconstructed from several sensor poses of one scene (each a
/// frame sequence averaged and modelled by reconstruct()) merged into one set, each merged object
/// refit on the points of every view that saw it. "Sensor-based interior modeling" (the paper in
/// ../shared/seeds) names multiple views as future work: one view sees at most half a pipe and
/// loses what its neighbours occlude.
///
/// Association (union-find over all primitive pairs, also within one view, so a pipe split by
/// an occluder is joined):
/// - cylinders: sameCylinder of modeling/association.h (axes within an angle, each segment's
///   middle near the other's axis line, radii close, the axial segments overlapping or a short
///   gap apart);
/// - planes: normals within max_normal_angle_rad (either orientation), offsets within
///   max_plane_offset_m, and outlines whose bounding rectangles in the plane overlap (grown by
///   plane_overlap_margin_m).
/// Merged cylinders are refit by fitCylinderAlongRays on all their points, each with its own
/// view's sensor origin and sigma (the multi-origin along-ray ML fit), started from the member
/// with the most points, then trimmed (outlier_gate_sigma, trim_rounds); extents are recomputed
/// from the kept points (the union). Then every fused cylinder is measured on each view that
/// sees it, not only on its members' points: refit on the pixels its model explains in every
/// view's averaged image (refineCylinderOnViews, modeling/support.h; cross_view_support), each
/// pixel left to the cylinder that explains it best, so a pipe one view found gets the pixels
/// of the views whose segmentation merged it with a neighbour or missed it (the testbed from
/// three poses, seeds 1-12: mean |radius error| 2.79 -> 0.99 mm). Merged planes are
/// a least-squares plane through all points (range noise is unbiased for a plane) with the
/// convex outline of all points. Spheres (centres and radii within SphereParams::merge_fraction)
/// are refit on all their points along each point's own ray (fitSphereAlongRays), and so are
/// elbows (centres within the tube radius, bend planes parallel, radii agreeing), from the
/// best-supported one with its arc grown over the others' (fitTorusAlongRays). Cones (their
/// mean-radius cylinders one by sameCylinder, radii agreeing at each other's middle) are merged
/// into their best-supported member with the extent grown over the others' and refit on all
/// their points along each point's own ray (fitConeAlongRays). Boxes (axes paired up, centres
/// close: max_box_axis_angle_rad, box_centre_fraction) are merged into the best-supported one,
/// each of its six faces moved to the median of the merged faces' points that lie on it, so
/// that opposite faces seen from different poses give the size. Quadric patches are passed
/// through. A failed refit
/// keeps the best-supported member (noted in `notes`).
///
/// All views must share the frame F (scan files of a site are all in the site's frame; the
/// simulator's in the world). Pose refinement is not done: poses are taken as known.

#include <Eigen/Geometry>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "artisan/common/organized_scan.h"
#include "artisan/modeling/association.h"
#include "artisan/modeling/cone.h"
#include "artisan/modeling/primitive.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/modeling/sphere.h"
#include "artisan/modeling/support.h"
#include "artisan/modeling/torus.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {

/// One view: its primitives (frame F) and, per primitive, its supporting points.
struct ViewModel {
  std::string name;  ///< for messages and provenance (e.g. the first scan file)
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();  ///< the view's sensor pose in F
  std::vector<Primitive> primitives;
  std::vector<std::vector<RayPoint>> support;  ///< same size as primitives
  double sigma_m = 0.0;                        ///< range noise of the averaged image
  /// The view's temporally averaged image (frame F), for the cross-view support of fused
  /// cylinders; empty: this view gives only its primitives' own support.
  RangeImage image;
};

/// The view of one reconstruction: supporting points of primitive k are the pixels of
/// result.quadric_labels equal to primitives[k].region (a box: to its face_regions), taken from
/// `averaged` (the temporally averaged, unsmoothed image of the same ROI, as the extraction refines
/// cylinders on), with origin averaged.p_FS and sigma result.sigma_m. Throws artisan::Error when
/// `averaged` does not match the result's ROI.
ViewModel makeViewModel(const ModelResult& result, const RangeImage& averaged,
                        const Eigen::Isometry3d& X_FS, std::string name);

/// reconstruct() on frames of one pose, then makeViewModel (re-averaging the frames). The
/// cylinders' extents are not carried on behind occluders here
/// (SupportRefinementParams::max_occluded_extension_m is set to 0): fusion's refit on every
/// view's pixels fills what one view's occluders hid, and an extent carried on in one view
/// gathered other objects' pixels in the others.
ViewModel reconstructView(const std::vector<OrganizedScan>& frames_same_pose,
                          const ReconstructionParams& params, std::string name);

struct FusionParams {
  /// Which cylinders are one (modeling/association.h), across and within views.
  CylinderAssociationParams cylinders;
  double max_normal_angle_rad = 5.0 * std::numbers::pi / 180.0;  ///< (0, pi/2]
  double max_plane_offset_m = 0.05;                              ///< > 0
  double plane_overlap_margin_m = 0.1;                           ///< >= 0
  /// Cylinder refits are trimmed: points with |along-ray residual| beyond this many sigmas of
  /// the current fit are dropped and the fit repeated (segmentation leaks at junctions). > 0.
  double outlier_gate_sigma = 3.0;
  int trim_rounds = 3;  ///< >= 0; 0 = no trimming
  AlongRayFitParams fit;
  /// Each fused cylinder is then refit on the pixels its model explains in every view that
  /// has an image (refineCylinderOnViews, modeling/support.h), not only on its members' own
  /// points: a pipe one view found is measured on the others too, where their segmentation
  /// merged it with a neighbour or missed it. Kept when its support holds at least
  /// min_support_fraction of the members' points and the radius stays within
  /// max_radius_ratio; `enabled` false: members' points only.
  SupportRefinementParams cross_view_support = [] {
    SupportRefinementParams p;
    p.extent_growth_radii = 0.0;
    return p;
  }();
  /// Spheres: one ball when centres and radii agree within spheres.merge_fraction of the
  /// smaller radius; a merged ball is refit (fitSphereAlongRays) with these params. The same
  /// fraction bounds the two radii of elbows (torus segments) that are one.
  SphereParams spheres;
  /// Elbows are one when their centres are within the larger tube radius and their bend
  /// planes within this angle (either orientation). (0, pi/2].
  double max_torus_normal_angle_rad = 15.0 * std::numbers::pi / 180.0;
  /// A merged elbow is refit (fitTorusAlongRays) with these params.
  TorusParams tori;
  /// A merged reducer is refit (fitConeAlongRays) with these params.
  ConeParams cones;
  /// Boxes are one when each axis of one has an axis of the other within this angle
  /// (either sign), (0, pi/4] ...
  double max_box_axis_angle_rad = 10.0 * std::numbers::pi / 180.0;
  /// ... and their centres are within this fraction of the larger size along each axis,
  /// (0, 1]. Default 0.25: two views of one box measure it alike; a neighbouring box is a
  /// whole size away.
  double box_centre_fraction = 0.25;
  /// A merged box's face is placed at the median offset of its points when it has at least
  /// this many (>= 1); the two faces of an axis, seen from different poses, then give its
  /// size, where one view had to take the far face from the other visible face's extent.
  std::size_t min_box_face_points = 20;
};

struct FusedPrimitive {
  Primitive primitive;
  /// The merged originals: (view index, primitive index in that view).
  std::vector<std::pair<int, int>> members;
  std::vector<RayPoint> points;  ///< all supporting points
  /// A cylinder refit on every view's pixels (cross_view_support): how many of `points` came
  /// from each view, in the views' order (a view need not hold a member to give pixels).
  /// Empty otherwise.
  std::vector<std::size_t> points_per_view;
};

struct FusionResult {
  std::vector<FusedPrimitive> primitives;
  std::vector<std::string> notes;  ///< e.g. refits that failed
};

/// Associates, merges and refits (see the file comment). Throws artisan::Error on
/// out-of-range params or a view whose support does not match its primitives.
FusionResult fuseViews(const std::vector<ViewModel>& views, const FusionParams& params = {});

}  // namespace artisan::modeling
