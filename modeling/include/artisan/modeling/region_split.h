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
#include "artisan/modeling/range_image.h"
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

/// Beyond the paper: a pipe a few pixels across cut lengthwise into strips. The planar stage
/// grows facets along a pipe's axis, each as flat as the noise allows, and on a pipe 3-6 pixels
/// across they are strips one or two pixels thick. A strip one pixel thick is a line of points,
/// which a plane through it (and the rays) fits exactly; its one-sided normals are undefined
/// (oneSidedNormal), the quadric stage's continuity test cannot pass, and extraction makes each
/// strip a plane: a 3" pipe seen from 10 m comes out as three planes. This stage tries pairs of
/// adjacent regions that are no curved primitive as one region, and joins a pair when
///   - the quadric stage could not judge their boundary: at least half of its mesh edges have
///     an undefined one-sided normal on one side (where it could, its merge had the union to
///     judge), and of the edges where both are defined at least half are continuous (no
///     crease, the quadric stage's test);
///   - their union is not flat (isFlatPatchSet);
///   - extraction, with all its tests, makes a cylinder of the union (the neighbours it sees
///     are the flat ones, what its fillet test needs); and
///   - the cylinder explains the union nearly as well as each strip's own plane explains the
///     strip: E_T = chi^2(cylinder, a + b) - chi^2(plane, a) - chi^2(plane, b) is at most
///     max_error_increase_sigma2, at the pair's noise (noiseVariance in region_split.cpp: the
///     frames' own spread where the image has it). A plane's chi^2 counts as at least its
///     n - 3 degrees of freedom: a line's plane fits its noise exactly. The cylinder has one
///     parameter fewer than the two planes; two planes meeting at a crease, or a flat strip
///     beside a curved one, leave the cylinder a systematic error over every point.
/// Pairs go in order of their shared boundary's share of the larger region (the strips of a
/// pipe share their whole length). A joined union then grows over its other neighbouring
/// strips, one at a time, while extraction still makes a cylinder of it and the boundary shows
/// no crease; each step's E_T (the union's new cylinder against its old one plus the strip's
/// plane) is reported, not tested: a cylinder on two strips of a pipe four pixels across is
/// loose (r 0.164 m for a 0.076 m pipe on IODOX `west`), and its chi^2 is no fair rival.
struct StripJoinParams {
  /// Off by default (`artisan model --strip-joins`). Measured on the 45 scans of
  /// docs/accuracy.md section 13: measurable pipes found 145 -> 149, false cylinders 6 -> 7,
  /// false tori 1 -> 2 (generated cell 2: a pipe's strip joined with its elbow's).
  bool enabled = false;
  /// Regions with fewer points take no part (QuadricSegmentationParams::min_patch_points, the
  /// quadric graph's). >= 3.
  std::size_t min_strip_points = 12;
  /// At least this many mesh edges on the shared boundary. Default 3
  /// (QuadricSegmentationParams::min_boundary_edges). >= 1.
  std::size_t min_boundary_edges = 3;
  /// Extractions tried at most (pairs and growth steps), each a cylinder fit on a union: about
  /// 40 ms on IODOX. Default 16: on the 45 scans of docs/accuracy.md section 13 the pairs that
  /// were joined came at probes 1-10. >= 0.
  int max_probes = 16;
  /// The largest E_T of a pair, chi^2 units. Default 16, the planar stage's merge threshold
  /// (PlanarSegmentationParams::merge_threshold_sigma2). > 0.
  double max_error_increase_sigma2 = 16.0;
  /// One-sided normals' window half-width and the continuity angle are the quadric stage's
  /// (QuadricSegmentationParams::normal_window_px, max_boundary_normal_angle_rad).
};

/// One kept union: quadric region `region` (the survivor) absorbed `absorbed`, in order.
struct StripJoin {
  int region = -1;
  std::vector<int> absorbed;
  std::size_t points = 0;  ///< the union's
  /// E_T of each join, chi^2 units (the first: both strips; then each growth step).
  std::vector<double> error_increase_sigma2;
};

/// StripJoinParams. `extraction` is the current extraction of `quadrics` (made from `planar`;
/// a pair whose union is flat, isFlatPatchSet, is not tried), `averaged` the
/// unsmoothed averaged image (its sigma_px, else sigma_m, weighs the points). Joined regions are
/// left empty in `quadrics` (their labels moved to the survivor); the caller extracts again.
/// Throws artisan::Error on out-of-range parameters, sigma_m <= 0 or labels that do not match
/// the mesh.
std::vector<StripJoin> joinStripsIntoCylinders(
    const GridMesh& mesh, const PlanarSegmentation& planar, QuadricSegmentation& quadrics,
    const Extraction& extraction, const RangeImage& averaged, double sigma_m,
    const QuadricSegmentationParams& quadric_params, const ExtractionParams& extraction_params,
    const StripJoinParams& params);

/// A primitive of a curved kind (not a plane, not an unclassified quadric).
bool isCurved(const Primitive& p);

/// Per quadric region (n_regions of them), whether `extraction` made a curved primitive of it.
std::vector<char> curvedRegions(const Extraction& extraction, std::size_t n_regions);

/// Moves quadric region `from`'s patches and pixels into region `into` (left curved: no longer
/// `flat`); `from` is left empty.
void joinQuadricRegions(QuadricSegmentation& seg, int into, int from);

/// extractPrimitives on the regions flagged in `focus` and their mesh neighbours only (the
/// fillet test looks at the planes beside a cylinder), the rest of the image unlabelled: the
/// flagged regions come out as a whole-image extraction makes them (primitive ids aside), at a
/// fraction of its cost. `flat_context_only`: of the neighbours only the flat ones (plane
/// candidates, what the fillet test needs), which spares their cylinder fits.
Extraction extractAmong(const GridMesh& mesh, const QuadricSegmentation& seg,
                        const std::vector<char>& focus, const ExtractionParams& params,
                        const RangeImage& averaged, double sigma_m, bool flat_context_only = false);

}  // namespace artisan::modeling
