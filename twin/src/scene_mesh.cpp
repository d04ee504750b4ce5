#include "artisan/twin/scene_mesh.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "artisan/common/error.h"
#include "artisan/twin/solids.h"

namespace artisan::twin {
namespace {

/// Appends triangles to `soup` for one object, all tagged with `object_index`.
class SoupBuilder {
 public:
  SoupBuilder(TriangleSoup& soup, const Eigen::Isometry3d& X_WO, int object_index)
      : soup_(soup), X_WO_(X_WO), object_index_(object_index) {}

  int vertex(const Eigen::Vector3d& p_O) {
    soup_.vertices_W.push_back(X_WO_ * p_O);
    return static_cast<int>(soup_.vertices_W.size()) - 1;
  }

  /// Skips triangles of (numerically) zero area, e.g. at sphere poles and cone apexes.
  void triangle(int a, int b, int c) {
    const auto& v = soup_.vertices_W;
    const double area2 = (v[b] - v[a]).cross(v[c] - v[a]).norm();
    if (!(area2 > 1e-14)) return;
    soup_.triangles.emplace_back(a, b, c);
    soup_.solid_index.push_back(object_index_);
  }

  /// A parametric surface P(u, v), u in [0, 1] over `nu` segments, v in [0, 1] over `nv`.
  /// Outward normal along dP/du x dP/dv. `wrap_u`: P(1, v) == P(0, v), the seam shares vertices.
  void grid(int nu, int nv, bool wrap_u,
            const std::function<Eigen::Vector3d(double u, double v)>& P_O) {
    const int columns = wrap_u ? nu : nu + 1;
    const int first = static_cast<int>(soup_.vertices_W.size());
    for (int j = 0; j <= nv; ++j) {
      for (int i = 0; i < columns; ++i) {
        vertex(P_O(static_cast<double>(i) / nu, static_cast<double>(j) / nv));
      }
    }
    auto at = [&](int i, int j) { return first + j * columns + (i % columns); };
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  }

  /// A disc of radius `radius_m` in the plane z_O = z_m, facing +z_O (`up`) or -z_O.
  void disc(double radius_m, double z_m, int segments, bool up) {
    if (!(radius_m > 0)) return;
    const int centre = vertex({0, 0, z_m});
    const int first = static_cast<int>(soup_.vertices_W.size());
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      vertex({radius_m * std::cos(a), radius_m * std::sin(a), z_m});
    }
    for (int i = 0; i < segments; ++i) {
      const int p = first + i, q = first + (i + 1) % segments;
      if (up) {
        triangle(centre, p, q);
      } else {
        triangle(centre, q, p);
      }
    }
  }

  /// Appends the tessellation of twin solids (reusing the exporters' tessellation).
  void solids(const std::vector<Solid>& solids, int segments) {
    const TriangleSoup part = tessellate(solids, segments);
    const int base = static_cast<int>(soup_.vertices_W.size());
    soup_.vertices_W.insert(soup_.vertices_W.end(), part.vertices_W.begin(), part.vertices_W.end());
    for (const auto& t : part.triangles) {
      soup_.triangles.push_back(t + Eigen::Vector3i::Constant(base));
      soup_.solid_index.push_back(object_index_);
    }
  }

 private:
  TriangleSoup& soup_;
  Eigen::Isometry3d X_WO_;
  int object_index_;
};

}  // namespace

TriangleSoup tessellateScene(const scenes::Scene& scene, const SceneMeshParams& params) {
  const int n = params.circle_segments;
  ARTISAN_THROW_UNLESS(n >= 8, "tessellateScene: circle_segments must be >= 8, got ", n);
  ARTISAN_THROW_UNLESS(params.torus_sweep_segments_per_turn >= 8,
                       "tessellateScene: torus_sweep_segments_per_turn must be >= 8, got ",
                       params.torus_sweep_segments_per_turn);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  TriangleSoup soup;
  for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
    const scenes::Object& object = scene.objects[oi];
    SoupBuilder b(soup, object.X_WO, static_cast<int>(oi));
    std::visit(
        [&](const auto& shape) {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, scenes::PlanePatch>) {
            const Eigen::Vector2d h = shape.half_size_m;
            const int v0 = b.vertex({-h.x(), -h.y(), 0});
            const int v1 = b.vertex({h.x(), -h.y(), 0});
            const int v2 = b.vertex({h.x(), h.y(), 0});
            const int v3 = b.vertex({-h.x(), h.y(), 0});
            b.triangle(v0, v1, v2);
            b.triangle(v0, v2, v3);
          } else if constexpr (std::is_same_v<T, scenes::Box>) {
            Solid box;
            box.kind = Solid::Kind::kBox;
            box.X_WG = object.X_WO;
            box.box_size_m = 2.0 * shape.half_size_m;
            b.solids({box}, n);
          } else if constexpr (std::is_same_v<T, scenes::Cylinder>) {
            if (shape.capped) {
              Solid cylinder;
              cylinder.kind = Solid::Kind::kCylinder;
              cylinder.X_WG = object.X_WO;
              cylinder.radius_m = shape.radius_m;
              cylinder.length_m = shape.length_m;
              b.solids({cylinder}, n);
            } else {
              const double r = shape.radius_m, L = shape.length_m;
              b.grid(n, 1, true, [&](double u, double v) {
                return Eigen::Vector3d(r * std::cos(kTwoPi * u), r * std::sin(kTwoPi * u),
                                       (v - 0.5) * L);
              });
            }
          } else if constexpr (std::is_same_v<T, scenes::Sphere>) {
            const double r = shape.radius_m;
            b.grid(n, std::max(4, n / 2), true, [&](double u, double v) {
              const double azimuth = kTwoPi * u, latitude = (v - 0.5) * std::numbers::pi;
              return Eigen::Vector3d(r * std::cos(latitude) * std::cos(azimuth),
                                     r * std::cos(latitude) * std::sin(azimuth),
                                     r * std::sin(latitude));
            });
          } else if constexpr (std::is_same_v<T, scenes::Cone>) {
            const double r0 = shape.radius_bottom_m, r1 = shape.radius_top_m;
            const double L = shape.length_m;
            b.grid(n, 1, true, [&](double u, double v) {
              const double r = r0 + (r1 - r0) * v;
              return Eigen::Vector3d(r * std::cos(kTwoPi * u), r * std::sin(kTwoPi * u),
                                     (v - 0.5) * L);
            });
            b.disc(r0, -0.5 * L, n, false);
            b.disc(r1, 0.5 * L, n, true);
          } else if constexpr (std::is_same_v<T, scenes::TorusSegment>) {
            const double R = shape.major_radius_m, r = shape.minor_radius_m;
            const double sweep = shape.sweep_rad;
            const bool full_turn = std::abs(sweep) >= kTwoPi - 1e-12;
            const int along =
                std::max(2, static_cast<int>(std::ceil(params.torus_sweep_segments_per_turn *
                                                       std::abs(sweep) / kTwoPi)));
            // u along the sweep, v around the tube: dP/du x dP/dv points out of the tube for a
            // counter-clockwise (positive) sweep.
            b.grid(along, n, full_turn, [&](double u, double v) {
              const double a = sweep * u, t = kTwoPi * v;
              const double rho = R + r * std::cos(t);
              return Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), r * std::sin(t));
            });
          } else if constexpr (std::is_same_v<T, scenes::TriangleMesh>) {
            const int base = static_cast<int>(soup.vertices_W.size());
            for (const auto& p_O : shape.vertices_O) b.vertex(p_O);
            for (const auto& t : shape.triangles) b.triangle(base + t[0], base + t[1], base + t[2]);
          }
        },
        object.shape);
  }
  return soup;
}

}  // namespace artisan::twin
