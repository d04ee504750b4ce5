#pragma once
/// @file
/// The space a scan has observed to be empty: along each of a view's rays, from the sensor to
/// the range it measured. A robot that plans against the model alone takes everything the
/// model lacks for free space, including what the sensor never saw: space hidden behind a
/// tank, outside the field of view, or beyond a pixel without a return. With an ObservedSpace
/// given to the planner, a moving link is valid only where some
/// view's rays passed through all of it, so a path never enters space that was not looked at
/// (planning/planner.h: PlannerParams::observed_space).
///
/// Each view is binned as a depth map over directions from its sensor origin: azimuth and
/// elevation about the mean ray, bins of `bin_px` pixel spacings, each bin holding the nearest
/// range any pixel of that footprint measured (0 where a pixel had no return: a dropout, a
/// dark or sub-pixel object, a flickering mixed pixel; bins no pixel covers are unknown too). A
/// sphere is observed free in a view when every bin its cone of directions covers is known and
/// measured beyond the sphere's far side by the margin (the range noise: a surface can lie that
/// much nearer than its measured range). Obstacles thinner than the rays' spacing can hide between
/// rays (a 1/2" pipe at 8 m is half a Perceptron pixel wide); no depth map can rule those out, and
/// `artisan check` measures the clearance against the truth.
///
/// Frame W is the scans' frame (the world model's). SI units.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "artisan/modeling/range_image.h"

namespace artisan::twin {

struct Capsule;

/// The obstacle a link touches when it leaves the observed space (planning::CollisionReport).
inline constexpr const char* kUnobservedSpaceId = "unobserved space";

struct ObservedSpaceParams {
  /// Bin edge in pixel spacings of the view (> 0): each pixel fills the bins its footprint
  /// (one spacing square) overlaps, so bins smaller than a pixel leave no holes between
  /// pixels and follow the depth edges to half a pixel.
  double bin_px = 0.5;
  /// The margin beyond a sphere's far side that its rays must have measured, in sigmas of the
  /// view's range noise (>= 0).
  double range_margin_sigmas = 3.0;
};

/// A value (copyable); queries are const and thread-safe.
class ObservedSpace {
 public:
  /// Adds a view: `image` an organized range image from one pose (rays and ranges in W, NaN
  /// where never seen or no return), `sigma_m` its range noise (>= 0). Throws artisan::Error
  /// on bad params, an image without any return, or rays that do not share one hemisphere
  /// (a field of view of 180 degrees or more).
  void addView(const modeling::RangeImage& image, double sigma_m,
               const ObservedSpaceParams& params = {});
  [[nodiscard]] std::size_t views() const { return views_.size(); }

  /// Whether some view observed every point of the ball (c_W, radius_m) to be empty.
  [[nodiscard]] bool ballObserved(const Eigen::Vector3d& c_W, double radius_m) const;
  /// Whether all of the capsule is observed empty: its segment covered by balls one radius
  /// apart, each of radius sqrt(5)/2 capsule radii (so that they enclose the capsule), each
  /// observed by some view.
  [[nodiscard]] bool capsuleObserved(const Capsule& capsule) const;
  /// The first capsule (lowest index) with a part the views did not observe empty, or none.
  [[nodiscard]] std::optional<std::size_t> firstUnobserved(std::span<const Capsule> capsules) const;

 private:
  struct View {
    Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
    Eigen::Vector3d forward = Eigen::Vector3d::UnitX();  ///< mean ray: azimuth 0, elevation 0
    Eigen::Vector3d left = Eigen::Vector3d::UnitY();     ///< azimuth +pi/2
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();       ///< elevation +pi/2
    double az0 = 0.0, el0 = 0.0;                         ///< the first bin's lower corner, rad
    double bin_rad = 0.0;
    int cols = 0, rows = 0;
    double margin_m = 0.0;
    /// Free depth per bin (row-major over elevation, azimuth), metres; 0 = nothing observed.
    std::vector<float> depth_m;
    /// Coarser levels: level k + 1 holds the minimum of each 2 x 2 block of level k (level 0
    /// is depth_m), so that a ball far from every surface is accepted from a few cells.
    std::vector<std::vector<float>> min_levels;
    std::vector<int> level_cols;
    /// cos and sin of each bin column's azimuth and each bin row's elevation (their centres).
    std::vector<double> cos_az, sin_az, cos_el, sin_el;
  };
  [[nodiscard]] static bool ballObservedIn(const View& view, const Eigen::Vector3d& c_W,
                                           double radius_m);
  std::vector<View> views_;
};

}  // namespace artisan::twin
