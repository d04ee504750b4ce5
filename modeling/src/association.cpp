#include "artisan/modeling/association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <variant>

#include "artisan/common/convex_hull.h"
#include "artisan/common/error.h"
#include "artisan/modeling/moments.h"
#include "artisan/modeling/uncertainty.h"
#include "small_util.h"
#include "union_find.h"

namespace artisan::modeling {

namespace {

double distanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& point,
                      const Eigen::Vector3d& dir) {
  const Eigen::Vector3d d = p - point;
  return (d - d.dot(dir) * dir).norm();
}

/// The middle of the cylinder's axial segment.
Eigen::Vector3d segmentMiddle(const CylinderPrimitive& c) {
  return c.axis_point_F + 0.5 * (c.extent_min_m + c.extent_max_m) * c.axis_direction_F;
}

/// a's axis interval between a's segment and b's, [lo, hi] in a's axial coordinate (empty,
/// lo >= hi, when they overlap).
std::pair<double, double> axialGap(const CylinderPrimitive& a, const CylinderPrimitive& b) {
  const double b0 = (b.axis_point_F - a.axis_point_F).dot(a.axis_direction_F);
  const double sign = a.axis_direction_F.dot(b.axis_direction_F) >= 0 ? 1.0 : -1.0;
  // b's point at parameter t is at b0 + sign * t on a's axis (fusion had sign applied twice
  // here until the merge test below caught it: anti-parallel pieces never overlapped).
  const double lo_b = b0 + std::min(sign * b.extent_min_m, sign * b.extent_max_m);
  const double hi_b = b0 + std::max(sign * b.extent_min_m, sign * b.extent_max_m);
  if (lo_b - a.extent_max_m >= a.extent_min_m - hi_b) return {a.extent_max_m, lo_b};
  return {hi_b, a.extent_min_m};
}

/// Axes parallel and coincident and radii alike: every test of sameCylinder but the gap.
bool coaxial(const CylinderPrimitive& a, const CylinderPrimitive& b,
             const CylinderAssociationParams& p) {
  const double cos_angle = std::abs(a.axis_direction_F.dot(b.axis_direction_F));
  if (cos_angle < std::cos(p.max_axis_angle_rad)) return false;
  if (std::abs(a.radius_m - b.radius_m) > p.max_radius_difference_m) return false;
  const double gate = std::max(p.max_axis_distance_m, p.max_axis_distance_radius_fraction *
                                                          std::max(a.radius_m, b.radius_m));
  // Middles of the segments against the other's axis line.
  const Eigen::Vector3d mid_a = segmentMiddle(a);
  const Eigen::Vector3d mid_b = segmentMiddle(b);
  if (distanceToLine(mid_a, b.axis_point_F, b.axis_direction_F) > gate) return false;
  return distanceToLine(mid_b, a.axis_point_F, a.axis_direction_F) <= gate;
}

/// Whether the view hides the axial interval [lo, hi] of a's axis (radius: the pieces' mean):
/// the pixels whose rays first meet that part of the cylinder measure it or something in front
/// of it, not beyond it (CylinderAssociationParams::max_occluded_gap_m).
bool gapHidden(const CylinderPrimitive& a, double radius_m, double lo, double hi,
               const GridMesh& mesh, const CylinderAssociationParams& p) {
  const Eigen::Vector3d& d = a.axis_direction_F;
  std::size_t rays = 0, beyond = 0;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Eigen::Vector3d& q = mesh.p_FP[i];
    if (!q.allFinite()) continue;
    const double range = (q - mesh.p_FS).norm();
    if (!(range > 0)) continue;
    const Eigen::Vector3d u = (q - mesh.p_FS) / range;
    const auto hit = rayCylinderHit(mesh.p_FS, u, a.axis_point_F, d, radius_m);
    if (!hit) continue;
    if (hit->axial_m <= lo || hit->axial_m >= hi) continue;
    // Near the silhouette the hit range is hypersensitive to the fitted radius and axis (a
    // grazing ray past the real pipe sees what is behind it): only rays within 60 degrees of
    // the surface normal count.
    if (-u.dot(hit->normal_F) < 0.5) continue;
    const double t = hit->range_m;
    ++rays;
    if (range > t + 3.0 * mesh.sigmaAt(i)) ++beyond;
  }
  return rays >= p.min_gap_rays &&
         static_cast<double>(beyond) <= p.max_see_through_fraction * static_cast<double>(rays);
}

/// Whether a sphere, box or cone of `primitives` sits on a's axis within the axial interval
/// [lo, hi] (its centre within the larger of its own half size and `radius_m` of the axis
/// line): an inline component (a valve body, a reducer) between two pipes, which a merge would
/// run the pipe through.
bool inlineBodyInGap(const std::vector<Primitive>& primitives, const CylinderPrimitive& a,
                     double radius_m, double lo, double hi) {
  for (const Primitive& p : primitives) {
    Eigen::Vector3d centre;
    double half_size = 0.0;
    if (const auto body = compactBody(p.shape)) {
      centre = body->centre_F;
      half_size = body->half_size_m;
    } else if (const auto* k = std::get_if<ConePrimitive>(&p.shape)) {
      centre = k->axis_point_F + 0.5 * (k->extent_min_m + k->extent_max_m) * k->axis_direction_F;
      half_size = 0.5 * std::min(k->radius_min_end_m, k->radius_max_end_m);
    } else {
      continue;
    }
    const double s = (centre - a.axis_point_F).dot(a.axis_direction_F);
    if (s <= lo || s >= hi) continue;
    if (distanceToLine(centre, a.axis_point_F, a.axis_direction_F) <= std::max(half_size, radius_m))
      return true;
  }
  return false;
}

/// After a merge of pieces: relabels each absorbed region to its kept one, removes the dropped
/// primitives, renumbers those of kind Shape `prefix`1..n in order and gives each merge
/// (merge_of: primitive index -> merge, -1 none) its kept primitive's new id. Returns each old
/// index's new one (a dropped primitive's: unspecified).
template <class Shape, class Merge>
std::vector<std::size_t> dropAndRenumber(std::vector<Primitive>& primitives,
                                         std::vector<int>& quadric_labels,
                                         const std::unordered_map<int, int>& relabel,
                                         const std::vector<bool>& drop, const std::string& prefix,
                                         const std::vector<std::size_t>& merge_of,
                                         std::vector<Merge>& merges) {
  for (int& label : quadric_labels) {
    if (const auto it = relabel.find(label); it != relabel.end()) label = it->second;
  }
  std::vector<std::size_t> moved_to(primitives.size());
  std::iota(moved_to.begin(), moved_to.end(), 0);
  std::size_t w = 0;
  int next = 0;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (drop[j]) continue;
    if (std::holds_alternative<Shape>(primitives[j].shape)) {
      primitives[j].id = prefix + std::to_string(++next);
      if (merge_of[j] != static_cast<std::size_t>(-1))
        merges[merge_of[j]].kept_id = primitives[j].id;
    }
    if (w != j) primitives[w] = std::move(primitives[j]);
    moved_to[j] = w;
    ++w;
  }
  primitives.resize(w);
  return moved_to;
}

}  // namespace

void validate(const CylinderAssociationParams& p) {
  ARTISAN_THROW_UNLESS(p.max_axis_angle_rad > 0 && p.max_axis_angle_rad <= std::numbers::pi / 2,
                       "max_axis_angle_rad must be in (0, pi/2], got ", p.max_axis_angle_rad);
  ARTISAN_THROW_UNLESS(p.max_axis_distance_m > 0, "max_axis_distance_m must be > 0, got ",
                       p.max_axis_distance_m);
  ARTISAN_THROW_UNLESS(p.max_radius_difference_m > 0, "max_radius_difference_m must be > 0, got ",
                       p.max_radius_difference_m);
  ARTISAN_THROW_UNLESS(p.max_extent_gap_m >= 0, "max_extent_gap_m must be >= 0, got ",
                       p.max_extent_gap_m);
  ARTISAN_THROW_UNLESS(p.max_occluded_gap_m >= 0, "max_occluded_gap_m must be >= 0, got ",
                       p.max_occluded_gap_m);
  ARTISAN_THROW_UNLESS(p.max_see_through_fraction >= 0 && p.max_see_through_fraction < 1,
                       "max_see_through_fraction must be in [0, 1), got ",
                       p.max_see_through_fraction);
  ARTISAN_THROW_UNLESS(p.min_gap_rays >= 1, "min_gap_rays must be >= 1, got ", p.min_gap_rays);
  ARTISAN_THROW_UNLESS(p.max_axis_distance_radius_fraction >= 0,
                       "max_axis_distance_radius_fraction must be >= 0, got ",
                       p.max_axis_distance_radius_fraction);
  ARTISAN_THROW_UNLESS(p.max_nested_radius_ratio >= 0, "max_nested_radius_ratio must be >= 0, got ",
                       p.max_nested_radius_ratio);
}

namespace {

/// `inner` lies inside `outer`'s volume (CylinderAssociationParams::max_nested_radius_ratio):
/// axes within the angle, inner's middle within outer's radius of its axis and within its
/// extent, the radii within the ratio.
bool nested(const CylinderPrimitive& outer, const CylinderPrimitive& inner,
            const CylinderAssociationParams& p) {
  if (!(p.max_nested_radius_ratio >= 1.0)) return false;
  const double ro = outer.radius_m, ri = inner.radius_m;
  if (!(ro > 0 && ri > 0) || std::max(ro, ri) > p.max_nested_radius_ratio * std::min(ro, ri)) {
    return false;
  }
  const Eigen::Vector3d d = outer.axis_direction_F.normalized();
  if (std::abs(d.dot(inner.axis_direction_F.normalized())) < std::cos(p.max_axis_angle_rad)) {
    return false;
  }
  const Eigen::Vector3d mid = segmentMiddle(inner);
  const double t = (mid - outer.axis_point_F).dot(d);
  return t >= outer.extent_min_m && t <= outer.extent_max_m &&
         distanceToLine(mid, outer.axis_point_F, d) < ro;
}

}  // namespace

bool sameCylinder(const CylinderPrimitive& a, const CylinderPrimitive& b,
                  const CylinderAssociationParams& p) {
  if (!coaxial(a, b, p)) return false;
  const auto [lo, hi] = axialGap(a, b);
  return hi - lo <= p.max_extent_gap_m;
}

std::vector<SplitCylinderMerge> mergeSplitCylinders(std::vector<Primitive>& primitives,
                                                    std::vector<int>& quadric_labels,
                                                    const CylinderAssociationParams& params,
                                                    std::vector<std::size_t>* new_index,
                                                    const GridMesh* mesh) {
  validate(params);
  std::vector<int> cyl;  // indices of the cylinders in primitives
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (std::holds_alternative<CylinderPrimitive>(primitives[j].shape))
      cyl.push_back(static_cast<int>(j));
  }
  const int n = static_cast<int>(cyl.size());
  detail::UnionFind uf(n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const auto& ca = std::get<CylinderPrimitive>(primitives[cyl[a]].shape);
      const auto& cb = std::get<CylinderPrimitive>(primitives[cyl[b]].shape);
      // One inside the other's volume: the one with fewer points is a piece of the other's
      // surface (its radius is the worse determined) and joins it, whatever the gap test.
      const bool a_outer = primitives[cyl[a]].point_count >= primitives[cyl[b]].point_count;
      if (a_outer ? nested(ca, cb, params) : nested(cb, ca, params)) {
        uf.join(a, b);
        continue;
      }
      if (!coaxial(ca, cb, params)) continue;
      const auto [lo, hi] = axialGap(ca, cb);
      const double radius_m = 0.5 * (ca.radius_m + cb.radius_m);
      if (hi > lo && inlineBodyInGap(primitives, ca, radius_m, lo, hi)) continue;
      if (hi - lo <= params.max_extent_gap_m ||
          (mesh != nullptr && hi - lo <= params.max_occluded_gap_m &&
           gapHidden(ca, radius_m, lo, hi, *mesh, params))) {
        uf.join(a, b);
      }
    }
  }
  std::vector<std::vector<int>> groups(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) groups[uf.find(a)].push_back(cyl[a]);

  std::vector<SplitCylinderMerge> merges;
  std::vector<bool> drop(primitives.size(), false);
  std::vector<std::size_t> joined(primitives.size());  // old index -> the old index it joins
  std::iota(joined.begin(), joined.end(), 0);
  std::unordered_map<int, int> relabel;  // absorbed region -> kept region
  std::vector<std::size_t> merge_of(primitives.size(), static_cast<std::size_t>(-1));
  for (const std::vector<int>& g : groups) {
    if (g.size() < 2) continue;
    int keep = g.front();
    for (int j : g) {
      if (primitives[j].point_count > primitives[keep].point_count) keep = j;
    }
    Primitive& kept = primitives[keep];
    auto& c = std::get<CylinderPrimitive>(kept.shape);
    SplitCylinderMerge merge;
    merge.absorbed_ids.push_back(kept.id);
    double weighted_radius = 0.0;
    std::size_t points = 0;
    std::size_t radius_points = 0;
    double lo = c.extent_min_m, hi = c.extent_max_m;
    const double kept_radius = c.radius_m;
    for (int j : g) {
      const Primitive& m = primitives[j];
      const auto& mc = std::get<CylinderPrimitive>(m.shape);
      // A nested piece (its radius further from the kept one's than coaxial pieces' may be)
      // adds its points, not its radius or its extent: both are the worse determined.
      points += m.point_count;
      if (std::abs(mc.radius_m - kept_radius) <= params.max_radius_difference_m) {
        weighted_radius += mc.radius_m * static_cast<double>(m.point_count);
        radius_points += m.point_count;
        for (double t : {mc.extent_min_m, mc.extent_max_m}) {
          const double s =
              (mc.axis_point_F + t * mc.axis_direction_F - c.axis_point_F).dot(c.axis_direction_F);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
      }
      if (j == keep) continue;
      merge.absorbed_ids.push_back(m.id);
      if (m.region >= 0 && kept.region >= 0) relabel[m.region] = kept.region;
      drop[j] = true;
      joined[j] = static_cast<std::size_t>(keep);
    }
    if (radius_points > 0) c.radius_m = weighted_radius / static_cast<double>(radius_points);
    c.extent_min_m = lo;
    c.extent_max_m = hi;
    kept.point_count = points;
    merge_of[keep] = merges.size();
    merges.push_back(std::move(merge));
  }
  std::vector<std::size_t> moved_to(primitives.size());
  std::iota(moved_to.begin(), moved_to.end(), 0);
  if (merges.empty()) {
    if (new_index != nullptr) *new_index = std::move(moved_to);
    return merges;
  }
  moved_to = dropAndRenumber<CylinderPrimitive>(primitives, quadric_labels, relabel, drop, "cyl-",
                                                merge_of, merges);
  if (new_index != nullptr) {
    new_index->resize(moved_to.size());
    for (std::size_t j = 0; j < moved_to.size(); ++j) (*new_index)[j] = moved_to[joined[j]];
  }
  return merges;
}

void validate(const PlaneAssociationParams& p) {
  ARTISAN_THROW_UNLESS(p.max_normal_angle_rad > 0 && p.max_normal_angle_rad <= std::numbers::pi / 2,
                       "max_normal_angle_rad must be in (0, pi/2], got ", p.max_normal_angle_rad);
  ARTISAN_THROW_UNLESS(p.max_error_increase_sigma2 > 0,
                       "max_error_increase_sigma2 must be > 0, got ", p.max_error_increase_sigma2);
  ARTISAN_THROW_UNLESS(p.max_mean_square_increase_sigma2 >= 0,
                       "max_mean_square_increase_sigma2 must be >= 0, got ",
                       p.max_mean_square_increase_sigma2);
  ARTISAN_THROW_UNLESS(p.max_see_through_fraction >= 0 && p.max_see_through_fraction < 1,
                       "max_see_through_fraction must be in [0, 1), got ",
                       p.max_see_through_fraction);
  ARTISAN_THROW_UNLESS(p.min_incidence_cos >= 0 && p.min_incidence_cos < 1,
                       "min_incidence_cos must be in [0, 1), got ", p.min_incidence_cos);
}

namespace {

/// A group of coplanar plane pieces while merging: its pixels, their weighted moments
/// (GridMesh::weight, relative to `origin` for conditioning), its own plane's fit error and
/// the correlated-error allowance of its weight (GridMesh::wavinessAt, in m^2).
struct PlaneGroup {
  std::vector<std::size_t> pixels;
  PlaneMoments moments;
  double error_m2 = 0.0;
  double excess_m2 = 0.0;
  /// The outline of its pixels (the convex hull's vertices in its plane), metres in F: the
  /// outline of a union is the hull of its members' outlines.
  std::vector<Eigen::Vector3d> outline_F;
  /// The image rows and columns its pixels span (inclusive). Only the rays within the
  /// bounding box (grown by 2 pixels) of both pieces' are judged: the image of the joined
  /// outline lies within it on a pinhole grid, and on a spherical grid a wide outline bulges a
  /// few pixels beyond it (a row of a plane is a curve there), whose rays go unjudged.
  int row_min = std::numeric_limits<int>::max(), row_max = -1;
  int col_min = std::numeric_limits<int>::max(), col_max = -1;
};

/// The plane (normal towards the sensor) and the convex hull of `pixels`' vertices in it.
struct PlaneWithHull {
  PlaneFit plane;
  Eigen::Vector3d origin_F = Eigen::Vector3d::Zero();  ///< on the plane
  Eigen::Vector3d u_F, v_F;                            ///< in-plane basis
  std::vector<Eigen::Vector2d> hull;
};

/// The convex hull of `points` projected on the plane of unit `normal` through `origin_F`
/// (`plane` left as given).
PlaneWithHull hullOnPlane(const Eigen::Vector3d& normal, const Eigen::Vector3d& origin_F,
                          const std::vector<Eigen::Vector3d>& points) {
  PlaneWithHull out;
  out.u_F = detail::anyPerpendicular(normal);
  out.v_F = normal.cross(out.u_F);
  out.origin_F = origin_F;
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - out.origin_F;
    uv.emplace_back(d.dot(out.u_F), d.dot(out.v_F));
  }
  out.hull = convexHull2d(std::move(uv));
  return out;
}

/// The plane of moments `pm` (of points relative to `origin`), oriented towards `p_FS`, and the
/// convex hull of `points` projected on it.
PlaneWithHull planeWithHull(const PlaneMoments& pm, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& p_FS,
                            const std::vector<Eigen::Vector3d>& points) {
  PlaneFit plane = pm.fit();
  const Eigen::Vector3d mean = pm.s / pm.w + origin;
  if (plane.normal_F.dot(p_FS - mean) < 0) plane.normal_F *= -1.0;
  plane.offset_m = plane.normal_F.dot(mean);
  PlaneWithHull out = hullOnPlane(plane.normal_F, mean, points);
  out.plane = plane;
  return out;
}

/// The least-squares plane (unweighted, as extraction fits one) through `pixels`' vertices, and
/// the hull of `outline_F` in it.
PlaneWithHull planeWithHull(const GridMesh& mesh, const std::vector<std::size_t>& pixels,
                            const std::vector<Eigen::Vector3d>& outline_F) {
  PlaneMoments pm;
  const Eigen::Vector3d first = mesh.p_FP[pixels.front()];
  for (std::size_t i : pixels) pm.add(mesh.p_FP[i] - first);
  return planeWithHull(pm, first, mesh.p_FS, outline_F);
}

std::vector<Eigen::Vector3d> outlineOf(const PlaneWithHull& p) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(p.hull.size());
  for (const Eigen::Vector2d& h : p.hull) out.push_back(p.origin_F + h.x() * p.u_F + h.y() * p.v_F);
  return out;
}

/// The noise of vertex i itself (smoothed), metres: GridMesh::vertex_sigma_m at the pixel's
/// range noise.
double vertexSigmaAt(const GridMesh& mesh, std::size_t i) {
  return (mesh.sigma_m > 0 ? mesh.vertex_sigma_m / mesh.sigma_m : 1.0) * mesh.sigmaAt(i);
}

}  // namespace

std::vector<CoplanarPlaneMerge> mergeCoplanarPlanes(std::vector<Primitive>& primitives,
                                                    std::vector<int>& quadric_labels,
                                                    const GridMesh& mesh,
                                                    const PlaneAssociationParams& params) {
  validate(params);
  ARTISAN_THROW_UNLESS(quadric_labels.size() == mesh.size(),
                       "mergeCoplanarPlanes: ", quadric_labels.size(), " labels for a mesh of ",
                       mesh.size(), " pixels");
  std::vector<int> planes;  // indices of the planes in primitives
  std::unordered_map<int, int> group_of_region;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (std::holds_alternative<PlanePrimitive>(primitives[j].shape) && primitives[j].region >= 0) {
      group_of_region[primitives[j].region] = static_cast<int>(planes.size());
      planes.push_back(static_cast<int>(j));
    }
  }
  const int n = static_cast<int>(planes.size());
  if (n < 2) return {};
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    if (mesh.vertex(i)) {
      origin = mesh.p_FP[i];
      break;
    }
  }
  std::vector<PlaneGroup> groups(static_cast<std::size_t>(n));
  // Each piece's inliers: the pixels of its region within 3 vertex sigmas of its plane (mixed
  // pixels at its silhouette, which a trimmed plane of extraction left out, would tilt its
  // moments).
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    if (!mesh.vertex(i)) continue;
    const auto it = group_of_region.find(quadric_labels[i]);
    if (it == group_of_region.end()) continue;
    const auto& plane = std::get<PlanePrimitive>(primitives[planes[it->second]].shape);
    if (std::abs(plane.normal_F.dot(mesh.p_FP[i]) - plane.offset_m) > 3.0 * vertexSigmaAt(mesh, i))
      continue;
    PlaneGroup& g = groups[it->second];
    g.pixels.push_back(i);
    const int row = static_cast<int>(i) / mesh.width, col = static_cast<int>(i) % mesh.width;
    g.row_min = std::min(g.row_min, row);
    g.row_max = std::max(g.row_max, row);
    g.col_min = std::min(g.col_min, col);
    g.col_max = std::max(g.col_max, col);
    const double w = mesh.weight(i);
    g.moments.add(mesh.p_FP[i] - origin, w);
    g.excess_m2 += w * mesh.wavinessAt(i);
  }
  for (int a = 0; a < n; ++a) {
    PlaneGroup& g = groups[a];
    g.error_m2 = g.moments.fitError();
    // Its outline: extraction's (the hull of its points, or of a trimmed plane's inliers).
    g.outline_F = std::get<PlanePrimitive>(primitives[planes[a]].shape).boundary_F;
  }
  const double sigma2 = std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);
  // E_T of the union in the planar stage's units: sigma^2 plus the smaller piece's
  // correlated-error allowance.
  const auto errorIncrease = [&](const PlaneGroup& a, const PlaneGroup& b) {
    const double e = (a.moments + b.moments).fitError() - a.error_m2 - b.error_m2;
    const double unit = sigma2 + (a.moments.w < b.moments.w ? a.excess_m2 : b.excess_m2);
    return e / unit;
  };
  // Either test of PlaneAssociationParams.
  const auto onePlane = [&](const PlaneGroup& a, const PlaneGroup& b, double e_sigma2) {
    return e_sigma2 <= params.max_error_increase_sigma2 ||
           e_sigma2 <= params.max_mean_square_increase_sigma2 * std::min(a.moments.w, b.moments.w);
  };
  std::vector<Eigen::Vector3d> normal(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a)
    normal[a] = std::get<PlanePrimitive>(primitives[planes[a]].shape).normal_F;
  struct Candidate {
    double cost;
    int a, b;
  };
  std::vector<Candidate> candidates;
  const double cos_max = std::cos(params.max_normal_angle_rad);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (normal[a].dot(normal[b]) < cos_max) continue;
      if (groups[a].pixels.size() < 3 || groups[b].pixels.size() < 3) continue;
      const double cost = errorIncrease(groups[a], groups[b]);
      if (onePlane(groups[a], groups[b], cost)) candidates.push_back({cost, a, b});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.cost < y.cost || (x.cost == y.cost && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  // Ray directions of the pixels with a return, once.
  std::vector<Eigen::Vector3d> ray(mesh.size(), Eigen::Vector3d::Constant(NAN));
  std::vector<double> range(mesh.size(), 0.0);
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    if (!mesh.vertex(i)) continue;
    range[i] = (mesh.p_FP[i] - mesh.p_FS).norm();
    if (range[i] > 0) ray[i] = (mesh.p_FP[i] - mesh.p_FS) / range[i];
  }
  detail::UnionFind uf(n);
  std::vector<int> group_label(mesh.size(), -1);  // group (root) per pixel of a plane piece
  for (int a = 0; a < n; ++a) {
    for (std::size_t i : groups[a].pixels) group_label[i] = a;
  }
  std::vector<std::pair<std::size_t, std::size_t>> judged(static_cast<std::size_t>(n), {0, 0});
  for (const Candidate& c : candidates) {
    const int ra = uf.find(c.a);
    const int rb = uf.find(c.b);
    if (ra == rb) continue;
    PlaneGroup& ga = groups[ra];
    PlaneGroup& gb = groups[rb];
    if (!onePlane(ga, gb, errorIncrease(ga, gb))) continue;
    std::vector<Eigen::Vector3d> outlines = ga.outline_F;
    outlines.insert(outlines.end(), gb.outline_F.begin(), gb.outline_F.end());
    const PlaneWithHull joined =
        planeWithHull(ga.moments + gb.moments, origin, mesh.p_FS, outlines);
    if (joined.hull.size() < 3) continue;
    const Eigen::Vector3d& nrm = joined.plane.normal_F;
    const double sensor_height = nrm.dot(mesh.p_FS) - joined.plane.offset_m;  // > 0: in front
    if (!(sensor_height > 0)) continue;
    std::size_t rays = 0, beyond = 0;
    const int r0 = std::max(0, std::min(ga.row_min, gb.row_min) - 2);
    const int r1 = std::min(mesh.height - 1, std::max(ga.row_max, gb.row_max) + 2);
    const int c0 = std::max(0, std::min(ga.col_min, gb.col_min) - 2);
    const int c1 = std::min(mesh.width - 1, std::max(ga.col_max, gb.col_max) + 2);
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        const std::size_t i = mesh.index(row, col);
        if (!(range[i] > 0)) continue;
        const int gi = group_label[i];
        if (gi >= 0 && (uf.find(gi) == ra || uf.find(gi) == rb)) continue;
        const double cos_in = -nrm.dot(ray[i]);
        if (cos_in < params.min_incidence_cos) continue;
        const double t = sensor_height / cos_in;  // range to the plane along the ray
        const Eigen::Vector3d d = mesh.p_FS + t * ray[i] - joined.origin_F;
        if (!insideConvexPolygon2d(joined.hull,
                                   Eigen::Vector2d(d.dot(joined.u_F), d.dot(joined.v_F))))
          continue;
        ++rays;
        if (range[i] > t + 3.0 * mesh.sigmaAt(i)) ++beyond;
      }
    }
    if (static_cast<double>(beyond) > params.max_see_through_fraction * static_cast<double>(rays))
      continue;
    uf.parent[ra] = rb;
    gb.pixels.insert(gb.pixels.end(), ga.pixels.begin(), ga.pixels.end());
    gb.outline_F = outlineOf(joined);
    gb.row_min = std::min(ga.row_min, gb.row_min);
    gb.row_max = std::max(ga.row_max, gb.row_max);
    gb.col_min = std::min(ga.col_min, gb.col_min);
    gb.col_max = std::max(ga.col_max, gb.col_max);
    gb.moments += ga.moments;
    gb.excess_m2 += ga.excess_m2;
    gb.error_m2 = gb.moments.fitError();
    judged[rb] = {judged[rb].first + judged[ra].first + rays,
                  judged[rb].second + judged[ra].second + beyond};
    ga = PlaneGroup{};
  }

  std::vector<std::vector<int>> members(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) members[uf.find(a)].push_back(a);
  std::vector<CoplanarPlaneMerge> merges;
  std::vector<bool> drop(primitives.size(), false);
  std::unordered_map<int, int> relabel;  // absorbed region -> kept region
  std::vector<std::size_t> merge_of(primitives.size(), static_cast<std::size_t>(-1));
  for (int root = 0; root < n; ++root) {
    const std::vector<int>& g = members[root];
    if (g.size() < 2) continue;
    int keep = g.front();
    for (int a : g) {
      if (primitives[planes[a]].point_count > primitives[planes[keep]].point_count) keep = a;
    }
    Primitive& kept = primitives[planes[keep]];
    CoplanarPlaneMerge merge;
    merge.absorbed_ids.push_back(kept.id);
    merge.gap_rays = judged[root].first;
    merge.see_through_rays = judged[root].second;
    for (int a : g) {
      if (a == keep) continue;
      merge.absorbed_ids.push_back(primitives[planes[a]].id);
      relabel[primitives[planes[a]].region] = kept.region;
      drop[planes[a]] = true;
    }
    const std::vector<std::size_t>& pixels = groups[root].pixels;
    const PlaneWithHull fit = planeWithHull(mesh, pixels, groups[root].outline_F);
    PlanePrimitive shape;
    shape.normal_F = fit.plane.normal_F;
    shape.offset_m = fit.plane.offset_m;
    shape.boundary_F = outlineOf(fit);
    kept.shape = std::move(shape);
    kept.point_count = pixels.size();
    kept.fit_rms_m = std::sqrt(fit.plane.sum_sq_m2 / static_cast<double>(pixels.size()));
    merge_of[planes[keep]] = merges.size();
    merges.push_back(std::move(merge));
  }
  if (merges.empty()) return merges;
  dropAndRenumber<PlanePrimitive>(primitives, quadric_labels, relabel, drop, "pl-", merge_of,
                                  merges);
  return merges;
}

void validate(const FragmentParams& p) {
  ARTISAN_THROW_UNLESS(p.gate_vertex_sigma > 0, "fragments: gate_vertex_sigma must be > 0, got ",
                       p.gate_vertex_sigma);
  ARTISAN_THROW_UNLESS(p.min_remaining_fraction >= 0 && p.min_remaining_fraction <= 1,
                       "fragments: min_remaining_fraction must be in [0, 1], got ",
                       p.min_remaining_fraction);
}

std::vector<FragmentAbsorption> absorbPlaneFragments(std::vector<Primitive>& primitives,
                                                     std::vector<int>& quadric_labels,
                                                     const GridMesh& mesh,
                                                     const FragmentParams& params) {
  validate(params);
  ARTISAN_THROW_UNLESS(quadric_labels.size() == mesh.size(),
                       "absorbPlaneFragments: ", quadric_labels.size(), " labels for a mesh of ",
                       mesh.size(), " pixels");
  std::vector<FragmentAbsorption> out;
  int max_label = -1;
  for (int label : quadric_labels) max_label = std::max(max_label, label);
  if (max_label < 0) return out;
  const auto n_labels = static_cast<std::size_t>(max_label) + 1;
  // Region -> its primitive (-1: none); regions no plane may take pixels from.
  std::vector<int> owner(n_labels, -1);
  std::vector<char> protect(n_labels, 0);
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    const Primitive& p = primitives[j];
    const bool soft = std::holds_alternative<PlanePrimitive>(p.shape) ||
                      std::holds_alternative<QuadricPrimitive>(p.shape);
    if (p.region >= 0 && static_cast<std::size_t>(p.region) < n_labels) {
      owner[p.region] = static_cast<int>(j);
      if (!soft) protect[p.region] = 1;
    }
    if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
      for (int r : box->face_regions) {
        if (r >= 0 && static_cast<std::size_t>(r) < n_labels) protect[r] = 1;
      }
    }
  }
  const auto planeOf = [&](int region) -> const PlanePrimitive* {
    if (region < 0 || owner[region] < 0) return nullptr;
    return std::get_if<PlanePrimitive>(&primitives[owner[region]].shape);
  };
  const auto distance = [&](const PlanePrimitive& pl, std::size_t i) {
    return std::abs(pl.normal_F.dot(mesh.p_FP[i]) - pl.offset_m);
  };
  std::vector<std::size_t> size_before(n_labels, 0);
  for (int label : quadric_labels) {
    if (label >= 0) ++size_before[label];
  }
  // The planes, largest first: each grows from its region through mesh links into the pixels
  // of other soft regions (or none) that lie on it, a pixel of another plane only where it
  // does not lie on that one.
  std::vector<int> plane_regions;
  for (std::size_t r = 0; r < n_labels; ++r) {
    if (planeOf(static_cast<int>(r)) != nullptr) plane_regions.push_back(static_cast<int>(r));
  }
  std::sort(plane_regions.begin(), plane_regions.end(), [&](int x, int y) {
    return size_before[x] > size_before[y] || (size_before[x] == size_before[y] && x < y);
  });
  std::vector<std::vector<Eigen::Vector3d>> taken(n_labels);
  std::vector<std::unordered_map<int, std::size_t>> taken_from(n_labels);
  std::vector<std::size_t> queue;
  for (const int region : plane_regions) {
    const PlanePrimitive& pl = *planeOf(region);
    queue.clear();
    for (std::size_t i = 0; i < mesh.size(); ++i) {
      if (quadric_labels[i] == region) queue.push_back(i);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t i = queue[head];
      const int r = static_cast<int>(i) / mesh.width, c = static_cast<int>(i) % mesh.width;
      for (int k = 0; k < 8; ++k) {
        if (!mesh.linked(i, k)) continue;
        const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
        const int b = quadric_labels[j];
        if (b == region || (b >= 0 && protect[b])) continue;
        const double gate = params.gate_vertex_sigma * vertexSigmaAt(mesh, j);
        const double d = distance(pl, j);
        if (d > gate) continue;
        // Another plane keeps the pixels that lie on it (nearly coplanar neighbours would
        // otherwise trade pixels on the noise).
        if (const PlanePrimitive* other = planeOf(b);
            other != nullptr && distance(*other, j) <= gate)
          continue;
        if (b >= 0) ++taken_from[region][b];
        quadric_labels[j] = region;
        taken[region].push_back(mesh.p_FP[j]);
        queue.push_back(j);
      }
    }
  }
  // What each region has left; a soft primitive left with too little is removed.
  std::vector<std::size_t> size_after(n_labels, 0);
  for (int label : quadric_labels) {
    if (label >= 0) ++size_after[label];
  }
  std::vector<char> removed(primitives.size(), 0);
  for (std::size_t r = 0; r < n_labels; ++r) {
    if (owner[r] < 0 || protect[r] || size_after[r] >= size_before[r]) continue;  // not shrunk
    Primitive& p = primitives[owner[r]];
    if (static_cast<double>(size_after[r]) <
        params.min_remaining_fraction * static_cast<double>(size_before[r])) {
      removed[owner[r]] = 1;
    } else {
      const std::size_t lost = size_before[r] - size_after[r];
      p.point_count = p.point_count > lost ? p.point_count - lost : 0;
    }
  }
  for (const int region : plane_regions) {
    if (taken[region].empty()) continue;
    Primitive& p = primitives[owner[region]];
    p.point_count += taken[region].size();
    auto& plane = std::get<PlanePrimitive>(p.shape);
    std::vector<Eigen::Vector3d> points = plane.boundary_F;
    points.insert(points.end(), taken[region].begin(), taken[region].end());
    plane.boundary_F =
        outlineOf(hullOnPlane(plane.normal_F, plane.offset_m * plane.normal_F, points));
    for (const auto& [from, count] : taken_from[region]) {
      FragmentAbsorption report;
      report.plane_id = p.id;
      report.region = from;
      if (owner[from] >= 0 && removed[owner[from]])
        report.primitive_id = primitives[owner[from]].id;
      report.pixels = count;
      out.push_back(std::move(report));
    }
  }
  std::size_t w = 0;
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (removed[j]) continue;
    if (w != j) primitives[w] = std::move(primitives[j]);
    ++w;
  }
  primitives.resize(w);
  return out;
}

}  // namespace artisan::modeling
