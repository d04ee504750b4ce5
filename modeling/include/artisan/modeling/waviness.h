#pragma once
/// @file
/// Spatially correlated error that survives smoothing: the "waviness" of a sensor's surfaces at
/// the scale of planar regions (a stereo matcher's ripples, a calibration warp), measured from
/// the mesh itself.
///
/// The merge tests of segmentation.h are likelihood-ratio tests for independent noise: two
/// patches of one plane raise the fit error by E_T ~ sigma^2 chi^2_3 whatever their size. When
/// each patch's plane is off by a correlated error that does not average out over its points,
/// E_T grows with the patches instead, about n_small * v (n_small the smaller patch's weight, v
/// the excess variance per point), and a test calibrated for white noise stops merging a wavy
/// table after a few dozen points. Measured on the PCL stereo table (640 x 480): the median E_T
/// of adjacent 16 x 16 pixel blocks is 268 sigma^2 (white noise: 2.37 sigma^2), and the two
/// halves of the table differ by 22750 sigma^2 (23k points each).
///
/// The estimate: tile the mesh into block_px x block_px blocks; keep the blocks whose every
/// vertex is present and linked to its right and lower neighbours within the block (one
/// surface); for each pair of such blocks side by side, joined by mesh links along their whole
/// shared edge, the excess (E_T / median(chi^2_3) - sigma^2) / n_small of their plane fits
/// (weighted as segmentPlanes weighs, GridMesh::weight). v is the median over pairs, floored at
/// 0. Creases, pipes and edges are a minority of the pairs and fall in the upper tail. White
/// noise gives v = 0: E_T is then at most sigma^2 chi^2_3 (less at oblique incidence), so the
/// median excess is negative; the simulated laser scans measure 0.2-0.4 sigma^2 < 2.37 sigma^2.
///
/// Per range band: a disparity sensor's correlated error grows with range faster than its
/// white noise, so one median over the image (dominated by the near surfaces, which have the
/// most pixels) under-states it far away. When the image's v is positive, the pairs are also
/// split into equal-count range bands (as the noise estimate's bands, range_image.h) and each
/// band takes the median of its own pairs, floored at the image's v; excessAt interpolates
/// between band centres. The floor makes the bands only ever raise v: a band's median comes
/// from its flattest, best-textured surface (most of its whole-block pairs), while curved
/// objects at that range (whose blocks fail or fall in the tail) may wave more. Measured on the
/// PCL stereo table: band medians 0.16-0.61 sigma^2 at 0.7-1.0 m (the table), 7.0-8.7 sigma^2
/// at 2.1-2.3 m (the back wall), the image's median 0.79; the wall's ripples were judged
/// against a tenth of their own correlated error (3 false cylinders there), and without the
/// floor the mug at 0.75 m, judged against 0.16, splits into facets (its cylinder 3944 points
/// instead of 7962, r 0.0458 m, axis 6.4 deg off). The bands serve the planar merge only
/// (GridMesh::waviness_px; segmentQuadrics keeps the image's v). White noise keeps v = 0
/// everywhere (the bands are only measured when the image's v is positive).

#include <cstddef>
#include <vector>

#include "artisan/modeling/mesh.h"

namespace artisan::modeling {

struct WavinessParams {
  /// Side of the square blocks, pixels. 0 disables the estimate (v = 0, the white-noise
  /// tests). Range 0 or 4..64. Default 16: large enough that a stereo matcher's ripples (5-15
  /// pixels) do not average out within a block's neighbour, small enough that a 256 x 256 scan
  /// has blocks on its walls and floors.
  int block_px = 16;
  /// Fewer block pairs than this: v = 0 (too few flat surfaces to tell). Range >= 1.
  /// Default 20.
  std::size_t min_pairs = 20;
  /// At most this many range bands, range 1..32; 1 gives the image's v everywhere. Default 8,
  /// as the noise estimate's bands (NoiseEstimationParams::max_bands).
  int max_bands = 8;
  /// ... each with at least this many block pairs (fewer bands otherwise). Range >= min_pairs.
  /// Default 50: a median of tens of pairs is stable to a factor of about 2 (on the stereo
  /// table, 101 pairs per band, neighbouring bands of one surface agree within 2x: 0.16-0.34
  /// sigma^2 on the table, 7.0-8.7 on the wall), while the effect it captures is 10x or more.
  std::size_t min_pairs_per_band = 50;
};

struct Waviness {
  /// Excess variance per point of a region's plane, m^2 (in the units of the mesh's weights:
  /// GridMesh::sigma_m at weight 1). 0 for white noise.
  double excess_m2 = 0.0;
  /// The mean square distance of a surface from its plane over a block pair beyond the
  /// vertices' own noise, in range units (the distances over the cosine of the incidence, as
  /// the range noise is along the rays): the median over pairs of fit error / (weight cos^2) -
  /// GridMesh::vertex_sigma_m^2, floored at 0, m^2 at weight 1. What a region's plane RMS, a
  /// cylinder's along-ray RMS, see on top of the noise. 0 whenever excess_m2 is.
  double rms_m2 = 0.0;
  /// The median over pairs of E_T / sigma_m^2 (diagnostics), and the number of pairs.
  double median_et_sigma2 = 0.0;
  std::size_t pairs = 0;
  /// Per range band (ascending range; empty when excess_m2 is 0 or there is one band): the
  /// band's median range from the sensor, m, and its excess (as excess_m2, floored at
  /// excess_m2), m^2.
  std::vector<double> band_range_m;
  std::vector<double> band_excess_m2;
  /// The excess at a range: linear interpolation between band centres, constant beyond the
  /// ends; excess_m2 without bands.
  [[nodiscard]] double excessAt(double range_m) const;
};

/// Measures the waviness of `mesh` (its sigma_m must be set). Throws artisan::Error on bad
/// parameters.
Waviness estimateWaviness(const GridMesh& mesh, const WavinessParams& params);

}  // namespace artisan::modeling
