#pragma once
/// @file
/// The modeling chain of "Sensor-based interior modeling" (the paper in ../shared/seeds), one
/// entry point: frames from one pose -> ROI -> temporal averaging -> spatial smoothing -> grid
/// mesh -> planar regions -> quadric regions -> primitives.

#include <cstdint>
#include <string>
#include <vector>

#include "artisan/common/organized_scan.h"
#include "artisan/modeling/association.h"
#include "artisan/modeling/boxes.h"
#include "artisan/modeling/extraction.h"
#include "artisan/modeling/mesh.h"
#include "artisan/modeling/range_image.h"
#include "artisan/modeling/region_split.h"
#include "artisan/modeling/segmentation.h"
#include "artisan/modeling/support.h"
#include "artisan/modeling/torus.h"
#include "artisan/modeling/waviness.h"

namespace artisan::modeling {

struct ReconstructionParams {
  RoiParams roi;
  TemporalAveragingParams averaging;
  NoiseEstimationParams noise;
  /// Range noise sigma of the averaged image, metres. <= 0 (default): estimated from the data
  /// (estimateRangeNoise). Set it when the sensor's noise is known.
  double sigma_m = 0.0;
  /// With an estimated sigma: use the per-range-band noise per pixel (thresholds and least-
  /// squares weights scale with the local sigma). Default on: disparity sensors' noise grows
  /// as range^2 and a single sigma over-segments the far field.
  bool range_dependent_noise = true;
  SpatialSmoothingParams smoothing;
  MeshParams mesh;
  /// The surfaces' correlated error at the scale of regions, measured on the mesh
  /// (GridMesh::waviness_m2), which the segmentation's tests then allow for.
  WavinessParams waviness;
  PlanarSegmentationParams planar;
  QuadricSegmentationParams quadric;
  ExtractionParams extraction;
  /// Regions whose cylinder extraction rejected have quadric merges undone (each time the one
  /// whose parts fit best apart), their parts tried alone and pairwise together, and are
  /// extracted again (region_split.h, MergeBackoffParams): a tee's two pipes, or a pipe and its
  /// post, joined by the quadric stage.
  MergeBackoffParams merge_backoff;
  /// Regions whose cylinder extraction rejected are searched for a dominant cylinder, split
  /// off and extracted again (region_split.h): a pipe merged with its support post or the
  /// branch of its tee.
  RegionSplitParams region_split;
  /// Adjacent regions that are no curved primitive, tried pairwise as one region and joined
  /// where a cylinder explains the union as well as their own planes explain each
  /// (region_split.h, StripJoinParams): a pipe a few pixels across cut lengthwise into strips.
  /// Off by default.
  StripJoinParams strip_joins;
  /// One object split into several cylinders (a tank behind a pipe, a pipe behind a support)
  /// is merged into one before the support refinement refits it (mergeSplitCylinders), and
  /// again after it: pieces whose first fits differed can converge on the same object.
  bool merge_split_cylinders = true;
  CylinderAssociationParams split_cylinders;
  /// One surface split into several planes by what stands in front of it (a wall behind a
  /// pipe, a floor around a tank) is merged into one plane (mergeCoplanarPlanes), after the
  /// boxes are assembled.
  bool merge_coplanar_planes = true;
  PlaneAssociationParams coplanar_planes;
  /// ... and the regions cut off a plane that lie on it (a strip along its edge, a patch
  /// between pipes in front of it) are absorbed by it (absorbPlaneFragments), right after.
  bool absorb_plane_fragments = true;
  FragmentParams fragments;
  SupportRefinementParams support;
  BoxParams boxes;  ///< boxes from perpendicular planar faces, right after extraction
  /// Elbows (torus segments) between cylinders meeting at an angle, after support refinement.
  TorusParams torus;
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;      ///< wall clock
  double cpu_seconds = 0.0;  ///< CPU time of the calling thread (the stages are single-threaded)
};

struct ModelResult {
  std::vector<Primitive> primitives;
  std::vector<RejectedCandidate> rejected;
  /// Per pixel of the ROI (roi.rows x roi.cols, row-major): planar and quadric region labels,
  /// -1 where no mesh vertex. Primitive::region refers to quadric_labels.
  PixelRect roi;
  std::vector<int> planar_labels;
  std::vector<int> quadric_labels;
  /// The model's segmentation, what `artisan model --segmentation` writes: quadric_labels
  /// (after the merges of pieces), with each refit cylinder's support pixels (the pixels its
  /// model explains, SupportRefinement::pixels) given its region, so that a pipe's segment
  /// is what its primitive explains, silhouette and facets included.
  std::vector<int> segment_labels;
  double sigma_m = 0.0;           ///< noise of the averaged ranges (estimated or given)
  double sigma_smoothed_m = 0.0;  ///< noise after smoothing (the segmentation's unit)
  /// The noise estimate's range bands (empty when sigma was given).
  std::vector<double> noise_band_range_m;
  std::vector<double> noise_band_sigma_m;
  Waviness waviness;  ///< the mesh's measured waviness (excess_m2 0: none, or disabled)
  std::size_t mesh_vertices = 0;
  std::size_t mesh_edges = 0;
  std::size_t planar_regions = 0;
  std::size_t quadric_regions = 0;
  std::vector<StageTiming> timings;
  /// The quadric merges undone in regions whose cylinder was rejected, in order (empty when
  /// none or disabled); only those kept, where a part came out as a curved primitive.
  std::vector<MergeBackoff> merge_backoffs;
  /// Pairs of those parts joined again into one region whose union came out curved
  /// (MergeBackoffParams::max_regroup_probes).
  std::size_t merge_backoff_joins = 0;
  /// The regions split by the consensus cylinder search (empty when none or disabled).
  std::vector<RegionSplit> region_splits;
  std::vector<StripJoin> strip_joins;  ///< quadric labels before the final extraction
  /// The cylinders merged from pieces of one object (empty when none or disabled).
  std::vector<SplitCylinderMerge> split_cylinder_merges;
  /// The planes merged from pieces of one surface (empty when none or disabled).
  std::vector<CoplanarPlaneMerge> coplanar_plane_merges;
  /// The fragments absorbed by planes (empty when none or disabled).
  std::vector<FragmentAbsorption> fragment_absorptions;
  /// What the support refinement did to each cylinder (empty when disabled).
  std::vector<SupportRefinement> support_refinements;
  /// What replaceBentCylinders decided for each cylinder it tested (its tori and quadrics are
  /// in primitives, in the cylinders' places).
  std::vector<BentCylinderDecision> bent_cylinders;
  /// Tori of one elbow merged (mergeDuplicateTori, right after replaceBentCylinders).
  std::vector<TorusMerge> torus_merges;
  /// What the elbow search decided for each elbow joint (accepted tori are in primitives).
  std::vector<TorusDecision> torus_decisions;
  std::size_t torus_segments = 0;  ///< accepted torus segments
  // Intermediate products, for debug images and tests.
  RangeImage smoothed;
  GridMesh mesh;
};

/// Runs the whole chain. Throws artisan::Error on bad input (no frames, mismatched frames,
/// ROI outside the image, out-of-range parameters).
ModelResult reconstruct(const std::vector<OrganizedScan>& frames_same_pose,
                        const ReconstructionParams& params);

/// An 8-bit RGB picture (row-major, 3 bytes per pixel), for --debug-dir.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Debug pictures of the stages: "smoothed_range" (gray, near = bright), "mesh" (vertices
/// shaded by their number of mesh links, black where no vertex), "planar_regions",
/// "quadric_regions" (a colour per label; cylinders' regions saturated, planes lighter).
struct DebugImage {
  std::string name;
  RgbImage image;
};
std::vector<DebugImage> debugImages(const ModelResult& result);

}  // namespace artisan::modeling
