#include "artisan/twin/collision_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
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
#include "artisan/twin/export.h"
#include "artisan/twin/solids.h"
#include "internal/planar_geometry.h"

namespace artisan::twin {

namespace internal {
namespace {

// Below this a capsule's segment is treated as a point (a sphere), metres.
constexpr double kPointSegment_m = 1e-9;

// Rim polygon sides of a frustum's polytope: circumscribed, it lies at most r (1/cos(pi/n) - 1)
// outside the true surface (0.5% of the radius at 32).
constexpr int kFrustumSegments = 32;

/// A frustum solid as an fcl::Convex in G: the circumscribed rim polygons, their side quads
/// and the two caps, faces counter-clockwise seen from outside.
std::shared_ptr<fcl::Convexd> frustumConvex(const Solid& solid) {
  const int n = kFrustumSegments;
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const Eigen::Vector3d& v : frustumVertices_G(solid, n, true)) vertices->push_back(v);
  auto faces = std::make_shared<std::vector<int>>();
  int num_faces = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1});
    ++num_faces;
  }
  faces->push_back(n);  // bottom cap, seen from -z
  for (int i = n - 1; i >= 0; --i) faces->push_back(2 * i);
  faces->push_back(n);  // top cap, seen from +z
  for (int i = 0; i < n; ++i) faces->push_back(2 * i + 1);
  num_faces += 2;
  return std::make_shared<fcl::Convexd>(vertices, num_faces, faces);
}

// Index + 1 of the obstacle is kept in the FCL object's user data; query objects have none.
void* tagOf(std::size_t index) {
  return reinterpret_cast<void*>(static_cast<std::uintptr_t>(index + 1));
}
std::size_t indexOf(const fcl::CollisionObjectd* object) {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(object->getUserData())) - 1;
}
bool isObstacle(const fcl::CollisionObjectd* object) { return object->getUserData() != nullptr; }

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
  ARTISAN_THROW_UNLESS(capsule.p_A_W.allFinite() && capsule.p_B_W.allFinite() &&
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
  return buildCollisionWorld(world, params, {}, 0.0);
}

CollisionWorld buildCollisionWorld(const WorldModel& world, const CollisionWorldParams& params,
                                   const std::vector<Eigen::Vector3d>& p_W_points,
                                   double point_radius_m) {
  ARTISAN_THROW_UNLESS(p_W_points.empty() || (std::isfinite(point_radius_m) && point_radius_m > 0),
                       "collision world: point_radius_m must be > 0, got ", point_radius_m);
  ARTISAN_THROW_UNLESS(std::isfinite(params.safety_margin_m) && params.safety_margin_m >= 0.0,
                       "collision world: safety_margin_m must be >= 0, got ",
                       params.safety_margin_m);
  ARTISAN_THROW_UNLESS(
      std::isfinite(params.radius_sigma_factor) && params.radius_sigma_factor >= 0.0,
      "collision world: radius_sigma_factor must be >= 0, got ", params.radius_sigma_factor);
  ARTISAN_THROW_UNLESS(std::isfinite(params.plane_thickness_m) && params.plane_thickness_m > 0.0,
                       "collision world: plane_thickness_m must be > 0, got ",
                       params.plane_thickness_m);

  // The obstacles are exactly the solids every export describes (twin/solids.h).
  SolidParams solid_params;
  solid_params.plane_thickness_m = params.plane_thickness_m;
  solid_params.inflation_m = params.safety_margin_m;
  solid_params.radius_sigma_factor = params.radius_sigma_factor;
  solid_params.include_accepted = params.include_accepted;
  solid_params.include_candidates = params.include_candidates;
  solid_params.include_rejected = params.include_rejected;
  CollisionWorld result;
  CollisionWorld::Impl& impl = *result.impl_;
  for (const Solid& solid : worldSolids(world, solid_params)) {
    const Eigen::Matrix4d X_WO = internal::toMatrix(solid.X_WG.linear(), solid.X_WG.translation());
    if (solid.kind == Solid::Kind::kCylinder) {
      ObstacleInfo info{solid.id,
                        ObstacleKind::kCylinder,
                        X_WO,
                        {solid.radius_m, solid.radius_m, solid.length_m}};
      impl.add(std::move(info), std::make_shared<fcl::Cylinderd>(solid.radius_m, solid.length_m));
    } else if (solid.kind == Solid::Kind::kSphere) {
      ObstacleInfo info{solid.id, ObstacleKind::kSphere, X_WO,
                        Eigen::Vector3d::Constant(solid.radius_m)};
      impl.add(std::move(info), std::make_shared<fcl::Sphered>(solid.radius_m));
    } else if (solid.kind == Solid::Kind::kTorus) {
      // FCL has no torus: a BVH (OBBRSS) of its tessellation in its own frame, closed at the
      // ends. The polygon is inscribed in the tube: with 32 segments it lies within 0.5% of
      // the radius inside it (inflate through safety_margin_m where that matters).
      Solid local = solid;
      local.X_WG = Eigen::Isometry3d::Identity();
      const TriangleSoup soup = tessellate({local}, 32);
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      model->beginModel();
      for (const Eigen::Vector3i& t : soup.triangles) {
        model->addTriangle(soup.vertices_W[t.x()], soup.vertices_W[t.y()], soup.vertices_W[t.z()]);
      }
      model->endModel();
      ObstacleInfo info{solid.id,
                        ObstacleKind::kTorus,
                        X_WO,
                        {solid.major_radius_m, solid.radius_m, solid.sweep_rad}};
      impl.add(std::move(info), std::move(model));
    } else if (solid.kind == Solid::Kind::kFrustum) {
      // fcl::Cone models only a full cone (apex included); a frustum is a convex polytope
      // circumscribing it (kFrustumSegments-gon rims), so collisions are never missed.
      ObstacleInfo info{solid.id,
                        ObstacleKind::kFrustum,
                        X_WO,
                        {solid.radius_m, solid.radius_top_m, solid.length_m}};
      impl.add(std::move(info), internal::frustumConvex(solid));
    } else {
      ObstacleInfo info{solid.id, ObstacleKind::kPlaneBox, X_WO, solid.box_size_m};
      impl.add(std::move(info), std::make_shared<fcl::Boxd>(solid.box_size_m));
    }
  }
  for (const WorldPrimitive& entry : world.primitives) {
    const bool wanted = (entry.status == Status::kAccepted && params.include_accepted) ||
                        (entry.status == Status::kCandidate && params.include_candidates) ||
                        (entry.status == Status::kRejected && params.include_rejected);
    if (wanted && std::holds_alternative<modeling::QuadricPrimitive>(entry.primitive.shape)) {
      ++impl.skipped_quadrics;
    }
  }
  const double sphere_radius_m = point_radius_m + params.safety_margin_m;
  for (const Eigen::Vector3d& p_W : p_W_points) {
    ARTISAN_THROW_UNLESS(p_W.allFinite(), "collision world: a scan point is not finite");
    ObstacleInfo info{"scan-point", ObstacleKind::kScanPoint,
                      internal::toMatrix(Eigen::Matrix3d::Identity(), p_W),
                      Eigen::Vector3d::Constant(sphere_radius_m)};
    impl.add(std::move(info), std::make_shared<fcl::Sphered>(sphere_radius_m));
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
