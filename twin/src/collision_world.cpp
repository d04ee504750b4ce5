#include "artisan/twin/collision_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>

#include "artisan/common/error.h"

namespace artisan::twin {

namespace internal {
namespace {

// A unit vector must have norm 1 within this (world files store 6+ significant digits).
constexpr double kUnitTol = 1e-6;
// Below this a capsule's segment is treated as a point (a sphere), metres.
constexpr double kPointSegment_m = 1e-9;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// A frame whose z axis is the unit vector `z_W`.
Eigen::Matrix3d frameWithZ(const Eigen::Vector3d& z_W) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z_W).toRotationMatrix();
}

// Index + 1 of the obstacle is kept in the FCL object's user data; query objects have none.
void* tagOf(std::size_t index) {
  return reinterpret_cast<void*>(static_cast<std::uintptr_t>(index + 1));
}
std::size_t indexOf(const fcl::CollisionObjectd* object) {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(object->getUserData())) - 1;
}
bool isObstacle(const fcl::CollisionObjectd* object) { return object->getUserData() != nullptr; }

// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

struct Rectangle2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_u = Eigen::Vector2d::UnitX();  // unit; the other axis is its left normal
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     // full sizes along axis_u, its normal
};

// Minimum-area enclosing rectangle of a convex polygon: one side is collinear with a hull edge
// (Freeman and Shapira 1975), so trying every edge direction is exact.
Rectangle2 minimumAreaRectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle2 best;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() == 0.0) continue;
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const auto& p : hull) {
      u0 = std::min(u0, p.dot(u));
      u1 = std::max(u1, p.dot(u));
      v0 = std::min(v0, p.dot(v));
      v1 = std::max(v1, p.dot(v));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area) {
      best_area = area;
      best.axis_u = u;
      best.size = {u1 - u0, v1 - v0};
      best.center = 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v;
    }
  }
  return best;
}

fcl::Transform3d toFcl(const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = R_WO;
  X.translation() = p_WO;
  return X;
}

Eigen::Matrix4d toMatrix(const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = R_WO;
  X.topRightCorner<3, 1>() = p_WO;
  return X;
}

// A query capsule as an FCL object (no user data: not an obstacle).
std::unique_ptr<fcl::CollisionObjectd> capsuleObject(const Capsule& capsule) {
  const Eigen::Vector3d axis_W = capsule.p_B_W - capsule.p_A_W;
  const double length_m = axis_W.norm();
  const Eigen::Vector3d center_W = 0.5 * (capsule.p_A_W + capsule.p_B_W);
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();
  if (length_m < kPointSegment_m) {
    geometry = std::make_shared<fcl::Sphered>(capsule.radius_m);
  } else {
    geometry = std::make_shared<fcl::Capsuled>(capsule.radius_m, length_m);
    R_WC = frameWithZ(axis_W / length_m);
  }
  auto object = std::make_unique<fcl::CollisionObjectd>(geometry, toFcl(R_WC, center_W));
  object->computeAABB();
  return object;
}

void validateCapsule(const Capsule& capsule, std::size_t index) {
  ARTISAN_THROW_UNLESS(finite(capsule.p_A_W) && finite(capsule.p_B_W) &&
                           std::isfinite(capsule.radius_m) && capsule.radius_m >= 0.0,
                       "collision query: capsule ", index, " is not finite or has radius < 0 (",
                       capsule.radius_m, " m)");
}

struct CollideData {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  std::optional<std::size_t> obstacle;
};

bool collideCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* data = static_cast<CollideData*>(cdata);
  data->result.clear();
  fcl::collide(o1, o2, data->request, data->result);
  if (!data->result.isCollision()) return false;
  data->obstacle = indexOf(isObstacle(o1) ? o1 : o2);
  return true;  // stop: one contact is enough
}

struct DistanceData {
  fcl::DistanceRequestd request{true};  // nearest points
  double distance_m = std::numeric_limits<double>::infinity();
  std::optional<std::size_t> obstacle;
  Eigen::Vector3d p_query_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_obstacle_W = Eigen::Vector3d::Zero();
};

bool distanceCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata,
                      double& min_distance) {
  auto* data = static_cast<DistanceData*>(cdata);
  fcl::DistanceResultd result;
  fcl::distance(o1, o2, data->request, result);
  if (result.min_distance < data->distance_m) {
    data->distance_m = result.min_distance;
    const bool first_is_obstacle = isObstacle(o1);
    data->obstacle = indexOf(first_is_obstacle ? o1 : o2);
    // FCL 0.7 reports nearest points in the world frame, in the order (o1, o2).
    data->p_obstacle_W = result.nearest_points[first_is_obstacle ? 0 : 1];
    data->p_query_W = result.nearest_points[first_is_obstacle ? 1 : 0];
  }
  min_distance = std::min(min_distance, data->distance_m);
  return min_distance <= 0.0;
}

}  // namespace
}  // namespace internal

struct CollisionWorld::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<ObstacleInfo> infos;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::size_t skipped_quadrics = 0;

  void add(ObstacleInfo info, std::shared_ptr<fcl::CollisionGeometryd> geometry) {
    const Eigen::Matrix3d R_WO = info.X_WO.topLeftCorner<3, 3>();
    const Eigen::Vector3d p_WO = info.X_WO.topRightCorner<3, 1>();
    auto object =
        std::make_unique<fcl::CollisionObjectd>(std::move(geometry), internal::toFcl(R_WO, p_WO));
    object->setUserData(internal::tagOf(objects.size()));
    object->computeAABB();
    objects.push_back(std::move(object));
    infos.push_back(std::move(info));
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

std::size_t CollisionWorld::size() const { return impl_->objects.size(); }
const std::vector<ObstacleInfo>& CollisionWorld::obstacles() const { return impl_->infos; }
std::size_t CollisionWorld::skippedQuadrics() const { return impl_->skipped_quadrics; }

std::optional<Contact> CollisionWorld::firstContact(std::span<const Capsule> capsules) const {
  if (impl_->objects.empty()) return std::nullopt;
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    internal::validateCapsule(capsules[i], i);
    auto query = internal::capsuleObject(capsules[i]);
    internal::CollideData data;
    impl_->manager.collide(query.get(), &data, internal::collideCallback);
    if (data.obstacle) return Contact{i, impl_->infos[*data.obstacle].id};
  }
  return std::nullopt;
}

DistanceResult CollisionWorld::minimumDistance(std::span<const Capsule> capsules) const {
  DistanceResult best;
  best.distance_m = std::numeric_limits<double>::infinity();
  if (impl_->objects.empty()) return best;
  if (const auto contact = firstContact(capsules)) {
    best.distance_m = 0.0;
    best.in_contact = true;
    best.capsule_index = contact->capsule_index;
    best.obstacle_id = contact->obstacle_id;
    return best;
  }
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    auto query = internal::capsuleObject(capsules[i]);
    internal::DistanceData data;
    impl_->manager.distance(query.get(), &data, internal::distanceCallback);
    if (data.obstacle && data.distance_m < best.distance_m) {
      best.distance_m = std::max(0.0, data.distance_m);
      best.capsule_index = i;
      best.obstacle_id = impl_->infos[*data.obstacle].id;
      best.p_capsule_W = data.p_query_W;
      best.p_obstacle_W = data.p_obstacle_W;
    }
  }
  return best;
}

CollisionWorld buildCollisionWorld(const WorldModel& world, const CollisionWorldParams& params) {
  ARTISAN_THROW_UNLESS(std::isfinite(params.safety_margin_m) && params.safety_margin_m >= 0.0,
                       "collision world: safety_margin_m must be >= 0, got ",
                       params.safety_margin_m);
  ARTISAN_THROW_UNLESS(
      std::isfinite(params.radius_sigma_factor) && params.radius_sigma_factor >= 0.0,
      "collision world: radius_sigma_factor must be >= 0, got ", params.radius_sigma_factor);
  ARTISAN_THROW_UNLESS(std::isfinite(params.plane_thickness_m) && params.plane_thickness_m > 0.0,
                       "collision world: plane_thickness_m must be > 0, got ",
                       params.plane_thickness_m);
  const double margin_m = params.safety_margin_m;

  CollisionWorld result;
  CollisionWorld::Impl& impl = *result.impl_;
  for (const WorldPrimitive& entry : world.primitives) {
    const bool wanted = (entry.status == Status::kAccepted && params.include_accepted) ||
                        (entry.status == Status::kCandidate && params.include_candidates) ||
                        (entry.status == Status::kRejected && params.include_rejected);
    if (!wanted) continue;
    const modeling::Primitive& primitive = entry.primitive;
    const std::string& id = primitive.id;

    if (const auto* cylinder = std::get_if<modeling::CylinderPrimitive>(&primitive.shape)) {
      const Eigen::Vector3d& d_W = cylinder->axis_direction_F;
      ARTISAN_THROW_UNLESS(internal::finite(cylinder->axis_point_F) && internal::finite(d_W),
                           "collision world: cylinder ", id, " has a non-finite axis");
      ARTISAN_THROW_UNLESS(std::abs(d_W.norm() - 1.0) < internal::kUnitTol,
                           "collision world: ", "cylinder ", id,
                           " axis direction is not unit (norm ", d_W.norm(), ")");
      ARTISAN_THROW_UNLESS(std::isfinite(cylinder->radius_m) && cylinder->radius_m > 0.0,
                           "collision world: cylinder ", id, " radius must be > 0, got ",
                           cylinder->radius_m);
      ARTISAN_THROW_UNLESS(std::isfinite(cylinder->extent_min_m) &&
                               std::isfinite(cylinder->extent_max_m) &&
                               cylinder->extent_max_m > cylinder->extent_min_m,
                           "collision world: cylinder ", id, " has an empty extent [",
                           cylinder->extent_min_m, ", ", cylinder->extent_max_m, "]");
      const double sigma_m =
          std::isfinite(primitive.sigma_radius_m) ? primitive.sigma_radius_m : 0.0;
      const double radius_m = cylinder->radius_m + margin_m + params.radius_sigma_factor * sigma_m;
      const double length_m = cylinder->extent_max_m - cylinder->extent_min_m + 2.0 * margin_m;
      const Eigen::Vector3d p_WO =
          cylinder->axis_point_F + 0.5 * (cylinder->extent_min_m + cylinder->extent_max_m) * d_W;
      ObstacleInfo info{id,
                        ObstacleKind::kCylinder,
                        internal::toMatrix(internal::frameWithZ(d_W), p_WO),
                        {radius_m, radius_m, length_m}};
      impl.add(std::move(info), std::make_shared<fcl::Cylinderd>(radius_m, length_m));
    } else if (const auto* plane = std::get_if<modeling::PlanePrimitive>(&primitive.shape)) {
      const Eigen::Vector3d& n_W = plane->normal_F;
      ARTISAN_THROW_UNLESS(internal::finite(n_W) && std::isfinite(plane->offset_m),
                           "collision world: plane ", id, " has a non-finite normal or offset");
      ARTISAN_THROW_UNLESS(std::abs(n_W.norm() - 1.0) < internal::kUnitTol,
                           "collision world: ", "plane ", id, " normal is not unit (norm ",
                           n_W.norm(), ")");
      ARTISAN_THROW_UNLESS(plane->boundary_F.size() >= 3, "collision world: plane ", id,
                           " needs a boundary of >= 3 points to be bounded, got ",
                           plane->boundary_F.size());
      // In-plane basis (u, v, n), right-handed.
      const Eigen::Matrix3d R_WP = internal::frameWithZ(n_W);
      const Eigen::Vector3d u_W = R_WP.col(0), v_W = R_WP.col(1);
      std::vector<Eigen::Vector2d> points;
      points.reserve(plane->boundary_F.size());
      for (const auto& p_W : plane->boundary_F) {
        ARTISAN_THROW_UNLESS(internal::finite(p_W), "collision world: plane ", id,
                             " has a non-finite boundary point");
        points.emplace_back(p_W.dot(u_W), p_W.dot(v_W));
      }
      const auto hull = internal::convexHull(std::move(points));
      ARTISAN_THROW_UNLESS(hull.size() >= 3, "collision world: plane ", id,
                           " boundary is degenerate (collinear points)");
      const internal::Rectangle2 rect = internal::minimumAreaRectangle(hull);
      const Eigen::Vector3d x_W = rect.axis_u.x() * u_W + rect.axis_u.y() * v_W;
      Eigen::Matrix3d R_WO;
      R_WO << x_W, n_W.cross(x_W), n_W;
      // Front face at n.x = d + margin, back face at n.x = d - thickness.
      const double depth_m = params.plane_thickness_m + margin_m;
      const Eigen::Vector3d p_WO =
          rect.center.x() * u_W + rect.center.y() * v_W +
          (plane->offset_m + 0.5 * (margin_m - params.plane_thickness_m)) * n_W;
      const Eigen::Vector3d size_m(rect.size.x() + 2.0 * margin_m, rect.size.y() + 2.0 * margin_m,
                                   depth_m);
      ObstacleInfo info{id, ObstacleKind::kPlaneBox, internal::toMatrix(R_WO, p_WO), size_m};
      impl.add(std::move(info), std::make_shared<fcl::Boxd>(size_m));
    } else {
      ++impl.skipped_quadrics;
    }
  }
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(impl.objects.size());
  for (const auto& object : impl.objects) raw.push_back(object.get());
  impl.manager.registerObjects(raw);
  impl.manager.setup();
  return result;
}

namespace {
// Closest points between segments p1 + s d1 and p2 + t d2, s, t in [0, 1] (Ericson,
// Real-Time Collision Detection, 5.1.9). Returns the distance between them.
double segmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                       const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;  // squared length below which a segment is a point, m^2
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}
}  // namespace

double capsuleDistance(const Capsule& a, const Capsule& b) {
  return segmentDistance(a.p_A_W, a.p_B_W, b.p_A_W, b.p_B_W) - a.radius_m - b.radius_m;
}

}  // namespace artisan::twin
