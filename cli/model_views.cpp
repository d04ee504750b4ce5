#include "model_views.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <set>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"
#include "artisan/modeling/registration.h"

namespace artisan::cli {

std::vector<std::vector<std::size_t>> groupByViewpoint(const std::vector<OrganizedScan>& scans,
                                                       double max_position_m,
                                                       double max_angle_rad) {
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    bool placed = false;
    for (auto& g : groups) {
      const Eigen::Isometry3d& a = scans[g.front()].X_FS;
      const Eigen::Isometry3d& b = scans[i].X_FS;
      const double dp = (a.translation() - b.translation()).norm();
      const double da = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
      if (dp <= max_position_m && da <= max_angle_rad) {
        g.push_back(i);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({i});
  }
  return groups;
}

twin::WorldModel reconstructMultiView(const std::vector<std::string>& pcd_paths,
                                      const modeling::ReconstructionParams& params,
                                      const modeling::FusionParams& fusion,
                                      MultiViewSummary* summary, bool refine_poses) {
  ARTISAN_THROW_UNLESS(!pcd_paths.empty(), "reconstructMultiView: no scans");
  std::vector<OrganizedScan> scans;
  scans.reserve(pcd_paths.size());
  for (const std::string& path : pcd_paths) scans.push_back(readPcd(path));
  const auto groups = groupByViewpoint(scans, params.averaging.max_pose_difference_m);
  std::vector<modeling::ViewModel> views;
  std::vector<std::vector<std::string>> view_files;
  std::vector<std::string> notes;
  modeling::RangeImage reference;  // the first view's averaged image, for pose refinement
  for (const auto& g : groups) {
    throwIfCancelled("multi-view modeling");
    std::vector<OrganizedScan> frames;
    std::vector<std::string> files;
    for (std::size_t i : g) {
      frames.push_back(scans[i]);
      files.push_back(pcd_paths[i]);
    }
    if (refine_poses) {
      const modeling::PixelRect all =
          modeling::resolveRoi({}, frames.front().width, frames.front().height);
      modeling::RangeImage averaged = modeling::averageFrames(frames, all, params.averaging);
      if (views.empty()) {
        reference = std::move(averaged);
      } else {
        const modeling::Registration reg = modeling::registerViews(reference, averaged);
        char buf[512];
        if (reg.ok) {
          for (OrganizedScan& f : frames) {
            for (Eigen::Vector3f& p : f.p_FP) {
              if (p.allFinite()) p = (reg.X_FF * p.cast<double>()).cast<float>();
            }
            f.X_FS = reg.X_FF * f.X_FS;
          }
          std::snprintf(buf, sizeof buf,
                        "%s: pose corrected by %.1f mm and %.3f deg (sigma %.1f mm, %.3f deg) "
                        "onto %s (ICP: %zu pairs, rms %.1f mm, %d iterations)",
                        files.front().c_str(), 1e3 * reg.translation_m,
                        reg.rotation_rad * 180.0 / M_PI, 1e3 * reg.sigma_translation_m,
                        reg.sigma_rotation_rad * 180.0 / M_PI, view_files.front().front().c_str(),
                        reg.correspondences, 1e3 * reg.rms_m, reg.iterations);
        } else {
          std::snprintf(buf, sizeof buf, "%s: pose kept as given (%s)", files.front().c_str(),
                        reg.reason.c_str());
        }
        notes.emplace_back(buf);
      }
    }
    views.push_back(modeling::reconstructView(frames, params, files.front()));
    view_files.push_back(std::move(files));
  }
  const modeling::FusionResult fused = modeling::fuseViews(views, fusion);
  twin::WorldModel world;
  for (const modeling::FusedPrimitive& f : fused.primitives) {
    twin::WorldPrimitive wp;
    wp.primitive = f.primitive;
    wp.status = twin::Status::kCandidate;
    // The scans of every view the primitive was measured on: its members' views and, for a
    // cylinder refit on every view's pixels, the views that gave it pixels.
    std::set<int> views_used;
    for (const auto& [view, index] : f.members) views_used.insert(view);
    for (std::size_t v = 0; v < f.points_per_view.size(); ++v) {
      if (f.points_per_view[v] > 0) views_used.insert(static_cast<int>(v));
    }
    for (int view : views_used) {
      const auto& files = view_files[static_cast<std::size_t>(view)];
      wp.source_scans.insert(wp.source_scans.end(), files.begin(), files.end());
    }
    world.primitives.push_back(std::move(wp));
  }
  if (summary != nullptr) {
    summary->views = views.size();
    summary->notes = notes;
    summary->notes.insert(summary->notes.end(), fused.notes.begin(), fused.notes.end());
  }
  return world;
}

std::shared_ptr<twin::ObservedSpace> observedSpaceFromScans(
    const std::vector<std::string>& pcd_paths, const twin::ObservedSpaceParams& params) {
  ARTISAN_THROW_UNLESS(!pcd_paths.empty(), "observed space: no scans");
  std::vector<OrganizedScan> scans;
  scans.reserve(pcd_paths.size());
  for (const std::string& path : pcd_paths) scans.push_back(readPcd(path));
  const modeling::TemporalAveragingParams averaging;
  auto space = std::make_shared<twin::ObservedSpace>();
  for (const auto& group : groupByViewpoint(scans, averaging.max_pose_difference_m)) {
    throwIfCancelled("observed space");
    std::vector<OrganizedScan> frames;
    for (std::size_t i : group) frames.push_back(scans[i]);
    const modeling::PixelRect all =
        modeling::resolveRoi({}, frames.front().width, frames.front().height);
    const modeling::RangeImage averaged = modeling::averageFrames(frames, all, averaging);
    const modeling::NoiseEstimate noise = modeling::estimateRangeNoise(averaged, {});
    try {
      space->addView(averaged, noise.sigma_m, params);
    } catch (const Error& e) {
      ARTISAN_THROW(frames.front().source, ": ", e.what());
    }
  }
  return space;
}

}  // namespace artisan::cli
