#pragma once
/// @file
/// A Perceptron-class scanning laser rangefinder (the sensor of DESIGN.md): a 256 x 256 range and
/// reflectance image over 60 x 60 degrees, 2-40 m, 2 Hz, with the artefacts that Hebert and
/// Krotkov measured on the Perceptron scanner ("3-D measurements from imaging laser radars: how
/// good are they?", Image and Vision Computing 10(3), 1992): range noise that grows as the
/// return gets weaker, mixed points between surfaces at depth discontinuities, and missing
/// returns on dark or grazing surfaces; plus range quantisation.
///
/// ## Scanning geometry (sensor frame S: x_S boresight, y_S left, z_S up)
/// Pixel (row, col), row 0 at the top, col 0 at the left, has the angles of its centre
///   azimuth   az(col) = fov_azimuth_rad / 2   - (col + 0.5) * fov_azimuth_rad / width
///   elevation el(row) = fov_elevation_rad / 2 - (row + 0.5) * fov_elevation_rad / height
/// so the image's left edge looks towards +y_S (azimuth decreases left to right) and its top
/// towards +z_S. The unit ray direction in S is
///   d_S = (cos el cos az, cos el sin az, sin el)
/// (spherical: an azimuth turn about z_S, then an elevation tilt) and the range rho is measured
/// from the sensor origin along d_S: the point is p_S = rho d_S, p_W = X_WS p_S.
///
/// ## Ray casting
/// Exact: every analytic object is an Embree user geometry whose intersection callback calls
/// scenes::intersectShape in the object frame in double precision (no tessellation); triangle
/// meshes use Embree's triangle BVH and the hit is then recomputed in double precision on the
/// triangle Embree found. A ray whose first hit is nearer than min_range_m gives no return (the
/// near object blocks the beam); so does a first hit beyond max_range_m.
///
/// ## Determinism
/// scanFrame(X_WS, seed, frame_index) is a pure function of its arguments and the params: the
/// random numbers of each pixel come from a counter-based generator keyed by (seed, frame_index,
/// pixel), so the result is bit-identical for any thread count, and frames with different
/// frame_index have independent noise.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "artisan/common/organized_scan.h"
#include "artisan/scenes/geometry.h"
#include "artisan/scenes/scene.h"

namespace artisan::sensorsim {

/// Measurement models and artefacts. Each has an on/off switch; ScannerParams::ideal() turns all
/// of them off, which gives exact ranges along the pixel-centre rays.
///
/// The return signal of a surface point is the Lambertian model of a monostatic laser:
///   signal = albedo * cos(incidence) * (reference_range_m / range)^2
/// (unitless; 1 = a white surface facing the sensor at reference_range_m). The reflectance
/// (intensity) image is the signal clamped to [0, 1] (beam-footprint weighted at mixed pixels).
struct ScannerNoiseParams {
  // --- Reflectance -------------------------------------------------------------------------
  /// Range at which a white surface facing the sensor gives signal 1, metres, > 0.
  double reference_range_m = 10.0;

  // --- Range noise (Gaussian, along the ray) -------------------------------------------------
  bool range_noise = true;
  /// Standard deviation at reference conditions, metres, >= 0. Perceptron: 5-7 cm.
  double range_sigma_m = 0.06;
  /// Linear growth of sigma with range: sigma += range_sigma_per_m * range; unitless, >= 0.
  double range_sigma_per_m = 0.0;
  /// Reflectance dependence: sigma *= (reference_signal / signal)^range_sigma_signal_exponent,
  /// with the factor clamped to [1/4, 4]. 0 (default) = independent of the signal; 0.5 = the
  /// shot-noise limit (sigma proportional to 1 / sqrt(received power)).
  double range_sigma_signal_exponent = 0.0;
  /// The signal at which sigma equals range_sigma_m when the exponent is non-zero, (0, 1].
  double reference_signal = 0.25;

  // --- Mixed pixels (beam footprint straddling a depth discontinuity) ----------------------
  bool mixed_pixels = true;
  /// Full divergence angle of the beam, radians, > 0: the footprint's 1/e^2 diameter. Default
  /// 4.09 mrad = the pixel pitch 60 deg / 256, so neighbouring footprints touch.
  double beam_divergence_rad = 1.0471975511965976 / 256.0;
  /// Sub-beams straddling surfaces further apart than this (along the ray) make a mixed pixel,
  /// metres, > 0. Closer surfaces (a pipe lying on a wall) average to an ordinary return.
  double mixed_pixel_min_separation_m = 0.02;
  /// false (default, fast): sub-beams are cast only for pixels whose centre-ray object differs
  /// from one of its 8 neighbours (a miss counts as object -1): a discontinuity that no
  /// pixel centre sees (an object thinner than the pixel spacing between two centre rays) is
  /// missed. true: sub-beams for every pixel (7x the rays).
  bool mixed_pixels_everywhere = false;

  // --- Dropouts (no return) -------------------------------------------------------------
  bool dropouts = true;
  /// A return is lost with probability 1 / (1 + (signal / dropout_signal_50)^dropout_steepness):
  /// half of the returns with signal dropout_signal_50 are lost, much brighter ones almost never.
  /// Unitless, > 0. Default 0.004: a black (albedo 0.05) wall facing the sensor at 35 m.
  double dropout_signal_50 = 0.004;
  /// Steepness of the dropout curve, unitless, > 0.
  double dropout_steepness = 4.0;
  /// Returns at incidence angles beyond this are always lost (grazing), radians, (0, pi/2].
  double max_incidence_rad = 1.4835298641951802;  // 85 deg

  // --- Quantisation ----------------------------------------------------------------------
  bool quantisation = true;
  /// Range step, metres, > 0. Default: 12 bits over the 40 m window (40 / 4096 = 9.8 mm).
  double range_quantum_m = 40.0 / 4096.0;
  /// Reflectance levels over [0, 1], >= 2. Default: 12 bits.
  int reflectance_levels = 4096;
};

/// Everything that defines the scanner. Defaults: a Perceptron-class scanner. For another
/// scanner set width/height/field of view/range window and the noise struct, e.g. a 1024 x 512,
/// 90 x 45 deg scanner with 2 cm noise: width = 1024, height = 512, fov_azimuth_rad = pi / 2,
/// fov_elevation_rad = pi / 4, noise.range_sigma_m = 0.02.
struct ScannerParams {
  int width = 256;                                ///< columns, >= 1
  int height = 256;                               ///< rows, >= 1
  double fov_azimuth_rad = 1.0471975511965976;    ///< 60 deg, (0, 2 pi)
  double fov_elevation_rad = 1.0471975511965976;  ///< 60 deg, (0, pi)
  double min_range_m = 2.0;                       ///< nearer first hits give no return, >= 0
  double max_range_m = 40.0;                      ///< further first hits give no return
  double frame_rate_hz = 2.0;                     ///< frame k is taken at k / frame_rate_hz, > 0
  ScannerNoiseParams noise;
  /// Threads for ray casting: 0 = all cores (TBB default), n >= 1 = at most n. Does not change
  /// the result.
  int num_threads = 0;

  /// The same geometry with every artefact off: exact ranges along the pixel-centre rays, the
  /// reflectance model still computed.
  [[nodiscard]] ScannerParams ideal() const;
  /// Throws artisan::Error naming the first invalid field.
  void validate() const;
};

/// Unit direction d_S of the centre ray of pixel (row, col) (see the file comment).
Eigen::Vector3d pixelDirection_S(const ScannerParams& params, int row, int col);
/// Unit direction of an arbitrary (fractional) pixel position; pixel centres are at +0.5.
Eigen::Vector3d pixelDirection_S(const ScannerParams& params, double row, double col);

/// Per-pixel flags of a simulated frame.
enum PixelFlag : std::uint8_t {
  kPixelReturn = 1,   ///< the pixel has a return (valid point)
  kPixelMixed = 2,    ///< the return mixes surfaces at a depth discontinuity
  kPixelDropout = 4,  ///< a surface was hit but the return was lost (dark / grazing)
  kPixelTooNear = 8,  ///< the first hit was nearer than min_range_m (blocks the beam)
};

/// One simulated frame. scan.p_FP are world points (F = W), scan.X_FS = X_WS, scan.intensity
/// the reflectance in [0, 1] (NaN without a return).
struct SimulatedFrame {
  OrganizedScan scan;
  /// Object index (into scene.objects) per pixel: the object that contributed most of the
  /// return energy (the centre ray's object except at mixed pixels); -1 = nothing hit. Set for
  /// dropouts too (they hit something).
  std::vector<int> label;
  /// The surface of that object per pixel (the first sub-beam on it at a mixed pixel):
  /// label * scenes::kMaxSurfacesPerShape + scenes::surfaceIndex; -1 = nothing hit. The
  /// ground truth of Hoover's segmentation scores, which count surfaces, not objects.
  std::vector<int> surface_label;
  /// Measured range per pixel along d_S, metres, double precision; NaN without a return.
  std::vector<double> range_m;
  std::vector<std::uint8_t> flags;  ///< PixelFlag bits per pixel
  int frame_index = 0;
  double time_s = 0.0;  ///< frame_index / frame_rate_hz
};

/// The simulated scanner for one scene. Construction builds the Embree scene (copies the scene);
/// scanning is const and thread-safe.
class Scanner {
 public:
  Scanner(const scenes::Scene& scene, const ScannerParams& params = {});
  ~Scanner();
  Scanner(Scanner&&) noexcept;
  Scanner& operator=(Scanner&&) noexcept;
  Scanner(const Scanner&) = delete;
  Scanner& operator=(const Scanner&) = delete;

  [[nodiscard]] const ScannerParams& params() const;
  [[nodiscard]] const scenes::Scene& scene() const;

  /// One frame from pose X_WS (sensor -> world). Deterministic in (seed, frame_index).
  [[nodiscard]] SimulatedFrame scanFrame(const Eigen::Isometry3d& X_WS, std::uint64_t seed,
                                         int frame_index = 0) const;
  /// Frames 0 .. n_frames-1 from one pose (independent noise, 1 / frame_rate_hz apart).
  [[nodiscard]] std::vector<SimulatedFrame> scanSequence(const Eigen::Isometry3d& X_WS,
                                                         int n_frames, std::uint64_t seed) const;

  /// The exact first hit of a world ray over the accelerated scene, t in [t_min, t_max]
  /// (the caster that scanFrame uses, exposed for tests against scenes::intersectScene).
  [[nodiscard]] std::optional<scenes::SceneHit> castRay(const scenes::Ray& ray_W, double t_min,
                                                        double t_max) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// File names written by saveFrame for `stem` (e.g. "frame-000").
struct FrameFiles {
  std::filesystem::path pcd;              ///< stem.pcd: the organized scan (binary PCD)
  std::filesystem::path range_png;        ///< stem-range.png: gray, near = bright, black = none
  std::filesystem::path reflectance_png;  ///< stem-reflectance.png: gray, sqrt-scaled
  std::filesystem::path label_png;        ///< stem-label.png: a colour per object, black = none
  std::filesystem::path label_pgm;        ///< stem-label.pgm: 16-bit, object index + 1, 0 = none
  /// stem-surface.pgm: 16-bit, SimulatedFrame::surface_label + 1, 0 = none (objects past
  /// 8190 share the last value)
  std::filesystem::path surface_pgm;
};

/// Writes the frame's PCD and pictures into `dir` (which must exist), each atomically.
/// The range picture maps the frame's nearest .. furthest return to gray 255 .. 16 (0 = none).
FrameFiles saveFrame(const std::filesystem::path& dir, const std::string& stem,
                     const SimulatedFrame& frame, const ScannerParams& params);

/// The colour of object `index` in label pictures (index -1: black).
std::array<std::uint8_t, 3> labelColor(int index);

}  // namespace artisan::sensorsim
