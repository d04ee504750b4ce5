#include "artisan/modeling/predict.h"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/modeling/uncertainty.h"

namespace artisan::modeling {
namespace {

/// The nominal geometry: sensor at the origin looking along +x, axis along z through
/// (range, 0, 0). Parameters: tilts of the axis towards x and y, axis offsets along x and y,
/// radius.
struct Geometry {
  Eigen::Vector3d axis_point;
  Eigen::Vector3d axis{0, 0, 1};
  double radius;
};

Geometry perturbed(const Geometry& g, int k, double h) {
  Geometry out = g;
  switch (k) {
    case 0:
      out.axis = (g.axis + h * Eigen::Vector3d::UnitX()).normalized();
      break;
    case 1:
      out.axis = (g.axis + h * Eigen::Vector3d::UnitY()).normalized();
      break;
    case 2:
      out.axis_point.x() += h;
      break;
    case 3:
      out.axis_point.y() += h;
      break;
    default:
      out.radius += h;
      break;
  }
  return out;
}

constexpr int kLinearisationIterations = 1;

}  // namespace

CylinderAccuracyPrediction predictCylinderAccuracy(const PredictionInput& in) {
  ARTISAN_THROW_UNLESS(in.sigma_m > 0 && std::isfinite(in.sigma_m), "sigma_m must be > 0, got ",
                       in.sigma_m);
  ARTISAN_THROW_UNLESS(in.frames >= 1, "frames must be >= 1, got ", in.frames);
  ARTISAN_THROW_UNLESS(in.radius_m > 0 && std::isfinite(in.radius_m), "radius_m must be > 0, got ",
                       in.radius_m);
  ARTISAN_THROW_UNLESS(in.range_m > in.radius_m && std::isfinite(in.range_m),
                       "range_m must exceed radius_m, got ", in.range_m);
  ARTISAN_THROW_UNLESS(in.length_m > 0 && std::isfinite(in.length_m), "length_m must be > 0, got ",
                       in.length_m);
  ARTISAN_THROW_UNLESS(in.visible_arc_rad <= 2 * std::numbers::pi,
                       "visible_arc_rad must be <= 2 pi, got ", in.visible_arc_rad);
  ARTISAN_THROW_UNLESS(in.pixel_spacing_rad > 0 && in.pixel_spacing_rad < 0.5,
                       "pixel_spacing_rad must be in (0, 0.5), got ", in.pixel_spacing_rad);
  ARTISAN_THROW_UNLESS(in.max_incidence_rad > 0 && in.max_incidence_rad <= std::numbers::pi / 2,
                       "max_incidence_rad must be in (0, pi/2], got ", in.max_incidence_rad);

  CylinderAccuracyPrediction out;
  out.point_sigma_m = in.sigma_m / std::sqrt(static_cast<double>(in.frames));
  const Geometry g{Eigen::Vector3d(in.range_m, 0, 0), Eigen::Vector3d::UnitZ(), in.radius_m};
  const double cos_max_incidence = std::cos(in.max_incidence_rad);
  const double half_arc = in.visible_arc_rad > 0 ? 0.5 * in.visible_arc_rad : std::numbers::pi;
  const double d = in.pixel_spacing_rad;
  const int n_az = static_cast<int>(std::ceil(std::asin(in.radius_m / in.range_m) / d)) + 2;
  const int n_el = static_cast<int>(std::ceil(std::atan(0.5 * in.length_m / in.range_m) / d)) + 2;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  // Smallest step of the differences: small against the radius, far above rounding.
  const double h = 1e-6 * std::max(in.radius_m, 1e-3);
  constexpr int kPhases = 4;
  const double s2 = out.point_sigma_m * out.point_sigma_m;
  // Statistical linearisation: the derivatives are secants over +-1 predicted sigma of each
  // parameter (starting from tangents), iterated to a fixed point.
  Eigen::Matrix<double, 5, 1> steps = Eigen::Matrix<double, 5, 1>::Constant(h);
  Eigen::Matrix<double, 5, 5> cov = Eigen::Matrix<double, 5, 5>::Zero();
  double points = 0;
  double across = 0;
  double arc_max = 0;
  for (int iteration = 0; iteration < kLinearisationIterations; ++iteration) {
    Eigen::Matrix<double, 5, 5> cov_sum = Eigen::Matrix<double, 5, 5>::Zero();
    points = 0;
    across = 0;
    for (int pa = 0; pa < kPhases; ++pa) {
      for (int pe = 0; pe < kPhases; ++pe) {
        Eigen::Matrix<double, 5, 5> info = Eigen::Matrix<double, 5, 5>::Zero();
        int count = 0;
        int middle_row = 0;
        for (int i = -n_el; i <= n_el; ++i) {
          const double el = (i + (pe + 0.5) / kPhases) * d;
          int row_count = 0;
          for (int j = -n_az; j <= n_az; ++j) {
            const double az = (j + (pa + 0.5) / kPhases) * d;
            const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                    std::sin(el));
            const Eigen::Vector3d up(u.x(), u.y(), 0.0);
            const double a = up.squaredNorm();
            const double b = -2.0 * in.range_m * u.x();
            const double c = in.range_m * in.range_m - in.radius_m * in.radius_m;
            const double disc = b * b - 4 * a * c;
            if (disc < 0) continue;
            const double t = (-b - std::sqrt(disc)) / (2 * a);
            const Eigen::Vector3d p = t * u;
            if (std::abs(p.z()) > 0.5 * in.length_m) continue;
            const Eigen::Vector3d normal = (p - Eigen::Vector3d(in.range_m, 0, p.z())).normalized();
            if (-normal.dot(u) < cos_max_incidence) continue;  // grazing: no return
            // Angle about the axis from the direction facing the sensor (-x).
            const double arc_angle = std::atan2(std::abs(normal.y()), -normal.x());
            if (arc_angle > half_arc) continue;
            arc_max = std::max(arc_max, arc_angle);
            Eigen::Matrix<double, 5, 1> jrow;
            for (int k = 0; k < 5; ++k) {
              const Geometry gp = perturbed(g, k, steps(k));
              const Geometry gm = perturbed(g, k, -steps(k));
              jrow(k) = (alongRayHitRange(o, u, gp.axis_point, gp.axis, gp.radius) -
                         alongRayHitRange(o, u, gm.axis_point, gm.axis, gm.radius)) /
                        (2 * steps(k));
            }
            info.noalias() += jrow * jrow.transpose();
            ++count;
            ++row_count;
          }
          if (i == 0) middle_row = row_count;
        }
        if (count < 6) {
          out.reason = "too few returns on the pipe: " + std::to_string(count);
          return out;
        }
        Eigen::FullPivLU<Eigen::Matrix<double, 5, 5>> lu(info);
        if (!lu.isInvertible()) {
          out.reason = "singular information: the pipe is too thin or too short for the grid";
          return out;
        }
        cov_sum += lu.inverse();
        points += count;
        across += middle_row;
      }
    }
    cov = s2 * cov_sum / (kPhases * kPhases);
    for (int k = 0; k < 5; ++k) steps(k) = std::max(h, std::sqrt(std::max(0.0, cov(k, k))));
  }
  out.sigma_axis_rad = std::sqrt(cov(0, 0) + cov(1, 1));
  out.sigma_range_m = std::sqrt(cov(2, 2));
  out.sigma_lateral_m = std::sqrt(cov(3, 3));
  out.sigma_position_m = std::sqrt(cov(2, 2) + cov(3, 3));
  out.sigma_radius_m = std::sqrt(cov(4, 4));
  out.points = points / (kPhases * kPhases);
  out.pixels_across = across / (kPhases * kPhases);
  out.visible_arc_rad = 2 * arc_max;
  out.ok = std::isfinite(out.sigma_radius_m) && std::isfinite(out.sigma_position_m);
  if (!out.ok) out.reason = "non-finite covariance";
  return out;
}

}  // namespace artisan::modeling
