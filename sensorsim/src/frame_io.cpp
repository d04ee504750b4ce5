#include <algorithm>
#include <cmath>

#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"
#include "artisan/common/pgm.h"
#include "artisan/common/png.h"
#include "artisan/sensorsim/scanner.h"

namespace artisan::sensorsim {

std::array<std::uint8_t, 3> labelColor(int index) {
  if (index < 0) return {0, 0, 0};
  // Hues spaced by the golden angle: neighbouring indices get clearly different colours.
  const double hue = std::fmod(index * 0.61803398874989485 + 0.1, 1.0) * 6.0;
  const double saturation = index % 2 == 0 ? 0.75 : 0.55, value = index % 3 == 0 ? 0.95 : 0.8;
  const int sector = static_cast<int>(hue);
  const double f = hue - sector;
  const double p = value * (1 - saturation), q = value * (1 - saturation * f),
               t = value * (1 - saturation * (1 - f));
  double r = 0, g = 0, b = 0;
  switch (sector % 6) {
    case 0:
      r = value, g = t, b = p;
      break;
    case 1:
      r = q, g = value, b = p;
      break;
    case 2:
      r = p, g = value, b = t;
      break;
    case 3:
      r = p, g = q, b = value;
      break;
    case 4:
      r = t, g = p, b = value;
      break;
    default:
      r = value, g = p, b = q;
      break;
  }
  const auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * x)); };
  return {byte(r), byte(g), byte(b)};
}

FrameFiles saveFrame(const std::filesystem::path& dir, const std::string& stem,
                     const SimulatedFrame& frame, const ScannerParams& params) {
  const OrganizedScan& scan = frame.scan;
  const std::size_t n = scan.size();
  ARTISAN_THROW_UNLESS(frame.label.size() == n && frame.range_m.size() == n, "saveFrame: frame '",
                       stem, "' has inconsistent per-pixel arrays");
  FrameFiles files;
  files.pcd = dir / (stem + ".pcd");
  files.range_png = dir / (stem + "-range.png");
  files.reflectance_png = dir / (stem + "-reflectance.png");
  files.label_png = dir / (stem + "-label.png");
  files.label_pgm = dir / (stem + "-label.pgm");

  writePcd(files.pcd, scan, PcdEncoding::kBinary);

  std::vector<std::uint8_t> range(n, 0), reflectance(n, 0), label_rgb(3 * n, 0);
  std::vector<std::uint16_t> label_index(n, 0);
  // Contrast: the frame's own nearest..furthest return (within the range window).
  double near_m = params.max_range_m, far_m = params.min_range_m;
  for (const double r : frame.range_m) {
    if (!std::isfinite(r)) continue;
    near_m = std::min(near_m, r);
    far_m = std::max(far_m, r);
  }
  const double span_m = std::max(far_m - near_m, 1e-3);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = frame.range_m[i];
    if (std::isfinite(r)) {
      const double near_to_far = std::clamp((r - near_m) / span_m, 0.0, 1.0);
      range[i] = static_cast<std::uint8_t>(std::lround(255.0 - 239.0 * near_to_far));
      const double rho = std::isfinite(scan.intensity[i]) ? scan.intensity[i] : 0.0;
      reflectance[i] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::sqrt(std::clamp(rho, 0.0, 1.0))));
    }
    const std::array<std::uint8_t, 3> color = labelColor(frame.label[i]);
    std::copy(color.begin(), color.end(), label_rgb.begin() + 3 * i);
    label_index[i] = static_cast<std::uint16_t>(std::clamp(frame.label[i] + 1, 0, 65535));
  }
  writePngGray8(files.range_png, scan.width, scan.height, range);
  writePngGray8(files.reflectance_png, scan.width, scan.height, reflectance);
  writePngRgb8(files.label_png, scan.width, scan.height, label_rgb);
  writePgm16(files.label_pgm, scan.width, scan.height, label_index);
  if (frame.surface_label.size() == n) {
    files.surface_pgm = dir / (stem + "-surface.pgm");
    std::vector<std::uint16_t> surface_index(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      surface_index[i] =
          static_cast<std::uint16_t>(std::clamp(frame.surface_label[i] + 1, 0, 65535));
    }
    writePgm16(files.surface_pgm, scan.width, scan.height, surface_index);
  }
  return files;
}

}  // namespace artisan::sensorsim
