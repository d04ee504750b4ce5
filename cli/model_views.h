#pragma once
/// @file
/// `artisan model a.pcd b.pcd ...` with scans from several poses: frames are grouped by their
/// VIEWPOINT (same pose = one sequence to average), each group is reconstructed, and the views
/// are fused (modeling/fusion.h) into one world model.
#include <memory>
#include <string>
#include <vector>

#include "artisan/modeling/fusion.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/twin/observed_space.h"
#include "artisan/twin/world_model.h"

namespace artisan::cli {

/// Indices of `scans` grouped by pose: a scan joins the first group whose first scan's sensor
/// origin is within max_position_m and whose orientation is within max_angle_rad; groups in
/// order of first appearance.
std::vector<std::vector<std::size_t>> groupByViewpoint(const std::vector<OrganizedScan>& scans,
                                                       double max_position_m = 1e-4,
                                                       double max_angle_rad = 1e-3);

struct MultiViewSummary {
  std::size_t views = 0;
  std::vector<std::string> notes;  ///< fusion notes
};

/// Reads the PCDs, groups them by viewpoint, reconstructs each group with `params`, fuses with
/// `fusion` and returns the world model (source_scans of each primitive: the files of the views
/// it came from). One pose: the views' primitives refit on their own points (the same as a
/// single reconstruction, with along-ray covariances). Throws artisan::Error on unreadable files.
///
/// With `refine_poses`, each view after the first is registered onto the first
/// (modeling/registration.h, point-to-plane ICP on their averaged images) before it is
/// modelled, and its frames are moved by the correction; each correction (or why there was
/// none) is reported in the summary's notes.
twin::WorldModel reconstructMultiView(const std::vector<std::string>& pcd_paths,
                                      const modeling::ReconstructionParams& params,
                                      const modeling::FusionParams& fusion = {},
                                      MultiViewSummary* summary = nullptr,
                                      bool refine_poses = false);

/// The space the scans observed empty (twin/observed_space.h): the PCDs grouped by viewpoint,
/// each group averaged (the whole image, modeling's default averaging) into one view whose
/// range noise is estimated from it. Throws artisan::Error on unreadable files or a view
/// without returns.
std::shared_ptr<twin::ObservedSpace> observedSpaceFromScans(
    const std::vector<std::string>& pcd_paths, const twin::ObservedSpaceParams& params = {});

}  // namespace artisan::cli
