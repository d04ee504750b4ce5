#pragma once
/// @file
/// Stages 4 and 5 (paper sections IV.D-E): planar segmentation of the mesh by global region
/// growing, after Faugeras and Hebert, "The representation, recognition and locating of 3-D
/// objects" (IJRR 1986), then merging of the non-flat planar patches into quadric patches.
///
/// Both stages run the same global greedy merge: a region adjacency graph whose links carry the
/// increase of the least-squares fit error E_T = E_ij - E_i - E_j caused by merging the two
/// regions; a priority queue pops the smallest increase first; the merge updates the graph and
/// the queue (lazy: queue entries carry version stamps of their regions and are re-evaluated
/// when popped stale); merging stops when the smallest increase exceeds the threshold. The
/// paper weighs links by E_ij and stops on E_T; ordering by E_T is the same criterion applied
/// consistently (the cheapest merge in the sense of the stopping rule goes first). Ties are
/// broken by the queue order (deterministic for a given input). Accumulated moments make a merge
/// and a link evaluation O(1).
///
/// Thresholds are in units of sigma^2 (the range noise of the averaged image), so one setting
/// serves sensors of any precision.

#include <cstddef>
#include <vector>

#include "artisan/modeling/mesh.h"
#include "artisan/modeling/moments.h"

namespace artisan::modeling {

struct PlanarSegmentationParams {
  /// Stop merging when the smallest E_T exceeds this many sigma^2 (E in m^2 is the sum of
  /// squared distances to the plane). Two patches of one plane raise E by about 3 sigma^2
  /// (three plane parameters), a crease by far more. Range > 0. Default 16.
  double merge_threshold_sigma2 = 16.0;
};

/// One planar region: the plane through its own points (not the neighbourhood-weighted
/// moments used while merging).
struct PlanarRegion {
  PlaneMoments moments;   ///< of the region's points, metres in F
  PlaneFit plane;         ///< normal towards the sensor
  double rms_m = 0.0;     ///< weighted (GridMesh::weight) RMS distance of the points to the plane
  std::size_t count = 0;  ///< points
};

struct PlanarSegmentation {
  /// Region index per pixel, -1 where there is no mesh vertex.
  std::vector<int> labels;
  std::vector<PlanarRegion> regions;
  std::size_t merges = 0;
};

/// Global region growing on the mesh. Each vertex starts as a region whose plane is fitted to
/// itself and its mesh neighbours (each of the 1 + d points weighted 1/(1 + d), so every vertex
/// contributes weight 1 and a single vertex already has a well-defined plane).
PlanarSegmentation segmentPlanes(const GridMesh& mesh, const PlanarSegmentationParams& params);

struct QuadricSegmentationParams {
  /// A planar patch alone is flat (a plane candidate, no cylinder attempt) when its plane RMS
  /// is within this many vertex sigmas (GridMesh::vertex_sigma_m). Range > 0. Default 1.2.
  /// Deviation from the paper, which keeps flat patches out of the quadric graph: here every
  /// patch with enough points enters it and the boundary tests and E_T decide; a cylinder's
  /// facets are each as flat as the noise allows (the planar stage stops exactly there), so
  /// no per-patch flatness test can tell them from real planes.
  double flat_rms_sigma = 1.2;
  /// Patches with fewer points stay out of the quadric graph (a 10-parameter fit needs
  /// support). Range >= 9.
  std::size_t min_patch_points = 12;
  /// Stop merging quadric patches when the smallest E_T (Taubin error, approximately m^2)
  /// exceeds this many sigma^2. Range > 0.
  double merge_threshold_sigma2 = 40.0;
  /// With correlated error (GridMesh::waviness_m2 = v > 0): a merge is allowed up to
  /// merge_threshold_sigma2 sigma^2 + waviness_threshold_sigma2 n_small v, n_small the smaller
  /// patch's weight. Range > 0. Default 16, the planar stage's threshold: the waviness part of
  /// E_T has the same distribution in both stages (the patches' planes are off by it), while
  /// the 40 above allows for a Taubin quadric's error on white noise. Measured on the PCL
  /// stereo mug: 40 joins the mug's inside, seen over the rim along a smeared depth edge, to its
  /// outside; 16 keeps them apart.
  double waviness_threshold_sigma2 = 16.0;
  /// Boundary test 1, normal continuity: at each mesh edge of the shared boundary, the normals
  /// of the two sides (each fitted to its own patch's points within the window below) must
  /// differ by less than this angle, for at least half of the edges. Radians, (0, pi/2].
  /// On a smooth surface the two one-sided normals differ by about (window) x (pixel spacing)
  /// / radius plus noise, e.g. 30-60 deg for a 5 cm pipe sampled every 2 cm at 1.5 cm noise;
  /// box creases are 90 deg. Default 1.1 (63 deg).
  double max_boundary_normal_angle_rad = 1.1;
  /// Half-width of the one-sided normal window, pixels, 1..4. Default 1 (3x3): wider windows
  /// reach further from the boundary and see more of the curvature.
  int normal_window_px = 1;
  /// Boundary test 2: at least this many mesh edges on the shared boundary. Range >= 1.
  std::size_t min_boundary_edges = 3;
  QuadricNormalization normalization = QuadricNormalization::kTaubin;
};

struct QuadricRegion {
  std::vector<int> planar_regions;  ///< members (indices into PlanarSegmentation::regions)
  std::size_t count = 0;            ///< points
  /// True for a flat planar patch kept out of the quadric graph (a plane candidate).
  bool flat = false;
};

/// One merge of the quadric graph: the patch sets rooted at planar regions `keep` and `drop`
/// (union-find roots at the time) became one, `keep` its root, at link cost `cost` (E_T as
/// queued). QuadricSegmentation::history holds them in merge order, so a region's merge tree
/// can be walked back (backOffQuadricMerges).
struct QuadricMerge {
  int keep = -1;
  int drop = -1;
  double cost = 0.0;
};

struct QuadricSegmentation {
  std::vector<int> labels;  ///< quadric region per pixel, -1 where none
  std::vector<QuadricRegion> regions;
  std::vector<int> region_of_planar;  ///< quadric region of each planar region
  std::size_t merges = 0;
  std::vector<QuadricMerge> history;  ///< every merge, in order (merges entries)
  std::size_t links_rejected_by_boundary = 0;
};

/// Merges the non-flat planar patches into quadric patches.
QuadricSegmentation segmentQuadrics(const GridMesh& mesh, const PlanarSegmentation& planar,
                                    const QuadricSegmentationParams& params);

/// Whether the union of planar regions `patches` is a flat region as segmentQuadrics decides
/// it (QuadricRegion::flat): every patch flat or too small for the quadric graph, and the
/// union's plane RMS within params.flat_rms_sigma vertex sigmas.
bool isFlatPatchSet(const GridMesh& mesh, const PlanarSegmentation& planar,
                    const std::vector<int>& patches, const QuadricSegmentationParams& params);

/// The normal at mesh vertex i fitted to the points within `radius_px` rows and columns of it
/// that carry its own label in `labels` (one entry per vertex): the one-sided normal of the
/// quadric stage's boundary test. NaN where those points are fewer than 4 or (nearly) on a
/// line: a region one pixel thick there has no normal of its own.
Eigen::Vector3d oneSidedNormal(const GridMesh& mesh, const std::vector<int>& labels, std::size_t i,
                               int radius_px);

}  // namespace artisan::modeling
