#pragma once
/// @file
/// Beyond the paper: refining the pose of one view against another when the poses are only
/// approximately known (a robot's odometry, a hand-placed tripod). Point-to-plane ICP (Chen and
/// Medioni 1991): the moving view's points are paired with their nearest neighbour in the fixed
/// view (a nanoflann k-d tree), each pair scored by its distance along the fixed surface's
/// normal, and the rigid correction solved by Gauss-Newton, with a correspondence gate that
/// shrinks to a few times the residual RMS so that the parts one view sees and the other does
/// not drop out.
///
/// Expected failures are results: too little overlap, or geometry that does not fix all six
/// degrees of freedom (one plane, parallel planes, one cylinder), leave the pose unchanged with
/// a reason.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "artisan/modeling/range_image.h"

namespace artisan::modeling {

struct RegistrationParams {
  int max_iterations = 100;  ///< >= 1
  /// Pairs further apart than this are ignored in the first iteration, metres; > 0.
  double max_correspondence_m = 0.5;
  /// The gate then shrinks to max(this, gate_rms_factor x the pairs' RMS), metres; > 0.
  double min_correspondence_m = 0.05;
  double gate_rms_factor = 3.0;  ///< > 0
  /// The moving view contributes at most this many points (an even subsample); >= 10.
  std::size_t max_points = 6000;
  /// Fewer pairs than this: "too little overlap". >= 6.
  std::size_t min_correspondences = 200;
  /// The smallest eigenvalue of the (normalised) 6x6 information matrix relative to the
  /// largest must exceed this, or the geometry does not fix the pose. (0, 1).
  double min_information_ratio = 0.005;
  /// Converged when a step moves less than these.
  double converged_translation_m = 1e-5;
  double converged_rotation_rad = 1e-6;
};

struct Registration {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  /// The correction: maps the moving view's points (and its sensor pose) as given in F to where
  /// they belong in F. Identity when !ok.
  Eigen::Isometry3d X_FF = Eigen::Isometry3d::Identity();
  double translation_m = 0.0;  ///< |translation of the correction|
  double rotation_rad = 0.0;   ///< angle of the correction's rotation
  double rms_m = 0.0;          ///< point-to-plane RMS of the final pairs
  /// Standard deviations of the correction from the final pairs (s^2 H^-1 of the
  /// point-to-plane normal equations, total over the three axes; the translation's about F's
  /// origin). A LOWER BOUND: it sees the residuals' noise, not the normals' errors or a
  /// direction the scene barely fixes. Measured: exact poses of an IODOX cell (2 cm, 4 frames)
  /// gave a correction of 0.088 deg against a stated 0.026 deg; the testbed's unfixed
  /// translation along its pipes was 32 mm off against a stated 1.4 mm.
  double sigma_rotation_rad = 0.0;
  double sigma_translation_m = 0.0;
  std::size_t correspondences = 0;
  int iterations = 0;
};

/// Registers `moving` onto `fixed` (both temporally averaged range images of one scene, points
/// in F). Throws artisan::Error on invalid params; everything else is a result.
Registration registerViews(const RangeImage& fixed, const RangeImage& moving,
                           const RegistrationParams& params = {});

}  // namespace artisan::modeling
