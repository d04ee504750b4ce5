#include "artisan/modeling/fusion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <variant>

#include "artisan/common/convex_hull.h"
#include "artisan/common/error.h"
#include "artisan/modeling/sphere.h"
#include "artisan/modeling/torus.h"
#include "union_find.h"

namespace artisan::modeling {
namespace {

struct Ref {
  int view;
  int index;
  const Primitive* primitive;
  const std::vector<RayPoint>* support;
};

/// Orthonormal in-plane basis of a plane with unit normal n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> planeBasis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d t =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(t).normalized();
  return {u, n.cross(u)};
}

bool samePlane(const PlanePrimitive& a, const PlanePrimitive& b, const FusionParams& p) {
  const double dot = a.normal_F.dot(b.normal_F);
  if (std::abs(dot) < std::cos(p.max_normal_angle_rad)) return false;
  const double offset_b = dot >= 0 ? b.offset_m : -b.offset_m;
  if (std::abs(a.offset_m - offset_b) > p.max_plane_offset_m) return false;
  if (a.boundary_F.empty() || b.boundary_F.empty()) return false;
  // Named copies, not structured bindings: clang 14 (Debian 12) cannot capture bindings in a
  // lambda, and the sanitizer builds use clang.
  const auto basis = planeBasis(a.normal_F);
  const Eigen::Vector3d u = basis.first, v = basis.second;
  const auto box = [&](const std::vector<Eigen::Vector3d>& pts) {
    Eigen::AlignedBox2d bx;
    for (const auto& q : pts) bx.extend(Eigen::Vector2d(q.dot(u), q.dot(v)));
    return bx;
  };
  Eigen::AlignedBox2d ba = box(a.boundary_F);
  const Eigen::AlignedBox2d bb = box(b.boundary_F);
  ba.min().array() -= p.plane_overlap_margin_m;
  ba.max().array() += p.plane_overlap_margin_m;
  return ba.intersects(bb);
}

/// A refit's RMS and 1-sigma figures onto the fused primitive.
void takeFitFigures(Primitive& p, double rms_m, double sigma_radius_m, double sigma_axis_rad,
                    double sigma_position_m) {
  p.fit_rms_m = rms_m;
  p.sigma_radius_m = sigma_radius_m;
  p.sigma_axis_rad = sigma_axis_rad;
  p.sigma_position_m = sigma_position_m;
}

/// For each axis of a, the index of b's axis parallel to it (either sign) within
/// max_box_axis_angle_rad; nullopt unless all three pair up.
std::optional<std::array<int, 3>> pairedAxes(const BoxPrimitive& a, const BoxPrimitive& b,
                                             const FusionParams& p) {
  std::array<int, 3> to{-1, -1, -1};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      const double c = std::abs(a.X_FB.linear().col(k).dot(b.X_FB.linear().col(j)));
      if (c >= std::cos(p.max_box_axis_angle_rad)) to[k] = j;
    }
    if (to[k] < 0) return std::nullopt;
  }
  if (to[0] == to[1] || to[1] == to[2] || to[0] == to[2]) return std::nullopt;
  return to;
}

bool sameBox(const BoxPrimitive& a, const BoxPrimitive& b, const FusionParams& p) {
  const auto to = pairedAxes(a, b, p);
  if (!to) return false;
  const Eigen::Vector3d d = b.X_FB.translation() - a.X_FB.translation();
  for (int k = 0; k < 3; ++k) {
    const double size = std::max(a.size_m(k), b.size_m((*to)[k]));
    if (std::abs(d.dot(a.X_FB.linear().col(k))) > p.box_centre_fraction * size) return false;
  }
  return true;
}

/// `box` with each face that has at least `min_points` of `points` on it (the face nearest a
/// point in the box's frame, the point within the face's outline less a 10% band along its
/// edges) moved to their median offset; an axis whose two faces both moved takes its size from
/// them, one whose single face moved keeps its size.
void placeBoxFaces(BoxPrimitive& box, const std::vector<RayPoint>& points, std::size_t min_points) {
  // The band along each edge of a face whose points are not used, as a fraction of the size.
  constexpr double kEdgeBand = 0.1;
  std::array<std::vector<double>, 6> on_face;  // 2k: -axis k, 2k+1: +axis k
  const Eigen::Isometry3d X_BF = box.X_FB.inverse();
  for (const RayPoint& rp : points) {
    const Eigen::Vector3d q = X_BF * rp.p_FP;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(std::abs(q(k)) - 0.5 * box.size_m(k));
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    if (best < 0) continue;
    // Only points well inside the face's outline: near an edge the nearest face is a guess
    // (the adjacent face's points, mixed pixels at the crease).
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      if (k != best && std::abs(q(k)) > (0.5 - kEdgeBand) * box.size_m(k)) inside = false;
    }
    if (inside) on_face[2 * best + (q(best) > 0 ? 1 : 0)].push_back(q(best));
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  Eigen::Vector3d centre_B = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const bool lo_seen = on_face[2 * k].size() >= min_points;
    const bool hi_seen = on_face[2 * k + 1].size() >= min_points;
    double lo = -0.5 * box.size_m(k), hi = 0.5 * box.size_m(k);
    if (lo_seen && hi_seen) {
      lo = median(on_face[2 * k]);
      hi = median(on_face[2 * k + 1]);
      if (!(hi > lo)) continue;  // inconsistent: keep the box's own
    } else if (lo_seen) {
      lo = median(on_face[2 * k]);
      hi = lo + box.size_m(k);
    } else if (hi_seen) {
      hi = median(on_face[2 * k + 1]);
      lo = hi - box.size_m(k);
    }
    box.size_m(k) = hi - lo;
    centre_B(k) = 0.5 * (lo + hi);
  }
  box.X_FB.translation() = box.X_FB * centre_B;
}

/// Least-squares plane through `points`, normal on the side of `reference_normal`.
bool sameSphere(const SpherePrimitive& a, const SpherePrimitive& b, const FusionParams& p) {
  const double r = std::min(a.radius_m, b.radius_m);
  const double tol = p.spheres.merge_fraction * r;
  return (a.center_F - b.center_F).norm() < tol && std::abs(a.radius_m - b.radius_m) < tol;
}

/// The cylinder of a cone's mean radius over its extent (for association only).
CylinderPrimitive meanCylinder(const ConePrimitive& c) {
  CylinderPrimitive out;
  out.axis_point_F = c.axis_point_F;
  out.axis_direction_F = c.axis_direction_F;
  out.radius_m = 0.5 * (c.radius_min_end_m + c.radius_max_end_m);
  out.extent_min_m = c.extent_min_m;
  out.extent_max_m = c.extent_max_m;
  return out;
}

/// Two cones are one reducer when their mean-radius cylinders are one (sameCylinder) and each
/// one's radius at the other's middle agrees within the cylinders' radius tolerance.
bool sameCone(const ConePrimitive& a, const ConePrimitive& b, const FusionParams& p) {
  if (!sameCylinder(meanCylinder(a), meanCylinder(b), p.cylinders)) return false;
  const auto middle = [](const ConePrimitive& c) {
    return c.axis_point_F + 0.5 * (c.extent_min_m + c.extent_max_m) * c.axis_direction_F;
  };
  const auto radiusAtPoint = [](const ConePrimitive& c, const Eigen::Vector3d& q) {
    return c.radiusAt((q - c.axis_point_F).dot(c.axis_direction_F));
  };
  const double tol = p.cylinders.max_radius_difference_m;
  return std::abs(radiusAtPoint(a, middle(b)) - radiusAtPoint(b, middle(b))) <= tol &&
         std::abs(radiusAtPoint(a, middle(a)) - radiusAtPoint(b, middle(a))) <= tol;
}

/// Two elbows are one when their centres are within the larger tube radius, their bend planes
/// within max_torus_normal_angle_rad (either orientation), and both radii agree within
/// spheres.merge_fraction of the smaller.
bool sameTorus(const TorusSegmentPrimitive& a, const TorusSegmentPrimitive& b,
               const FusionParams& p) {
  const double r = std::max(a.minor_radius_m, b.minor_radius_m);
  if ((a.X_FT.translation() - b.X_FT.translation()).norm() > r) return false;
  const double cos_normal = std::abs(a.X_FT.linear().col(2).dot(b.X_FT.linear().col(2)));
  if (cos_normal < std::cos(p.max_torus_normal_angle_rad)) return false;
  const double f = p.spheres.merge_fraction;
  return std::abs(a.major_radius_m - b.major_radius_m) <
             f * std::min(a.major_radius_m, b.major_radius_m) &&
         std::abs(a.minor_radius_m - b.minor_radius_m) <
             f * std::min(a.minor_radius_m, b.minor_radius_m);
}

/// The cone `keep` with its extent grown to cover `other`'s (projected on keep's axis); the end
/// radii follow keep's taper to the new ends.
ConePrimitive coverCone(const ConePrimitive& keep, const ConePrimitive& other) {
  ConePrimitive out = keep;
  for (const double t : {other.extent_min_m, other.extent_max_m}) {
    const Eigen::Vector3d q = other.axis_point_F + t * other.axis_direction_F;
    const double s = (q - keep.axis_point_F).dot(keep.axis_direction_F);
    out.extent_min_m = std::min(out.extent_min_m, s);
    out.extent_max_m = std::max(out.extent_max_m, s);
  }
  out.radius_min_end_m = std::max(0.0, keep.radiusAt(out.extent_min_m));
  out.radius_max_end_m = std::max(0.0, keep.radiusAt(out.extent_max_m));
  return out;
}

/// The elbow `keep` with its sweep grown to cover `other`'s arc ends (angles about keep's axis,
/// unwrapped about keep's middle; at most a full turn).
TorusSegmentPrimitive coverTorus(const TorusSegmentPrimitive& keep,
                                 const TorusSegmentPrimitive& other) {
  const double mid = 0.5 * keep.sweep_rad;
  double lo = 0.0, hi = keep.sweep_rad;
  for (const double th : {0.0, other.sweep_rad}) {
    const Eigen::Vector3d end_F =
        other.X_FT * Eigen::Vector3d(other.major_radius_m * std::cos(th),
                                     other.major_radius_m * std::sin(th), 0.0);
    const Eigen::Vector3d p_T = keep.X_FT.inverse() * end_F;
    double a = std::atan2(p_T.y(), p_T.x());
    while (a - mid > std::numbers::pi) a -= 2 * std::numbers::pi;
    while (a - mid < -std::numbers::pi) a += 2 * std::numbers::pi;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  TorusSegmentPrimitive out = keep;
  out.X_FT.linear() = keep.X_FT.linear() * Eigen::AngleAxisd(lo, Eigen::Vector3d::UnitZ()).matrix();
  out.sweep_rad = std::min(hi - lo, 2 * std::numbers::pi);
  return out;
}

bool refitPlane(const std::vector<RayPoint>& points, const Eigen::Vector3d& reference_normal,
                PlanePrimitive& out, double& rms) {
  if (points.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p.p_FP;
  c /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov.noalias() += (p.p_FP - c) * (p.p_FP - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  if (n.dot(reference_normal) < 0) n = -n;
  if (!n.allFinite()) return false;
  out.normal_F = n;
  out.offset_m = n.dot(c);
  rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / static_cast<double>(points.size()));
  const auto [u, v] = planeBasis(n);
  std::vector<Eigen::Vector2d> q;
  q.reserve(points.size());
  for (const auto& p : points) q.emplace_back(p.p_FP.dot(u), p.p_FP.dot(v));
  out.boundary_F.clear();
  for (const auto& h : convexHull2d(std::move(q))) {
    out.boundary_F.push_back(out.offset_m * n + h.x() * u + h.y() * v);
  }
  return true;
}

}  // namespace

ViewModel makeViewModel(const ModelResult& result, const RangeImage& averaged,
                        const Eigen::Isometry3d& X_FS, std::string name) {
  ARTISAN_THROW_UNLESS(averaged.width == result.roi.cols && averaged.height == result.roi.rows,
                       "makeViewModel: averaged image ", averaged.width, "x", averaged.height,
                       " does not match the ROI ", result.roi.cols, "x", result.roi.rows);
  ARTISAN_THROW_UNLESS(result.quadric_labels.size() == averaged.size(),
                       "makeViewModel: ", result.quadric_labels.size(), " labels for ",
                       averaged.size(), " pixels");
  ViewModel view;
  view.name = std::move(name);
  view.X_FS = X_FS;
  view.primitives = result.primitives;
  view.sigma_m = result.sigma_m > 0 ? result.sigma_m : 0.01;
  view.support.resize(result.primitives.size());
  view.image = averaged;
  // Region label -> primitive index.
  // A box's support is its faces' regions (findBoxes replaced those planes by the box).
  const auto regionsOf = [](const Primitive& p) {
    std::vector<int> regions{p.region};
    if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
      regions.insert(regions.end(), box->face_regions.begin(), box->face_regions.end());
    }
    return regions;
  };
  int max_label = -1;
  for (const Primitive& p : result.primitives) {
    for (int r : regionsOf(p)) max_label = std::max(max_label, r);
  }
  std::vector<int> of_label(static_cast<std::size_t>(max_label + 1), -1);
  for (std::size_t k = 0; k < result.primitives.size(); ++k) {
    for (int r : regionsOf(result.primitives[k])) {
      if (r >= 0 && of_label[r] < 0) of_label[r] = static_cast<int>(k);
    }
  }
  // Cylinders refit on a model-chosen support (support.h) keep that support.
  std::vector<bool> own_support(result.primitives.size(), false);
  for (const SupportRefinement& s : result.support_refinements) {
    if (!s.refit || s.primitive >= result.primitives.size()) continue;
    own_support[s.primitive] = true;
    for (std::size_t i : s.pixels) {
      if (i >= averaged.size() || !averaged.valid(i)) continue;
      view.support[s.primitive].push_back({averaged.point_F(i), averaged.p_FS, view.sigma_m});
    }
  }
  for (std::size_t i = 0; i < averaged.size(); ++i) {
    const int label = result.quadric_labels[i];
    if (label < 0 || label > max_label || of_label[label] < 0) continue;
    if (own_support[of_label[label]]) continue;
    const float r = averaged.range_m[i];
    const Eigen::Vector3f& u = averaged.ray_F[i];
    if (!std::isfinite(r) || !u.allFinite()) continue;
    view.support[of_label[label]].push_back(
        {averaged.p_FS + static_cast<double>(r) * u.cast<double>(), averaged.p_FS, view.sigma_m});
  }
  return view;
}

ViewModel reconstructView(const std::vector<OrganizedScan>& frames,
                          const ReconstructionParams& params, std::string name) {
  // No extent walk behind occluders: fusion measures each cylinder on every view's pixels
  // within its members' extents, and an extent carried on in one view gathered other objects'
  // pixels in the others (IODOX, three poses: a 5.71 cm line +1.2 -> +13.5 mm). The other
  // views fill what one view's occluders hid.
  ReconstructionParams view_params = params;
  view_params.support.max_occluded_extension_m = 0.0;
  const ModelResult result = reconstruct(frames, view_params);
  const RangeImage averaged = averageFrames(frames, result.roi, params.averaging);
  return makeViewModel(result, averaged, frames.front().X_FS, std::move(name));
}

FusionResult fuseViews(const std::vector<ViewModel>& views, const FusionParams& params) {
  validate(params.cylinders);
  ARTISAN_THROW_UNLESS(params.max_normal_angle_rad > 0 && params.max_normal_angle_rad <= M_PI / 2,
                       "max_normal_angle_rad must be in (0, pi/2], got ",
                       params.max_normal_angle_rad);
  ARTISAN_THROW_UNLESS(params.max_plane_offset_m > 0, "max_plane_offset_m must be > 0, got ",
                       params.max_plane_offset_m);
  ARTISAN_THROW_UNLESS(
      params.max_torus_normal_angle_rad > 0 && params.max_torus_normal_angle_rad <= M_PI / 2,
      "max_torus_normal_angle_rad must be in (0, pi/2], got ", params.max_torus_normal_angle_rad);
  ARTISAN_THROW_UNLESS(params.spheres.merge_fraction >= 0 && params.spheres.merge_fraction < 1,
                       "spheres.merge_fraction must be in [0, 1), got ",
                       params.spheres.merge_fraction);
  ARTISAN_THROW_UNLESS(params.max_box_axis_angle_rad > 0 &&
                           params.max_box_axis_angle_rad <= M_PI / 4 &&
                           params.box_centre_fraction > 0 && params.box_centre_fraction <= 1 &&
                           params.min_box_face_points >= 1,
                       "need 0 < max_box_axis_angle_rad <= pi/4, 0 < box_centre_fraction <= 1 and "
                       "min_box_face_points >= 1, got ",
                       params.max_box_axis_angle_rad, ", ", params.box_centre_fraction, ", ",
                       params.min_box_face_points);
  ARTISAN_THROW_UNLESS(params.plane_overlap_margin_m >= 0,
                       "plane_overlap_margin_m must be >= 0, got ", params.plane_overlap_margin_m);
  std::vector<Ref> refs;
  for (std::size_t v = 0; v < views.size(); ++v) {
    ARTISAN_THROW_UNLESS(views[v].support.size() == views[v].primitives.size(), "view ",
                         views[v].name, ": ", views[v].support.size(), " supports for ",
                         views[v].primitives.size(), " primitives");
    for (std::size_t k = 0; k < views[v].primitives.size(); ++k) {
      refs.push_back({static_cast<int>(v), static_cast<int>(k), &views[v].primitives[k],
                      &views[v].support[k]});
    }
  }
  // The views' images for the cross-view support of cylinders: all views must have one.
  std::vector<ViewImage> images;
  if (params.cross_view_support.enabled) {
    for (const ViewModel& v : views) {
      if (v.image.size() == 0) {
        images.clear();
        break;
      }
      images.push_back({&v.image, v.sigma_m > 0 ? v.sigma_m : 0.01});
    }
  }
  const int n = static_cast<int>(refs.size());
  detail::UnionFind uf(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto& si = refs[i].primitive->shape;
      const auto& sj = refs[j].primitive->shape;
      const auto* ci = std::get_if<CylinderPrimitive>(&si);
      const auto* cj = std::get_if<CylinderPrimitive>(&sj);
      const auto* pi = std::get_if<PlanePrimitive>(&si);
      const auto* pj = std::get_if<PlanePrimitive>(&sj);
      const auto* si_s = std::get_if<SpherePrimitive>(&si);
      const auto* sj_s = std::get_if<SpherePrimitive>(&sj);
      const auto* ki = std::get_if<ConePrimitive>(&si);
      const auto* kj = std::get_if<ConePrimitive>(&sj);
      const auto* ti = std::get_if<TorusSegmentPrimitive>(&si);
      const auto* tj = std::get_if<TorusSegmentPrimitive>(&sj);
      const auto* bi = std::get_if<BoxPrimitive>(&si);
      const auto* bj = std::get_if<BoxPrimitive>(&sj);
      if ((ci != nullptr && cj != nullptr && sameCylinder(*ci, *cj, params.cylinders)) ||
          (pi != nullptr && pj != nullptr && samePlane(*pi, *pj, params)) ||
          (si_s != nullptr && sj_s != nullptr && sameSphere(*si_s, *sj_s, params)) ||
          (ki != nullptr && kj != nullptr && sameCone(*ki, *kj, params)) ||
          (ti != nullptr && tj != nullptr && sameTorus(*ti, *tj, params)) ||
          (bi != nullptr && bj != nullptr && sameBox(*bi, *bj, params))) {
        uf.join(i, j);
      }
    }
  }
  std::vector<std::vector<int>> groups(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) groups[uf.find(i)].push_back(i);

  FusionResult out;
  int next_cyl = 1;
  int next_plane = 1;
  int next_quad = 1;
  int next_sphere = 1;
  int next_box = 1;
  int next_torus = 1;
  std::vector<int> torus_views;  // per fused torus (in order): the view it came from
  int next_cone = 1;
  for (const std::vector<int>& g : groups) {
    if (g.empty()) continue;
    FusedPrimitive fused;
    int best = g.front();
    for (int i : g) {
      fused.members.emplace_back(refs[i].view, refs[i].index);
      fused.points.insert(fused.points.end(), refs[i].support->begin(), refs[i].support->end());
      if (refs[i].primitive->point_count > refs[best].primitive->point_count) best = i;
    }
    fused.primitive = *refs[best].primitive;
    fused.primitive.region = -1;
    const bool merged = g.size() > 1;
    if (const auto* cyl = std::get_if<CylinderPrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "cyl-" + std::to_string(next_cyl++);
      // Refit single members too: a view's primitive refit on its own points with the
      // along-ray model gets the same covariance treatment as a merged one.
      AlongRayCylinderFit fit = fitCylinderAlongRays(fused.points, *cyl, params.fit);
      // Trimmed refits: points the fit does not explain (segmentation leaks at junctions,
      // mixed pixels) are dropped, then the fit is repeated on the rest.
      for (int round = 0; fit.ok && round < params.trim_rounds; ++round) {
        const CylinderPrimitive& c = fit.cylinder;
        std::vector<RayPoint> kept;
        kept.reserve(fused.points.size());
        for (const RayPoint& rp : fused.points) {
          const Eigen::Vector3d ray = rp.p_FP - rp.p_FS;
          const double rho = ray.norm();
          const double res = rho - alongRayHitRange(rp.p_FS, ray / rho, c.axis_point_F,
                                                    c.axis_direction_F, c.radius_m);
          if (std::abs(res) <= params.outlier_gate_sigma * rp.sigma_m) kept.push_back(rp);
        }
        if (kept.size() == fused.points.size() || kept.size() < 6) break;
        fused.points = std::move(kept);
        fit = fitCylinderAlongRays(fused.points, c, params.fit);
      }
      if (fit.ok && fit.cylinder.radius_m > 0) {
        CylinderPrimitive c = fit.cylinder;
        c.radius_quadric_m = cyl->radius_quadric_m;
        fused.primitive.shape = c;
        fused.primitive.point_count = fit.point_count;
        takeFitFigures(fused.primitive, fit.rms_m, fit.sigma_radius_m, fit.sigma_axis_rad,
                       fit.sigma_position_m);
      } else {
        out.notes.push_back(fused.primitive.id + ": along-ray refit failed (" + fit.reason +
                            "); kept the best-supported member");
      }
    } else if (const auto* pl = std::get_if<PlanePrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "pl-" + std::to_string(next_plane++);
      if (merged) {
        PlanePrimitive p = *pl;
        double rms = 0;
        if (refitPlane(fused.points, pl->normal_F, p, rms)) {
          fused.primitive.shape = p;
          fused.primitive.fit_rms_m = rms;
          fused.primitive.point_count = fused.points.size();
        } else {
          out.notes.push_back(fused.primitive.id + ": plane refit failed; kept a member");
        }
      }
    } else if (const auto* sph = std::get_if<SpherePrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "sph-" + std::to_string(next_sphere++);
      if (merged) {
        // One ball seen from several poses: refit on all its points, each along its own ray.
        const SphereFitResult fit = fitSphereAlongRays(fused.points, *sph, params.spheres);
        if (fit.ok) {
          fused.primitive.shape = fit.sphere;
          fused.primitive.fit_rms_m = fit.rms_m;
          fused.primitive.point_count = fused.points.size();
          fused.primitive.sigma_radius_m = fit.sigma_radius_m;
          fused.primitive.sigma_position_m = fit.sigma_position_m;
        } else {
          out.notes.push_back(fused.primitive.id + ": sphere refit on " + std::to_string(g.size()) +
                              " views failed (" + fit.reason + "); kept the best-supported member");
        }
      }
    } else if (const auto* box = std::get_if<BoxPrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "box-" + std::to_string(next_box++);
      if (merged) {
        // One box seen from several poses: the best-supported member's frame, each face at
        // its points (opposite faces from different poses measure the size).
        BoxPrimitive b = *box;
        placeBoxFaces(b, fused.points, params.min_box_face_points);
        fused.primitive.shape = b;
        fused.primitive.point_count = fused.points.size();
      }
    } else if (const auto* tor = std::get_if<TorusSegmentPrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "tor-" + std::to_string(next_torus++);
      torus_views.push_back(refs[best].view);
      if (merged) {
        // One elbow seen from several poses: the best-supported member, its arc grown over the
        // others', refit on all their points along each point's own ray.
        TorusSegmentPrimitive t = *tor;
        for (int i : g) {
          if (i != best) {
            t = coverTorus(t, std::get<TorusSegmentPrimitive>(refs[i].primitive->shape));
          }
        }
        const std::vector<std::string> joins = t.joins;
        fused.primitive.shape = t;
        fused.primitive.point_count = fused.points.size();
        const TorusFitResult fit = fitTorusAlongRays(fused.points, t, params.tori);
        if (fit.ok) {
          TorusSegmentPrimitive refit = fit.torus;
          refit.joins = joins;
          fused.primitive.shape = refit;
          takeFitFigures(fused.primitive, fit.rms_m, fit.sigma_minor_radius_m, fit.sigma_axis_rad,
                         fit.sigma_position_m);
        } else {
          out.notes.push_back(fused.primitive.id + ": elbow refit on " + std::to_string(g.size()) +
                              " views failed (" + fit.reason +
                              "); kept the best-supported member, its arc grown over the others'");
        }
      }
    } else if (const auto* cone = std::get_if<ConePrimitive>(&fused.primitive.shape)) {
      fused.primitive.id = "cone-" + std::to_string(next_cone++);
      if (merged) {
        // One reducer seen from several poses: the best-supported member, its extent grown
        // over the others', refit on all their points along each point's own ray.
        ConePrimitive c = *cone;
        for (int i : g) {
          if (i != best) c = coverCone(c, std::get<ConePrimitive>(refs[i].primitive->shape));
        }
        fused.primitive.shape = c;
        fused.primitive.point_count = fused.points.size();
        const ConeFitResult fit = fitConeAlongRays(fused.points, c, params.cones);
        if (fit.ok) {
          fused.primitive.shape = fit.cone;
          takeFitFigures(fused.primitive, fit.rms_m, fit.sigma_radius_m, fit.sigma_axis_rad,
                         fit.sigma_position_m);
        } else {
          out.notes.push_back(fused.primitive.id + ": reducer refit on " +
                              std::to_string(g.size()) + " views failed (" + fit.reason +
                              "); kept the best-supported member, its extent grown over the "
                              "others'");
        }
      }
    } else {
      fused.primitive.id = "quad-" + std::to_string(next_quad++);
    }
    out.primitives.push_back(std::move(fused));
  }
  // A torus names the cylinders it joins by its view's ids: rename them to the fused ones.
  std::map<std::pair<int, std::string>, std::string> fused_id;
  for (const FusedPrimitive& f : out.primitives) {
    for (const auto& [view, index] : f.members) {
      fused_id[{view, views[view].primitives[index].id}] = f.primitive.id;
    }
  }
  std::size_t torus_index = 0;
  for (FusedPrimitive& f : out.primitives) {
    auto* torus = std::get_if<TorusSegmentPrimitive>(&f.primitive.shape);
    if (torus == nullptr) continue;
    const int view = torus_views[torus_index++];
    for (std::string& id : torus->joins) {
      const auto it = fused_id.find({view, id});
      if (it != fused_id.end()) id = it->second;
    }
  }
  // Each fused cylinder refit on the pixels its model explains in every view (support.h),
  // each pixel left to the cylinder that explains it best.
  if (!images.empty()) {
    std::vector<std::size_t> cylinders;
    for (std::size_t i = 0; i < out.primitives.size(); ++i) {
      if (std::holds_alternative<CylinderPrimitive>(out.primitives[i].primitive.shape))
        cylinders.push_back(i);
    }
    std::vector<CylinderPrimitive> before;
    for (std::size_t i : cylinders)
      before.push_back(std::get<CylinderPrimitive>(out.primitives[i].primitive.shape));
    for (std::size_t m = 0; m < cylinders.size(); ++m) {
      FusedPrimitive& fused = out.primitives[cylinders[m]];
      std::vector<CylinderPrimitive> others;
      for (std::size_t o = 0; o < before.size(); ++o) {
        if (o != m) others.push_back(before[o]);
      }
      const auto min_points =
          static_cast<std::size_t>(params.cross_view_support.min_support_fraction *
                                   static_cast<double>(fused.primitive.point_count));
      MultiViewSupportFit across =
          refineCylinderOnViews(before[m], images, others, min_points, params.cross_view_support);
      if (!across.ok) {
        out.notes.push_back(fused.primitive.id + ": refit on every view's pixels failed (" +
                            across.reason + "); kept the members' refit");
        continue;
      }
      CylinderPrimitive c = across.fit.cylinder;
      c.radius_quadric_m = before[m].radius_quadric_m;
      fused.primitive.shape = c;
      fused.primitive.point_count = across.fit.point_count;
      takeFitFigures(fused.primitive, across.fit.rms_m, across.fit.sigma_radius_m,
                     across.fit.sigma_axis_rad, across.fit.sigma_position_m);
      fused.points = std::move(across.points);
      for (const auto& px : across.pixels) fused.points_per_view.push_back(px.size());
    }
  }
  return out;
}

}  // namespace artisan::modeling
