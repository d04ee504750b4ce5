#pragma once
/// @file
/// Error prediction for cylinders before scanning: the paper's "error analysis for predicting
/// model accuracy" ("Sensor-based interior modeling", section VI, future work), for motion
/// planning margins and for choosing viewpoints and frame counts.
///
/// The model is the one the fit uses (uncertainty.h): every pixel ray that meets the pipe gives
/// a range with Gaussian noise sigma / sqrt(frames) along the ray. The prediction is the
/// Cramer-Rao bound of the five cylinder parameters, (J'J)^-1 sigma^2 with J the derivatives of
/// the noise-free hit ranges (no sampling), for a pipe
/// whose axis is perpendicular to the view at `range_m` on the boresight. The pixel grid's phase
/// against the pipe changes which rays hit; the prediction is the mean covariance over a fixed
/// 4 x 4 set of sub-pixel phases (deterministic quadrature). Derivatives are central
/// differences of alongRayHitRange (tangents; predict.cpp can iterate secants over +-1
/// predicted sigma, kLinearisationIterations, which changed the figures by < 2%).
///
/// Validity: the bound is what the ML fit reaches when the pipe spans about 6 or more pixels
/// across (pixels_across); thinner pipes make the fit strongly nonlinear and heavy-tailed, and
/// the real error is larger than predicted (see docs/accuracy.md).
///
/// Edge cases: rays beyond `max_incidence_rad` give no return (the scanner's grazing dropouts),
/// so the silhouette's infinite sensitivity is never used; a `visible_arc_rad` > 0 keeps only the
/// hits within half that angle of the direction facing the sensor (occlusion by neighbours).
/// Fewer than 6 returns, or a singular information matrix, is a result (ok = false).
///
/// Validated against Monte-Carlo trials of fitCylinderAlongRays in
/// tests/modeling/predict_test.cpp.

#include <cstddef>
#include <numbers>
#include <string>

namespace artisan::modeling {

struct PredictionInput {
  double sigma_m = 0.06;   ///< range noise per frame, metres, > 0 (Perceptron: 6 cm)
  int frames = 16;         ///< frames averaged, >= 1: the point noise is sigma / sqrt(frames)
  double range_m = 5.0;    ///< sensor to pipe axis, metres, > radius_m
  double radius_m = 0.08;  ///< pipe radius, metres, > 0
  double length_m = 1.0;   ///< visible length of the pipe, metres, > 0
  /// Visible arc of the cross-section, radians, (0, 2 pi]; <= 0 (default): from the geometry
  /// (everything the sensor sees within max_incidence_rad).
  double visible_arc_rad = 0.0;
  /// Angular step between pixels in azimuth and elevation, radians, > 0 (Perceptron 60 / 256 deg).
  double pixel_spacing_rad = (60.0 * std::numbers::pi / 180.0) / 256.0;
  /// Returns beyond this incidence angle are lost, radians, (0, pi/2]. Default 85 deg (sensorsim).
  double max_incidence_rad = 85.0 * std::numbers::pi / 180.0;
};

struct CylinderAccuracyPrediction {
  bool ok = false;
  std::string reason;             ///< why not, when !ok
  double sigma_radius_m = 0.0;    ///< 1-sigma of the radius
  double sigma_range_m = 0.0;     ///< axis position along the line of sight, 1-sigma
  double sigma_lateral_m = 0.0;   ///< axis position across the line of sight, 1-sigma
  double sigma_position_m = 0.0;  ///< sqrt(sigma_range^2 + sigma_lateral^2) (as Primitive)
  double sigma_axis_rad = 0.0;    ///< axis direction, total tilt, 1-sigma
  double point_sigma_m = 0.0;     ///< sigma / sqrt(frames)
  double points = 0.0;            ///< mean number of returns on the pipe
  double pixels_across = 0.0;     ///< mean returns across the pipe (per image row)
  double visible_arc_rad = 0.0;   ///< the arc used
};

/// Throws artisan::Error naming the first out-of-range field.
CylinderAccuracyPrediction predictCylinderAccuracy(const PredictionInput& input);

}  // namespace artisan::modeling
