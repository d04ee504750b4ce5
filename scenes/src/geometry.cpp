/// Exact ray intersection, signed distance and bounds for the ground-truth primitives.
/// Conventions (see geometry.h): rays are unit; a hit reports the smallest t in [t_min, t_max]
/// at which the ray meets the surface (entering or leaving); normals face the ray
/// (n . d <= 0). Grazing rays (tangent to a curved surface, or running along a flat face) count
/// as hits at the first tangent/contact point; a ray lying exactly on a curved lateral surface
/// line (e.g. along a cylinder's wall) is not reported by the side quadric but may hit a cap.
#include "artisan/scenes/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "artisan/common/error.h"

namespace artisan::scenes {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Relative tolerance on the squared half-chord below which a near-tangent ray is snapped to a
/// tangent hit: it accepts rays that miss by at most ~1e-12 of the radius (rounding only).
constexpr double kGrazeRel = 1e-12;
/// Geometric tolerance for accepting a double root of the torus quartic as a grazing hit.
constexpr double kTorusGrazeTol_m = 1e-9;

/// Keeps the closest candidate hit within [t_min, t_max].
struct Best {
  double t_min;
  double t_max;
  std::optional<ShapeHit> hit;
  void offer(double t, const Eigen::Vector3d& normal_unnormalised, const Eigen::Vector3d& dir) {
    if (!(t >= t_min && t <= t_max)) return;
    if (hit && t >= hit->t) return;
    Eigen::Vector3d n = normal_unnormalised;
    const double norm = n.norm();
    if (!(norm > 0.0))
      n = -dir;  // degenerate gradient (a cone apex): face the ray
    else
      n /= norm;
    if (n.dot(dir) > 0.0) n = -n;
    hit = ShapeHit{t, n};
  }
};

/// Angle of (x, y) in [0, 2 pi).
double angle0To2Pi(double y, double x) {
  double a = std::atan2(y, x);
  if (a < 0.0) a += kTwoPi;
  return a;
}

/// Roots of a t^2 + b t + c = 0 (any a, b, c), appended in ascending order.
int solveQuadratic(double a, double b, double c, std::array<double, 2>& roots) {
  if (a == 0.0) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  double disc = b * b - 4.0 * a * c;
  const double scale = std::max(b * b, std::abs(4.0 * a * c));
  if (disc < 0.0) {
    if (disc < -kGrazeRel * scale) return 0;
    disc = 0.0;
  }
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (b + std::copysign(sq, b));
  double r0 = q / a;
  double r1 = q != 0.0 ? c / q : r0;
  if (r0 > r1) std::swap(r0, r1);
  roots[0] = r0;
  roots[1] = r1;
  return 2;
}

// ---------------------------------------------------------------------------------------------
// Ray intersection per shape. Each fills `best`.

void intersectPatch(const PlanePatch& s, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  if (d.z() != 0.0) {
    const double t = -o.z() / d.z();
    const Eigen::Vector3d p = o + t * d;
    if (std::abs(p.x()) <= s.half_size_m.x() && std::abs(p.y()) <= s.half_size_m.y())
      best.offer(t, n, d);
    return;
  }
  if (o.z() != 0.0) return;
  // The ray lies in the patch's plane: first contact with the rectangle (2-D slab test).
  double t0 = -kInf, t1 = kInf;
  for (int i = 0; i < 2; ++i) {
    const double h = s.half_size_m[i];
    if (d[i] == 0.0) {
      if (std::abs(o[i]) > h) return;
      continue;
    }
    double ta = (-h - o[i]) / d[i], tb = (h - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  const double t = std::max(t0, best.t_min);  // a ray starting on the patch touches it at once
  if (t <= t1) best.offer(t, n, d);
}

void intersectBox(const Box& s, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  double t0 = -kInf, t1 = kInf;
  int axis0 = -1, axis1 = -1;
  for (int i = 0; i < 3; ++i) {
    const double h = s.half_size_m[i];
    if (d[i] == 0.0) {
      if (std::abs(o[i]) > h) return;
      continue;
    }
    double ta = (-h - o[i]) / d[i], tb = (h - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      axis0 = i;
    }
    if (tb < t1) {
      t1 = tb;
      axis1 = i;
    }
  }
  if (t0 > t1) return;
  auto faceNormal = [&](int axis, double t) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (axis >= 0) {
      n[axis] = (o[axis] + t * d[axis]) >= 0.0 ? 1.0 : -1.0;
    }
    return n;
  };
  if (axis0 >= 0) best.offer(t0, faceNormal(axis0, t0), d);
  if (axis1 >= 0) best.offer(t1, faceNormal(axis1, t1), d);
}

/// Side of an infinite cylinder x^2 + y^2 = r^2 clipped to |z| <= half_length.
void intersectCylinderSide(double r, double half_length, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a == 0.0) return;
  // Geometric form: closest approach of the projected ray to the axis, then the half chord.
  const double tc = -(o.x() * d.x() + o.y() * d.y()) / a;
  const double qx = o.x() + tc * d.x(), qy = o.y() + tc * d.y();
  double h2 = (r * r - (qx * qx + qy * qy)) / a;
  if (h2 < 0.0) {
    if (h2 < -kGrazeRel * r * r / a) return;
    h2 = 0.0;
  }
  const double h = std::sqrt(h2);
  for (double t : {tc - h, tc + h}) {
    const Eigen::Vector3d p = o + t * d;
    if (std::abs(p.z()) <= half_length) best.offer(t, Eigen::Vector3d(p.x(), p.y(), 0.0), d);
  }
}

/// A disc of radius r in the plane z = z0.
void intersectDisc(double r, double z0, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  if (d.z() == 0.0 || r <= 0.0) return;
  const double t = (z0 - o.z()) / d.z();
  const Eigen::Vector3d p = o + t * d;
  if (p.x() * p.x() + p.y() * p.y() <= r * r) best.offer(t, Eigen::Vector3d::UnitZ(), d);
}

void intersectCylinder(const Cylinder& s, const Ray& ray, Best& best) {
  const double hl = 0.5 * s.length_m;
  intersectCylinderSide(s.radius_m, hl, ray, best);
  if (s.capped) {
    intersectDisc(s.radius_m, -hl, ray, best);
    intersectDisc(s.radius_m, hl, ray, best);
  }
}

void intersectSphere(const Sphere& s, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double tc = -o.dot(d);
  const Eigen::Vector3d q = o + tc * d;
  const double r = s.radius_m;
  double h2 = r * r - q.squaredNorm();
  if (h2 < 0.0) {
    if (h2 < -kGrazeRel * r * r) return;
    h2 = 0.0;
  }
  const double h = std::sqrt(h2);
  for (double t : {tc - h, tc + h}) best.offer(t, o + t * d, d);
}

void intersectCone(const Cone& s, const Ray& ray, Best& best) {
  const double hl = 0.5 * s.length_m;
  const double k = (s.radius_top_m - s.radius_bottom_m) / s.length_m;  // dr/dz
  const double r0 = 0.5 * (s.radius_top_m + s.radius_bottom_m);        // r at z = 0
  const Eigen::Vector3d& d = ray.direction;
  // Shift the origin to the ray point closest to O for a well-conditioned quadratic.
  const double shift = -ray.origin.dot(d);
  const Eigen::Vector3d o = ray.origin + shift * d;
  const double rz = r0 + k * o.z();
  const double a = d.x() * d.x() + d.y() * d.y() - k * k * d.z() * d.z();
  const double b = 2.0 * (o.x() * d.x() + o.y() * d.y() - k * rz * d.z());
  const double c = o.x() * o.x() + o.y() * o.y() - rz * rz;
  std::array<double, 2> roots{};
  const int n = solveQuadratic(a, b, c, roots);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = o + roots[i] * d;
    if (std::abs(p.z()) > hl) continue;
    if (r0 + k * p.z() < 0.0) continue;  // the mirrored nappe
    best.offer(roots[i] + shift, Eigen::Vector3d(p.x(), p.y(), -k * (r0 + k * p.z())), d);
  }
  intersectDisc(s.radius_bottom_m, -hl, ray, best);
  intersectDisc(s.radius_top_m, hl, ray, best);
}

/// Evaluates sum c[i] s^i.
template <std::size_t N>
double polyEval(const std::array<double, N>& c, int degree, double s) {
  double v = 0.0;
  for (int i = degree; i >= 0; --i) v = v * s + c[static_cast<std::size_t>(i)];
  return v;
}

/// Geometric signed distance to the full torus (for grazing tests).
double fullTorusDistance(double R, double r, const Eigen::Vector3d& p) {
  const double rho = std::hypot(p.x(), p.y());
  return std::hypot(rho - R, p.z()) - r;
}

/// At most four ascending roots (a quartic has no more), without heap allocation: the torus
/// test runs for every ray that enters a torus' box.
struct Roots {
  std::array<double, 4> value{};
  int count = 0;
  void push(double s) { value[static_cast<std::size_t>(count++)] = s; }
  [[nodiscard]] bool empty() const { return count == 0; }
  [[nodiscard]] double back() const { return value[static_cast<std::size_t>(count - 1)]; }
  [[nodiscard]] const double* begin() const { return value.data(); }
  [[nodiscard]] const double* end() const { return value.data() + count; }
};

/// Real roots of the polynomial of `degree` (coefficients ascending) in [lo, hi], ascending.
/// Splits the interval at the roots of the derivative (found recursively) so that the
/// polynomial is monotone on each piece, then refines each sign-changing piece by Newton steps
/// safeguarded by bisection (a step leaving the bracket is replaced by the midpoint) until the
/// iterate stops moving at double precision. Critical points where the polynomial touches
/// zero are returned as (double) roots when `touches(s)` accepts them.
template <typename Touch>
void polyRootsIn(const std::array<double, 5>& c, int degree, double lo, double hi,
                 const Touch& touches, bool top, Roots& out) {
  if (degree == 1) {
    if (c[1] != 0.0) {
      const double s = -c[0] / c[1];
      if (s >= lo && s <= hi) out.push(s);
    }
    return;
  }
  std::array<double, 5> dc{};
  for (int i = 1; i <= degree; ++i)
    dc[static_cast<std::size_t>(i - 1)] = i * c[static_cast<std::size_t>(i)];
  Roots crit;
  polyRootsIn(dc, degree - 1, lo, hi, touches, false, crit);
  std::array<double, 6> knots{};
  int n_knots = 0;
  knots[static_cast<std::size_t>(n_knots++)] = lo;
  for (double s : crit)
    if (s > knots[static_cast<std::size_t>(n_knots - 1)] && s < hi)
      knots[static_cast<std::size_t>(n_knots++)] = s;
  knots[static_cast<std::size_t>(n_knots++)] = hi;
  auto f = [&](double s) { return polyEval(c, degree, s); };
  auto df = [&](double s) { return polyEval(dc, degree - 1, s); };
  for (int k = 0; k + 1 < n_knots; ++k) {
    double a = knots[static_cast<std::size_t>(k)], b = knots[static_cast<std::size_t>(k + 1)];
    double fa = f(a);
    const double fb = f(b);
    if (fa == 0.0) {
      if (out.empty() || out.back() < a) out.push(a);
      continue;
    }
    if (fb == 0.0) {
      out.push(b);
      continue;
    }
    if ((fa < 0.0) == (fb < 0.0)) {
      // No sign change: a touching critical point at the interior knot may be a double root.
      if (top && k + 1 < n_knots - 1 && touches(b) && (out.empty() || out.back() < b)) out.push(b);
      continue;
    }
    double x = 0.5 * (a + b);
    for (int it = 0; it < 200; ++it) {
      const double fx = f(x);
      if (fx == 0.0) break;
      if ((fx < 0.0) == (fa < 0.0)) {
        a = x;
        fa = fx;
      } else {
        b = x;
      }
      const double slope = df(x);
      double next = slope != 0.0 ? x - fx / slope : a;
      if (!(next > a && next < b)) next = 0.5 * (a + b);
      if (next == x || next <= a || next >= b) break;
      x = next;
    }
    out.push(x);
  }
}

/// Entry/exit of a ray with an axis-aligned box (inclusive), or false.
bool clipToBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               double& t0, double& t1) {
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < box.min()[i] || o[i] > box.max()[i]) return false;
      continue;
    }
    double ta = (box.min()[i] - o[i]) / d[i], tb = (box.max()[i] - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

void intersectTorus(const TorusSegment& s, const Ray& ray, Best& best) {
  const double R = s.major_radius_m, r = s.minor_radius_m;
  const Eigen::Vector3d& d = ray.direction;
  // Bracket along the ray with the full torus' box, slightly padded.
  const double pad = 1e-6 * (R + r);
  const Eigen::Vector3d ext(R + r + pad, R + r + pad, r + pad);
  const Eigen::AlignedBox3d box(-ext, ext);
  double t0 = best.t_min, t1 = best.t_max;
  if (!clipToBox(box, ray.origin, d, t0, t1)) return;
  // Quartic in s = t - t0, origin p0 on the ray at the box entry (well-conditioned).
  const Eigen::Vector3d p0 = ray.origin + t0 * d;
  const double b = p0.dot(d);
  const double c = p0.squaredNorm() + R * R - r * r;
  const double e2 = d.x() * d.x() + d.y() * d.y();
  const double e1 = 2.0 * (p0.x() * d.x() + p0.y() * d.y());
  const double e0 = p0.x() * p0.x() + p0.y() * p0.y();
  const double R4 = 4.0 * R * R;
  const std::array<double, 5> coeffs{c * c - R4 * e0, 4.0 * b * c - R4 * e1,
                                     4.0 * b * b + 2.0 * c - R4 * e2, 4.0 * b, 1.0};
  auto touches = [&](double sv) {
    return std::abs(fullTorusDistance(R, r, p0 + sv * d)) <= kTorusGrazeTol_m;
  };
  Roots roots;
  polyRootsIn(coeffs, 4, 0.0, t1 - t0, touches, true, roots);
  for (double sv : roots) {
    const Eigen::Vector3d p = p0 + sv * d;
    const double phi = angle0To2Pi(p.y(), p.x());
    const bool in_sweep =
        phi <= s.sweep_rad || (s.sweep_rad >= kTwoPi - 1e-15) || phi >= kTwoPi - 1e-15;
    if (!in_sweep) continue;
    const double rho = std::hypot(p.x(), p.y());
    Eigen::Vector3d n = p;
    if (rho > 0.0) {
      n.x() -= R * p.x() / rho;
      n.y() -= R * p.y() / rho;
    }
    best.offer(t0 + sv, n, d);
    if (best.hit) return;  // roots are ascending: the first accepted one is the answer
  }
}

void intersectMesh(const TriangleMesh& s, const Ray& ray, Best& best) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  for (const Eigen::Vector3i& tri : s.triangles) {
    const Eigen::Vector3d& v0 = s.vertices_O[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& v1 = s.vertices_O[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& v2 = s.vertices_O[static_cast<std::size_t>(tri[2])];
    // Möller–Trumbore, both faces, inclusive edges.
    const Eigen::Vector3d e1 = v1 - v0, e2 = v2 - v0;
    const Eigen::Vector3d pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (det == 0.0) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d tv = o - v0;
    const double u = tv.dot(pv) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = d.dot(qv) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(qv) * inv;
    best.offer(t, e1.cross(e2), d);
  }
}

// ---------------------------------------------------------------------------------------------
// Distances.

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double coneDistance(const Cone& s, const Eigen::Vector3d& p) {
  // Inigo Quilez, sdCappedCone (exact), with the axis along z.
  const double h = 0.5 * s.length_m, r1 = s.radius_bottom_m, r2 = s.radius_top_m;
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()), p.z());
  const Eigen::Vector2d k1(r2, h);
  const Eigen::Vector2d k2(r2 - r1, 2.0 * h);
  const Eigen::Vector2d ca(q.x() - std::min(q.x(), q.y() < 0.0 ? r1 : r2), std::abs(q.y()) - h);
  const Eigen::Vector2d cb =
      q - k1 + k2 * std::clamp((k1 - q).dot(k2) / k2.squaredNorm(), 0.0, 1.0);
  const double sign = (cb.x() < 0.0 && ca.y() < 0.0) ? -1.0 : 1.0;
  return sign * std::sqrt(std::min(ca.squaredNorm(), cb.squaredNorm()));
}

double torusDistance(const TorusSegment& s, const Eigen::Vector3d& p) {
  const double R = s.major_radius_m;
  const double rho = std::hypot(p.x(), p.y());
  double to_arc = 0.0;
  const double phi = angle0To2Pi(p.y(), p.x());
  if (rho == 0.0) {
    to_arc = std::hypot(R, p.z());
  } else if (phi <= s.sweep_rad) {
    to_arc = std::hypot(rho - R, p.z());
  } else {
    const Eigen::Vector3d a(R, 0.0, 0.0);
    const Eigen::Vector3d b(R * std::cos(s.sweep_rad), R * std::sin(s.sweep_rad), 0.0);
    to_arc = std::min((p - a).norm(), (p - b).norm());
  }
  return to_arc - s.minor_radius_m;
}

struct DistanceVisitor {
  const Eigen::Vector3d& p;
  double operator()(const PlanePatch& s) const {
    const double dx = std::max(std::abs(p.x()) - s.half_size_m.x(), 0.0);
    const double dy = std::max(std::abs(p.y()) - s.half_size_m.y(), 0.0);
    return std::sqrt(dx * dx + dy * dy + p.z() * p.z());
  }
  double operator()(const Box& s) const {
    const Eigen::Vector3d q = p.cwiseAbs() - s.half_size_m;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
  double operator()(const Cylinder& s) const {
    const double radial = std::hypot(p.x(), p.y()) - s.radius_m;
    const double axial = std::abs(p.z()) - 0.5 * s.length_m;
    if (s.capped) {
      return std::min(std::max(radial, axial), 0.0) +
             std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
    }
    return std::hypot(radial, std::max(axial, 0.0));
  }
  double operator()(const Sphere& s) const { return p.norm() - s.radius_m; }
  double operator()(const Cone& s) const { return coneDistance(s, p); }
  double operator()(const TorusSegment& s) const { return torusDistance(s, p); }
  double operator()(const TriangleMesh& s) const {
    double best2 = kInf;
    for (const Eigen::Vector3i& tri : s.triangles) {
      const Eigen::Vector3d c = closestOnTriangle(p, s.vertices_O[static_cast<std::size_t>(tri[0])],
                                                  s.vertices_O[static_cast<std::size_t>(tri[1])],
                                                  s.vertices_O[static_cast<std::size_t>(tri[2])]);
      best2 = std::min(best2, (p - c).squaredNorm());
    }
    return std::sqrt(best2);
  }
};

struct BoundsVisitor {
  Eigen::AlignedBox3d operator()(const PlanePatch& s) const {
    const Eigen::Vector3d h(s.half_size_m.x(), s.half_size_m.y(), 0.0);
    return {-h, h};
  }
  Eigen::AlignedBox3d operator()(const Box& s) const { return {-s.half_size_m, s.half_size_m}; }
  Eigen::AlignedBox3d operator()(const Cylinder& s) const {
    const Eigen::Vector3d h(s.radius_m, s.radius_m, 0.5 * s.length_m);
    return {-h, h};
  }
  Eigen::AlignedBox3d operator()(const Sphere& s) const {
    const Eigen::Vector3d h = Eigen::Vector3d::Constant(s.radius_m);
    return {-h, h};
  }
  Eigen::AlignedBox3d operator()(const Cone& s) const {
    const double r = std::max(s.radius_bottom_m, s.radius_top_m);
    const Eigen::Vector3d h(r, r, 0.5 * s.length_m);
    return {-h, h};
  }
  Eigen::AlignedBox3d operator()(const TorusSegment& s) const {
    // The tube at centre-line angle theta spans radii [R - r, R + r] in its meridian plane and
    // z in [-r, r]; x and y are extremal at the sweep ends or at the axis angles k pi/2.
    Eigen::AlignedBox3d box;
    const double R = s.major_radius_m, r = s.minor_radius_m;
    std::vector<double> angles{0.0, std::min(s.sweep_rad, kTwoPi)};
    for (int k = 1; k <= 3; ++k)
      if (k * std::numbers::pi / 2.0 < s.sweep_rad) angles.push_back(k * std::numbers::pi / 2.0);
    for (double a : angles) {
      for (double radius : {R - r, R + r}) {
        box.extend(Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), -r));
        box.extend(Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), r));
      }
    }
    return box;
  }
  Eigen::AlignedBox3d operator()(const TriangleMesh& s) const {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : s.vertices_O) box.extend(v);
    return box;
  }
};

/// Distance from p to an axis-aligned box (0 inside).
double distanceToBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  if (box.isEmpty()) return kInf;
  return (p - p.cwiseMax(box.min()).cwiseMin(box.max())).norm();
}

}  // namespace

std::optional<ShapeHit> intersectShape(const Shape& shape, const Ray& ray_O, double t_min,
                                       double t_max) {
  // |d|^2 within 2e-9 of 1 is |d| within 1e-9 of 1 (to first order), without a square root on
  // this hot path.
  ARTISAN_THROW_UNLESS(
      std::abs(ray_O.direction.squaredNorm() - 1.0) < 2e-9,
      "intersectShape: ray direction must be unit, |d| = ", ray_O.direction.norm());
  Best best{t_min, t_max, std::nullopt};
  if (!(t_min <= t_max)) return std::nullopt;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlanePatch>) intersectPatch(s, ray_O, best);
        if constexpr (std::is_same_v<T, Box>) intersectBox(s, ray_O, best);
        if constexpr (std::is_same_v<T, Cylinder>) intersectCylinder(s, ray_O, best);
        if constexpr (std::is_same_v<T, Sphere>) intersectSphere(s, ray_O, best);
        if constexpr (std::is_same_v<T, Cone>) intersectCone(s, ray_O, best);
        if constexpr (std::is_same_v<T, TorusSegment>) intersectTorus(s, ray_O, best);
        if constexpr (std::is_same_v<T, TriangleMesh>) intersectMesh(s, ray_O, best);
      },
      shape);
  return best.hit;
}

double signedDistance(const Shape& shape, const Eigen::Vector3d& p_O) {
  return std::visit(DistanceVisitor{p_O}, shape);
}

int surfaceIndex(const Shape& shape, const Eigen::Vector3d& p_O) {
  // A cap is where the point lies on the plane z = +-length/2 (within rounding of the hit).
  const auto capOf = [&](double length_m) {
    const double half = 0.5 * length_m;
    const double tol = 1e-7 * (1.0 + half);
    if (std::abs(p_O.z() - half) <= tol) return 1;
    if (std::abs(p_O.z() + half) <= tol) return 2;
    return 0;
  };
  if (const auto* box = std::get_if<Box>(&shape)) {
    // The face: the axis along which the point lies nearest its face plane.
    int axis = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double gap = std::abs(box->half_size_m[a] - std::abs(p_O[a]));
      if (gap < best) {
        best = gap;
        axis = a;
      }
    }
    return 2 * axis + (p_O[axis] < 0.0 ? 1 : 0);
  }
  if (const auto* cylinder = std::get_if<Cylinder>(&shape)) {
    return cylinder->capped ? capOf(cylinder->length_m) : 0;
  }
  if (const auto* cone = std::get_if<Cone>(&shape)) return capOf(cone->length_m);
  return 0;
}

Eigen::AlignedBox3d localBounds(const Shape& shape) { return std::visit(BoundsVisitor{}, shape); }

Eigen::AlignedBox3d worldBounds(const Object& object) {
  const Eigen::AlignedBox3d local = localBounds(object.shape);
  Eigen::AlignedBox3d world;
  if (local.isEmpty()) return world;
  for (int i = 0; i < 8; ++i) {
    world.extend(object.X_WO * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  }
  return world;
}

std::optional<SceneHit> intersectScene(const Scene& scene, const Ray& ray_W, double t_min,
                                       double t_max) {
  std::optional<SceneHit> best;
  double t_best = t_max;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    Eigen::AlignedBox3d bounds = worldBounds(object);
    if (bounds.isEmpty()) continue;
    const double pad = 1e-9 + 1e-12 * bounds.diagonal().norm();
    bounds.min().array() -= pad;
    bounds.max().array() += pad;
    double t0 = t_min, t1 = t_best;
    if (!clipToBox(bounds, ray_W.origin, ray_W.direction, t0, t1)) continue;
    const Eigen::Isometry3d X_OW = object.X_WO.inverse();
    Ray ray_O{X_OW * ray_W.origin, (X_OW.linear() * ray_W.direction).normalized()};
    const std::optional<ShapeHit> hit = intersectShape(object.shape, ray_O, t_min, t_best);
    if (!hit) continue;
    t_best = hit->t;
    best = SceneHit{hit->t, ray_W.origin + hit->t * ray_W.direction,
                    object.X_WO.linear() * hit->normal, static_cast<int>(i)};
  }
  return best;
}

SceneDistance signedDistance(const Scene& scene, const Eigen::Vector3d& p_W) {
  SceneDistance best{kInf, -1};
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    // The distance to a shape is at least the distance to its bounds (not used for torus
    // segments, whose distance beyond the open ends is to the end caps' hemispheres).
    if (!std::holds_alternative<TorusSegment>(object.shape) &&
        distanceToBox(worldBounds(object), p_W) > best.distance_m)
      continue;
    const double dist = signedDistance(object.shape, object.X_WO.inverse() * p_W);
    if (dist < best.distance_m) best = {dist, static_cast<int>(i)};
  }
  return best;
}

}  // namespace artisan::scenes
