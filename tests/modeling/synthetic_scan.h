#pragma once
/// Synthetic organized scans with known answers for the modeling tests: exact ray casting of
/// rectangles and finite cylinders, Gaussian range noise along each ray from a locally seeded
/// generator. Independent of sensorsim/ on purpose (modeling's tests must not need it).

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "artisan/common/organized_scan.h"

namespace artisan::modeling::testing {

struct Rectangle {
  Eigen::Vector3d center;
  Eigen::Vector3d u;  ///< unit, in-plane
  Eigen::Vector3d v;  ///< unit, in-plane, perpendicular to u
  double half_u;
  double half_v;
  [[nodiscard]] Eigen::Vector3d normal() const { return u.cross(v).normalized(); }
};

struct Cylinder {
  Eigen::Vector3d base;  ///< a point on the axis (start of the pipe)
  Eigen::Vector3d axis;  ///< unit
  double radius;
  double length;
};

struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

/// A solid box: centre and edges along X.linear()'s columns, full sizes.
struct Box {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size{1, 1, 1};
};

struct Scene {
  std::vector<Rectangle> rectangles;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;

  /// Distance along the ray to the first hit, if any.
  [[nodiscard]] std::optional<double> cast(const Eigen::Vector3d& o,
                                           const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Rectangle& r : rectangles) {
      const Eigen::Vector3d n = r.normal();
      const double den = n.dot(d);
      if (std::abs(den) < 1e-12) continue;
      const double t = n.dot(r.center - o) / den;
      if (t <= 0 || t >= best) continue;
      const Eigen::Vector3d p = o + t * d - r.center;
      if (std::abs(p.dot(r.u)) <= r.half_u && std::abs(p.dot(r.v)) <= r.half_v) best = t;
    }
    for (const Cylinder& c : cylinders) {
      const Eigen::Vector3d w = o - c.base;
      const Eigen::Vector3d dp = d - d.dot(c.axis) * c.axis;
      const Eigen::Vector3d wp = w - w.dot(c.axis) * c.axis;
      const double a = dp.squaredNorm();
      if (a < 1e-14) continue;
      const double b = 2 * wp.dot(dp);
      const double cc = wp.squaredNorm() - c.radius * c.radius;
      const double disc = b * b - 4 * a * cc;
      if (disc < 0) continue;
      for (const double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)}) {
        if (t <= 0 || t >= best) continue;
        const double s = (o + t * d - c.base).dot(c.axis);
        if (s >= 0 && s <= c.length) {
          best = t;
          break;
        }
      }
    }
    for (const Sphere& s : spheres) {
      const Eigen::Vector3d w = o - s.center;
      const double b = d.dot(w);
      const double disc = b * b - d.squaredNorm() * (w.squaredNorm() - s.radius * s.radius);
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / d.squaredNorm();
      if (t > 0 && t < best) best = t;
    }
    for (const Box& bx : boxes) {
      // Slabs in the box frame.
      const Eigen::Vector3d ol = bx.X.inverse() * o;
      const Eigen::Vector3d dl = bx.X.linear().transpose() * d;
      double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        const double h = 0.5 * bx.size[a];
        if (std::abs(dl[a]) < 1e-14) {
          hit = std::abs(ol[a]) <= h;
          continue;
        }
        double ta = (-h - ol[a]) / dl[a], tb = (h - ol[a]) / dl[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0 && t0 < best) best = t0;
    }
    if (std::isfinite(best)) return best;
    return std::nullopt;
  }
};

/// Perceptron-like spherical grid: pixel (row, col) -> elevation, azimuth; sensor frame
/// x right, y down, z forward.
struct SphericalScanner {
  int width = 256;
  int height = 256;
  double fov_h_rad = 60.0 * M_PI / 180.0;
  double fov_v_rad = 60.0 * M_PI / 180.0;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  double sigma_m = 0.06;
  double max_range_m = 40.0;

  [[nodiscard]] Eigen::Vector3d ray_S(int row, int col) const {
    const double el = (0.5 - (row + 0.5) / height) * fov_v_rad;
    const double az = ((col + 0.5) / width - 0.5) * fov_h_rad;
    return {std::cos(el) * std::sin(az), -std::sin(el), std::cos(el) * std::cos(az)};
  }
};

/// Pinhole camera (like the real scans): ray through the pixel centre.
struct PinholeScanner {
  int width = 320;
  int height = 240;
  double focal_px = 300.0;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  double sigma_m = 0.002;
  double max_range_m = 10.0;
  [[nodiscard]] Eigen::Vector3d ray_S(int row, int col) const {
    return Eigen::Vector3d((col + 0.5 - width / 2.0) / focal_px,
                           (row + 0.5 - height / 2.0) / focal_px, 1.0)
        .normalized();
  }
};

template <typename Scanner>
std::vector<OrganizedScan> scanFrames(const Scene& scene, const Scanner& scanner, int frames,
                                      unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, scanner.sigma_m);
  std::vector<OrganizedScan> out;
  const Eigen::Vector3d o = scanner.X_FS.translation();
  std::vector<double> truth(static_cast<std::size_t>(scanner.width) * scanner.height, -1.0);
  std::vector<Eigen::Vector3d> dirs(truth.size());
  for (int r = 0; r < scanner.height; ++r) {
    for (int c = 0; c < scanner.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * scanner.width + c;
      dirs[i] = scanner.X_FS.linear() * scanner.ray_S(r, c);
      if (auto t = scene.cast(o, dirs[i]); t && *t < scanner.max_range_m) truth[i] = *t;
    }
  }
  for (int f = 0; f < frames; ++f) {
    OrganizedScan scan = OrganizedScan::empty(scanner.width, scanner.height);
    scan.X_FS = scanner.X_FS;
    scan.source = "synthetic frame " + std::to_string(f);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (truth[i] < 0) continue;
      scan.p_FP[i] = (o + (truth[i] + noise(rng)) * dirs[i]).cast<float>();
      scan.intensity[i] = 100.0f;
    }
    out.push_back(std::move(scan));
  }
  return out;
}

/// Sensor at `eye` looking at `target`, with image rows going down along -z_world (z up).
inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

}  // namespace artisan::modeling::testing
