#include "artisan/twin/solids.h"

#include <cmath>

#include "artisan/common/error.h"
#include "internal/planar_geometry.h"

namespace artisan::twin {
namespace {

// A unit vector must have norm 1 within this (world files store 6+ significant digits).
constexpr double kUnitTol = 1e-6;

Solid planeSolid(const std::string& id, const modeling::PlanePrimitive& plane,
                 const SolidParams& params) {
  const Eigen::Vector3d& n_W = plane.normal_F;
  ARTISAN_THROW_UNLESS(n_W.allFinite() && std::isfinite(plane.offset_m), "plane ", id,
                       " has a non-finite normal or offset");
  ARTISAN_THROW_UNLESS(std::abs(n_W.norm() - 1.0) < kUnitTol, "plane ", id,
                       " normal is not unit (norm ", n_W.norm(), ")");
  ARTISAN_THROW_UNLESS(plane.boundary_F.size() >= 3, "plane ", id,
                       " needs a boundary of >= 3 points to be bounded, got ",
                       plane.boundary_F.size());
  // In-plane basis (u, v, n), right-handed.
  const Eigen::Matrix3d R_WP = internal::frameWithZ(n_W);
  const Eigen::Vector3d u_W = R_WP.col(0), v_W = R_WP.col(1);
  std::vector<Eigen::Vector2d> points;
  points.reserve(plane.boundary_F.size());
  for (const auto& p_W : plane.boundary_F) {
    ARTISAN_THROW_UNLESS(p_W.allFinite(), "plane ", id, " has a non-finite boundary point");
    points.emplace_back(p_W.dot(u_W), p_W.dot(v_W));
  }
  const auto hull = convexHull2d(std::move(points));
  ARTISAN_THROW_UNLESS(hull.size() >= 3, "plane ", id,
                       " boundary is degenerate (collinear points)");
  const internal::Rectangle2 rect = internal::minimumAreaRectangle(hull);
  const Eigen::Vector3d x_W = rect.axis_u.x() * u_W + rect.axis_u.y() * v_W;
  const double margin_m = params.inflation_m;
  Solid solid;
  solid.kind = Solid::Kind::kBox;
  solid.id = id;
  solid.X_WG.linear() << x_W, n_W.cross(x_W), n_W;
  // Front face at n.x = d + margin, back face at n.x = d - thickness.
  solid.X_WG.translation() = rect.center.x() * u_W + rect.center.y() * v_W +
                             (plane.offset_m + 0.5 * (margin_m - params.plane_thickness_m)) * n_W;
  solid.box_size_m = {rect.size.x() + 2.0 * margin_m, rect.size.y() + 2.0 * margin_m,
                      params.plane_thickness_m + margin_m};
  return solid;
}

Solid cylinderSolid(const modeling::Primitive& primitive, const modeling::CylinderPrimitive& cyl,
                    const SolidParams& params) {
  const std::string& id = primitive.id;
  const Eigen::Vector3d& d_W = cyl.axis_direction_F;
  ARTISAN_THROW_UNLESS(cyl.axis_point_F.allFinite() && d_W.allFinite(), "cylinder ", id,
                       " has a non-finite axis");
  ARTISAN_THROW_UNLESS(std::abs(d_W.norm() - 1.0) < kUnitTol, "cylinder ", id,
                       " axis direction is not unit (norm ", d_W.norm(), ")");
  ARTISAN_THROW_UNLESS(std::isfinite(cyl.radius_m) && cyl.radius_m > 0.0, "cylinder ", id,
                       " radius must be > 0, got ", cyl.radius_m);
  ARTISAN_THROW_UNLESS(std::isfinite(cyl.extent_min_m) && std::isfinite(cyl.extent_max_m) &&
                           cyl.extent_max_m > cyl.extent_min_m,
                       "cylinder ", id, " has an empty extent [", cyl.extent_min_m, ", ",
                       cyl.extent_max_m, "]");
  const double sigma_m = std::isfinite(primitive.sigma_radius_m) ? primitive.sigma_radius_m : 0.0;
  Solid solid;
  solid.kind = Solid::Kind::kCylinder;
  solid.id = id;
  solid.radius_m = cyl.radius_m + params.inflation_m + params.radius_sigma_factor * sigma_m;
  solid.length_m = cyl.extent_max_m - cyl.extent_min_m + 2.0 * params.inflation_m;
  solid.X_WG.linear() = internal::frameWithZ(d_W);
  solid.X_WG.translation() = cyl.axis_point_F + 0.5 * (cyl.extent_min_m + cyl.extent_max_m) * d_W;
  return solid;
}

Solid sphereSolid(const modeling::Primitive& primitive, const modeling::SpherePrimitive& sphere,
                  const SolidParams& params) {
  const std::string& id = primitive.id;
  ARTISAN_THROW_UNLESS(sphere.center_F.allFinite(), "sphere ", id, " has a non-finite centre");
  ARTISAN_THROW_UNLESS(std::isfinite(sphere.radius_m) && sphere.radius_m > 0.0, "sphere ", id,
                       " radius must be > 0, got ", sphere.radius_m);
  const double sigma_m = std::isfinite(primitive.sigma_radius_m) ? primitive.sigma_radius_m : 0.0;
  Solid solid;
  solid.kind = Solid::Kind::kSphere;
  solid.id = id;
  solid.radius_m = sphere.radius_m + params.inflation_m + params.radius_sigma_factor * sigma_m;
  solid.X_WG.translation() = sphere.center_F;
  return solid;
}

Solid boxSolid(const std::string& id, const modeling::BoxPrimitive& box,
               const SolidParams& params) {
  const Eigen::Matrix3d& R = box.X_FB.linear();
  ARTISAN_THROW_UNLESS(box.X_FB.translation().allFinite() && R.allFinite(), "box ", id,
                       " has a non-finite pose");
  ARTISAN_THROW_UNLESS(
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0,
      "box ", id, " orientation is not a rotation");
  ARTISAN_THROW_UNLESS(box.size_m.allFinite() && box.size_m.minCoeff() > 0.0, "box ", id,
                       " size must be > 0, got (", box.size_m.transpose(), ")");
  Solid solid;
  solid.kind = Solid::Kind::kBox;
  solid.id = id;
  solid.X_WG = box.X_FB;
  solid.box_size_m = box.size_m + Eigen::Vector3d::Constant(2.0 * params.inflation_m);
  return solid;
}

Solid torusSolid(const modeling::Primitive& primitive, const modeling::TorusSegmentPrimitive& torus,
                 const SolidParams& params) {
  const std::string& id = primitive.id;
  const Eigen::Matrix3d& R = torus.X_FT.linear();
  ARTISAN_THROW_UNLESS(torus.X_FT.translation().allFinite() && R.allFinite(), "torus segment ", id,
                       " has a non-finite pose");
  ARTISAN_THROW_UNLESS(
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0,
      "torus segment ", id, " orientation is not a rotation");
  ARTISAN_THROW_UNLESS(std::isfinite(torus.minor_radius_m) && torus.minor_radius_m > 0.0 &&
                           std::isfinite(torus.major_radius_m) &&
                           torus.major_radius_m > torus.minor_radius_m,
                       "torus segment ", id, " needs 0 < minor < major radius, got ",
                       torus.minor_radius_m, ", ", torus.major_radius_m);
  ARTISAN_THROW_UNLESS(std::isfinite(torus.sweep_rad) && torus.sweep_rad > 0.0 &&
                           torus.sweep_rad <= 2.0 * M_PI + 1e-9,
                       "torus segment ", id, " sweep must be in (0, 2 pi], got ", torus.sweep_rad);
  const double sigma_m = std::isfinite(primitive.sigma_radius_m) ? primitive.sigma_radius_m : 0.0;
  Solid solid;
  solid.kind = Solid::Kind::kTorus;
  solid.id = id;
  solid.X_WG = torus.X_FT;
  solid.radius_m = torus.minor_radius_m + params.inflation_m + params.radius_sigma_factor * sigma_m;
  solid.major_radius_m = torus.major_radius_m;
  solid.sweep_rad = std::min(torus.sweep_rad, 2.0 * M_PI);
  return solid;
}

Solid coneSolid(const modeling::Primitive& primitive, const modeling::ConePrimitive& cone,
                const SolidParams& params) {
  const std::string& id = primitive.id;
  const Eigen::Vector3d& d_W = cone.axis_direction_F;
  ARTISAN_THROW_UNLESS(cone.axis_point_F.allFinite() && d_W.allFinite(), "cone ", id,
                       " has a non-finite axis");
  ARTISAN_THROW_UNLESS(std::abs(d_W.norm() - 1.0) < kUnitTol, "cone ", id,
                       " axis direction is not unit (norm ", d_W.norm(), ")");
  ARTISAN_THROW_UNLESS(std::isfinite(cone.radius_min_end_m) && cone.radius_min_end_m >= 0.0 &&
                           std::isfinite(cone.radius_max_end_m) && cone.radius_max_end_m >= 0.0 &&
                           cone.radius_min_end_m + cone.radius_max_end_m > 0.0,
                       "cone ", id, " end radii must be >= 0 and not both 0, got ",
                       cone.radius_min_end_m, ", ", cone.radius_max_end_m);
  ARTISAN_THROW_UNLESS(std::isfinite(cone.extent_min_m) && std::isfinite(cone.extent_max_m) &&
                           cone.extent_max_m > cone.extent_min_m,
                       "cone ", id, " has an empty extent [", cone.extent_min_m, ", ",
                       cone.extent_max_m, "]");
  const double sigma_m = std::isfinite(primitive.sigma_radius_m) ? primitive.sigma_radius_m : 0.0;
  const double grow_m = params.inflation_m + params.radius_sigma_factor * sigma_m;
  Solid solid;
  solid.kind = Solid::Kind::kFrustum;
  solid.id = id;
  // Both rims grow by the margin (a frustum grown by a margin everywhere would also move its
  // rims along the axis; the length grows by the margin at each end instead, as a cylinder's).
  solid.radius_m = cone.radius_min_end_m + grow_m;
  solid.radius_top_m = cone.radius_max_end_m + grow_m;
  solid.length_m = cone.extent_max_m - cone.extent_min_m + 2.0 * params.inflation_m;
  solid.X_WG.linear() = internal::frameWithZ(d_W);
  solid.X_WG.translation() =
      cone.axis_point_F + 0.5 * (cone.extent_min_m + cone.extent_max_m) * d_W;
  return solid;
}

}  // namespace

std::vector<Eigen::Vector3d> frustumVertices_G(const Solid& solid, int segments,
                                               bool circumscribed) {
  ARTISAN_THROW_UNLESS(solid.kind == Solid::Kind::kFrustum, "frustumVertices_G: solid ", solid.id,
                       " is not a frustum");
  ARTISAN_THROW_UNLESS(segments >= 3, "frustumVertices_G: segments must be >= 3, got ", segments);
  const double scale = circumscribed ? 1.0 / std::cos(M_PI / segments) : 1.0;
  const double hz = 0.5 * solid.length_m;
  std::vector<Eigen::Vector3d> out;
  out.reserve(2 * static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    const Eigen::Vector2d c(std::cos(a), std::sin(a));
    const Eigen::Vector2d bottom = scale * solid.radius_m * c;
    const Eigen::Vector2d top = scale * solid.radius_top_m * c;
    out.emplace_back(bottom.x(), bottom.y(), -hz);
    out.emplace_back(top.x(), top.y(), hz);
  }
  return out;
}

std::vector<Solid> worldSolids(const WorldModel& world, const SolidParams& params) {
  ARTISAN_THROW_UNLESS(std::isfinite(params.plane_thickness_m) && params.plane_thickness_m > 0,
                       "plane_thickness_m must be > 0, got ", params.plane_thickness_m);
  ARTISAN_THROW_UNLESS(std::isfinite(params.inflation_m) && params.inflation_m >= 0,
                       "inflation_m must be >= 0, got ", params.inflation_m);
  ARTISAN_THROW_UNLESS(std::isfinite(params.radius_sigma_factor) && params.radius_sigma_factor >= 0,
                       "radius_sigma_factor must be >= 0, got ", params.radius_sigma_factor);
  std::vector<Solid> solids;
  for (const auto& wp : world.primitives) {
    const bool wanted = (wp.status == Status::kAccepted && params.include_accepted) ||
                        (wp.status == Status::kCandidate && params.include_candidates) ||
                        (wp.status == Status::kRejected && params.include_rejected);
    if (!wanted) continue;
    if (const auto* plane = std::get_if<modeling::PlanePrimitive>(&wp.primitive.shape)) {
      solids.push_back(planeSolid(wp.primitive.id, *plane, params));
    } else if (const auto* cyl = std::get_if<modeling::CylinderPrimitive>(&wp.primitive.shape)) {
      solids.push_back(cylinderSolid(wp.primitive, *cyl, params));
    } else if (const auto* sphere = std::get_if<modeling::SpherePrimitive>(&wp.primitive.shape)) {
      solids.push_back(sphereSolid(wp.primitive, *sphere, params));
    } else if (const auto* box = std::get_if<modeling::BoxPrimitive>(&wp.primitive.shape)) {
      solids.push_back(boxSolid(wp.primitive.id, *box, params));
    } else if (const auto* torus =
                   std::get_if<modeling::TorusSegmentPrimitive>(&wp.primitive.shape)) {
      solids.push_back(torusSolid(wp.primitive, *torus, params));
    } else if (const auto* cone = std::get_if<modeling::ConePrimitive>(&wp.primitive.shape)) {
      solids.push_back(coneSolid(wp.primitive, *cone, params));
    }
  }
  return solids;
}

}  // namespace artisan::twin
