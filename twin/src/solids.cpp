#include "artisan/twin/solids.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

/// A frame whose z axis is `z` (unit).
Eigen::Matrix3d frameWithZ(const Eigen::Vector3d& z) {
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

std::optional<Solid> planeSolid(const std::string& id, const modeling::PlanePrimitive& plane,
                                const SolidParams& params) {
  if (plane.boundary_F.size() < 3) return std::nullopt;
  const Eigen::Vector3d n = plane.normal_F.normalized();
  // In-plane axes from the principal directions of the outline: a rectangle aligned with the
  // patch's long side bounds it more tightly than an arbitrary one.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : plane.boundary_F) centroid += p;
  centroid /= static_cast<double>(plane.boundary_F.size());
  centroid -= n * (n.dot(centroid) - plane.offset_m);  // onto the plane
  const Eigen::Matrix3d R0 = frameWithZ(n);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : plane.boundary_F) {
    const Eigen::Vector2d uv((p - centroid).dot(R0.col(0)), (p - centroid).dot(R0.col(1)));
    scatter += uv * uv.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  Eigen::Matrix3d R;
  R.col(0) = (R0.col(0) * major.x() + R0.col(1) * major.y()).normalized();
  R.col(2) = n;
  R.col(1) = n.cross(R.col(0));
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double v_min = u_min, v_max = -u_min;
  for (const auto& p : plane.boundary_F) {
    const double u = (p - centroid).dot(R.col(0));
    const double v = (p - centroid).dot(R.col(1));
    u_min = std::min(u_min, u), u_max = std::max(u_max, u);
    v_min = std::min(v_min, v), v_max = std::max(v_max, v);
  }
  const double width = u_max - u_min, height = v_max - v_min;
  if (!(width > 1e-6 && height > 1e-6)) return std::nullopt;
  Solid solid;
  solid.kind = Solid::Kind::kBox;
  solid.id = id;
  const double inflate = params.inflation_m;
  solid.box_size_m = {width + 2 * inflate, height + 2 * inflate,
                      params.plane_thickness_m + 2 * inflate};
  const Eigen::Vector3d centre = centroid + R.col(0) * (0.5 * (u_min + u_max)) +
                                 R.col(1) * (0.5 * (v_min + v_max)) -
                                 n * (0.5 * params.plane_thickness_m);
  solid.X_WG.linear() = R;
  solid.X_WG.translation() = centre;
  return solid;
}

std::optional<Solid> cylinderSolid(const std::string& id, const modeling::CylinderPrimitive& cyl,
                                   const SolidParams& params) {
  const double length = cyl.extent_max_m - cyl.extent_min_m;
  if (!(length > 1e-6 && cyl.radius_m > 0)) return std::nullopt;
  Solid solid;
  solid.kind = Solid::Kind::kCylinder;
  solid.id = id;
  solid.radius_m = cyl.radius_m + params.inflation_m;
  solid.length_m = length + 2 * params.inflation_m;
  const Eigen::Vector3d d = cyl.axis_direction_F.normalized();
  solid.X_WG.linear() = frameWithZ(d);
  solid.X_WG.translation() = cyl.axis_point_F + d * (0.5 * (cyl.extent_min_m + cyl.extent_max_m));
  return solid;
}

}  // namespace

std::vector<Solid> worldSolids(const WorldModel& world, const SolidParams& params) {
  ARTISAN_THROW_UNLESS(params.plane_thickness_m > 0 && std::isfinite(params.plane_thickness_m),
                       "plane_thickness_m must be > 0, got ", params.plane_thickness_m);
  ARTISAN_THROW_UNLESS(params.inflation_m >= 0 && std::isfinite(params.inflation_m),
                       "inflation_m must be >= 0, got ", params.inflation_m);
  std::vector<Solid> solids;
  for (const auto& wp : world.primitives) {
    if (wp.status == Status::kRejected) continue;
    if (wp.status == Status::kCandidate && !params.include_candidates) continue;
    std::optional<Solid> solid;
    if (const auto* plane = std::get_if<modeling::PlanePrimitive>(&wp.primitive.shape)) {
      solid = planeSolid(wp.primitive.id, *plane, params);
    } else if (const auto* cyl = std::get_if<modeling::CylinderPrimitive>(&wp.primitive.shape)) {
      solid = cylinderSolid(wp.primitive.id, *cyl, params);
    }
    if (solid) solids.push_back(*solid);
  }
  return solids;
}

}  // namespace artisan::twin
