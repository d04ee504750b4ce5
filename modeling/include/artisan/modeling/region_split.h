#pragma once
/// @file
/// Beyond the paper: a quadric region whose cylinder is rejected may hold a pipe merged with
/// what touches it (a support post under it, the branch of a tee, a flat face behind it). The
/// quadric merge admits such a union when a general quadric fits it within the threshold; no
/// cylinder explains it. This stage looks inside each such region for its dominant cylinder by
/// consensus (RANSAC over oriented point pairs on the mesh, Schnabel et al. 2007's cylinder
/// hypothesis), refines it on its inliers, and splits the largest mesh-connected set of inliers
/// off as a region of its own. Extraction then judges the parts with its usual tests: the
/// split only proposes; no cylinder is accepted here.
///
/// Deterministic: the sampling's generator is seeded from `seed` and the region label.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "artisan/modeling/extraction.h"
#include "artisan/modeling/mesh.h"
#include "artisan/modeling/segmentation.h"

namespace artisan::modeling {

struct RegionSplitParams {
  /// Off (default): the paper's chain, each quadric region one candidate. On, measured on
  /// synthetic scans (session 6): more pipes found in the IODOX cell (13 -> 15 of 42 over three
  /// views) but more false cylinders on the testbed (1 -> 6 over seeds 1-12), so it is opt-in
  /// (`artisan model --region-split`).
  bool enabled = false;
  /// Regions with fewer points are not searched: a split must leave a cylinder-sized part and
  /// a remainder. Default 60 (twice ExtractionParams::min_cylinder_points). >= 18.
  std::size_t min_region_points = 60;
  /// Oriented point pairs sampled per region (each one cylinder hypothesis). Default 256: a
  /// pipe holding a third of a region's points is hit by a good pair with probability
  /// 1 - (1 - 0.3^2 * 0.5)^256 > 0.99999. >= 1.
  int hypotheses = 256;
  /// The second point of a pair lies within this many pixels (rows and columns) of the first:
  /// pairs on one surface are likelier nearby. Default 6. >= 1.
  int pair_window_px = 6;
  /// The two normals of a pair at least this far apart: the axis n1 x n2 is ill-conditioned
  /// for near-parallel normals. Default 15 deg. Range (0, pi/2).
  double min_pair_angle_rad = 15.0 * std::numbers::pi / 180.0;
  /// A point is an inlier of a hypothesis when its distance from the surface is within this
  /// many of its vertex noise sigma ... Default 3. > 0.
  double inlier_sigma = 3.0;
  /// ... and its mesh normal within this angle of the radial direction. Default 45 deg (the
  /// 1-ring normals of a noisy, smoothed pipe a few pixels wide scatter by tens of degrees).
  /// Range (0, pi/2].
  double max_normal_angle_rad = 45.0 * std::numbers::pi / 180.0;
  /// Refits of the best hypothesis on its inliers (fitCylinder), each followed by a new inlier
  /// set: a long pipe's inliers under a hypothesis whose axis is a few degrees off end short of
  /// its ends. Default 2. >= 0.
  int refinements = 2;
  /// The split is made only when the cylinder part holds at least min_cylinder_points (of the
  /// extraction) and the remainder at least this fraction of the region: a cylinder on
  /// (nearly) the whole region was already judged. Default 0.05. Range (0, 1).
  double min_remainder_fraction = 0.05;
  /// Rounds of split + extraction: a remainder can hold another pipe (a tee's branch).
  /// Default 3. >= 1.
  int max_rounds = 3;
  std::uint32_t seed = 1;
};

/// One split: `cylinder_points` of quadric region `region` moved to the new region
/// `new_region`; `remainder_points` stay.
struct RegionSplit {
  int region = -1;
  int new_region = -1;
  std::size_t cylinder_points = 0;
  std::size_t remainder_points = 0;
  double radius_m = 0.0;  ///< the consensus cylinder's radius (its refit on the inliers)
};

/// Searches each of `candidates` (quadric region labels) for a dominant cylinder and splits it
/// off (appending a region to `quadrics`, relabelling its pixels). Returns the splits made.
/// `extraction` supplies the radius bounds and min_cylinder_points. Throws artisan::Error on
/// out-of-range parameters or a candidate label outside `quadrics`.
std::vector<RegionSplit> splitMixedRegions(const GridMesh& mesh, QuadricSegmentation& quadrics,
                                           const std::vector<int>& candidates,
                                           const RegionSplitParams& params,
                                           const ExtractionParams& extraction);

/// Beyond the paper: walking a rejected quadric region's merges back. The quadric merge joins
/// patches in order of E_T, and a union of two pipes at a tee, or of a pipe and the post under
/// it, can stay within the threshold that a general quadric allows while no cylinder explains
/// it. Its patches were joined one merge at a time (QuadricSegmentation::history), and the
/// merge that crossed from one object to another is the one whose two sides fit far better
/// apart than together. reconstruct() undoes that merge in each region whose cylinder
/// extraction rejected (among the merges leaving two parts that can each hold a cylinder),
/// extracts again, and goes on undoing merges of the parts that are still rejected, up to
/// max_depth merges deep. Then the parts that are still not curved are tried pairwise
/// together (max_regroup_probes). Where no part of a region (or of the regions its parts were
/// joined with) comes out as a curved primitive, the region is restored whole.
struct MergeBackoffParams {
  /// Off by default (measured below); `artisan model --merge-backoff`.
  bool enabled = false;
  /// A merge is undone only when each of its two parts holds at least this many points (one
  /// must be able to hold a cylinder). Default 30 (ExtractionParams::min_cylinder_points). >= 1.
  std::size_t min_part_points = 30;
  /// Merges undone at most, counted down one branch of a region's merge tree. Default 4. >= 1.
  int max_depth = 4;
  /// After the walk, the parts that are still no curved primitive are tried pairwise as one
  /// region (neighbours through the mesh, longest shared boundary first, at most this many
  /// extractions); a pair is joined where the union comes out curved. A pipe that the planar
  /// stage cut lengthwise into strips, each strip merged with something else (the testbed's
  /// B: its top with the tee's branch, its bottom with the posts), comes back only so.
  /// 0 turns it off. Default 16. >= 0.
  int max_regroup_probes = 16;
};

/// One undone merge: the patches of quadric region `region` that the undone merge had joined
/// to it (the merge's `drop` side) now form region `new_region`.
struct MergeBackoff {
  int region = -1;
  int new_region = -1;
  std::size_t kept_points = 0;   ///< points left in `region`
  std::size_t split_points = 0;  ///< points moved to `new_region`
  /// E(region) - E(kept) - E(split) before the split, m^2 (undoWorstQuadricMerge's E).
  double error_reduction_m2 = 0.0;
};

/// Undoes the merge among the patches of quadric region `region` (per
/// QuadricSegmentation::history) whose undoing lowers the fit error most: of the merges whose
/// two sides hold at least `min_part_points` each, the one for which E(region) - E(side) -
/// E(rest) is largest, E the error segmentQuadrics scores a patch set by (a Taubin quadric's,
/// a single patch's plane's). The patches that merge joined on (its `drop` side's set at that
/// time) become a new region, appended to `quadrics` with its pixels relabelled; the rest, with
/// what later merges added to either side, stays. Each part's `flat` is decided again
/// (isFlatPatchSet). Returns std::nullopt when no merge qualifies (one patch, or no cut leaves
/// two such parts). Throws artisan::Error when `region` is out of range or the labels do not
/// match the mesh.
std::optional<MergeBackoff> undoWorstQuadricMerge(const GridMesh& mesh,
                                                  const PlanarSegmentation& planar,
                                                  QuadricSegmentation& quadrics, int region,
                                                  std::size_t min_part_points,
                                                  const QuadricSegmentationParams& params);

}  // namespace artisan::modeling
