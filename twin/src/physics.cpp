#include "artisan/twin/physics.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>

#include "artisan/common/error.h"
#include "artisan/twin/export.h"

namespace artisan::twin {
namespace internal {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}
Eigen::Vector3d fromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform toBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 basis(static_cast<btScalar>(R(0, 0)), static_cast<btScalar>(R(0, 1)),
                    static_cast<btScalar>(R(0, 2)), static_cast<btScalar>(R(1, 0)),
                    static_cast<btScalar>(R(1, 1)), static_cast<btScalar>(R(1, 2)),
                    static_cast<btScalar>(R(2, 0)), static_cast<btScalar>(R(2, 1)),
                    static_cast<btScalar>(R(2, 2)));
  return btTransform(basis, toBt(Eigen::Vector3d(X.translation())));
}

}  // namespace
}  // namespace internal

/// Bullet objects, owned in construction order and destroyed in reverse.
struct PhysicsWorld::Impl {
  std::vector<Solid> solids;
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;  ///< before shapes: outlives them
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  ~Impl() {
    for (auto& body : bodies) world.removeRigidBody(body.get());
  }
};

PhysicsWorld::PhysicsWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PhysicsWorld::PhysicsWorld(PhysicsWorld&&) noexcept = default;
PhysicsWorld& PhysicsWorld::operator=(PhysicsWorld&&) noexcept = default;
PhysicsWorld::~PhysicsWorld() = default;

const std::vector<Solid>& PhysicsWorld::solids() const { return impl_->solids; }

std::string toString(DropResult::Outcome outcome) {
  switch (outcome) {
    case DropResult::Outcome::kAtRest:
      return "at_rest";
    case DropResult::Outcome::kFellThrough:
      return "fell_through";
    case DropResult::Outcome::kStillMoving:
      return "still_moving";
  }
  return "unknown";
}

PhysicsWorld buildPhysicsWorld(const WorldModel& world, const PhysicsParams& params) {
  ARTISAN_THROW_UNLESS(params.gravity_W.allFinite(), "buildPhysicsWorld: non-finite gravity [",
                       params.gravity_W.transpose(), "]");
  ARTISAN_THROW_UNLESS(params.friction >= 0 && std::isfinite(params.friction),
                       "buildPhysicsWorld: friction must be >= 0, got ", params.friction);
  ARTISAN_THROW_UNLESS(params.restitution >= 0 && params.restitution <= 1,
                       "buildPhysicsWorld: restitution must be in [0, 1], got ",
                       params.restitution);
  auto impl = std::make_unique<PhysicsWorld::Impl>();
  impl->world.setGravity(internal::toBt(params.gravity_W));
  impl->solids = worldSolids(world, params.solids);
  for (std::size_t i = 0; i < impl->solids.size(); ++i) {
    const Solid& solid = impl->solids[i];
    std::unique_ptr<btCollisionShape> shape;
    if (solid.kind == Solid::Kind::kBox) {
      // btBoxShape keeps its margin inside the half extents: the outer surface is exact.
      shape = std::make_unique<btBoxShape>(internal::toBt(Eigen::Vector3d(0.5 * solid.box_size_m)));
    } else if (solid.kind == Solid::Kind::kSphere) {
      shape = std::make_unique<btSphereShape>(static_cast<btScalar>(solid.radius_m));
    } else if (solid.kind == Solid::Kind::kTorus) {
      // A static triangle mesh of the elbow in its own frame (the body is never moved).
      Solid local = solid;
      local.X_WG = Eigen::Isometry3d::Identity();
      const TriangleSoup soup = tessellate({local}, 32);
      auto mesh = std::make_unique<btTriangleMesh>();
      for (const Eigen::Vector3i& t : soup.triangles) {
        mesh->addTriangle(internal::toBt(soup.vertices_W[t.x()]),
                          internal::toBt(soup.vertices_W[t.y()]),
                          internal::toBt(soup.vertices_W[t.z()]));
      }
      shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
      impl->meshes.push_back(std::move(mesh));
    } else if (solid.kind == Solid::Kind::kFrustum) {
      // Bullet has no frustum (btConeShape is a full cone): the convex hull of 32-gon rims
      // circumscribing it, the collision world's polytope. A hull's margin lies outside its
      // points: set to 0 so the surface is the polytope's.
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3d& v : frustumVertices_G(solid, 32, true)) {
        hull->addPoint(internal::toBt(v), false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(0);
      shape = std::move(hull);
    } else {
      shape = std::make_unique<btCylinderShapeZ>(
          internal::toBt(Eigen::Vector3d(solid.radius_m, solid.radius_m, 0.5 * solid.length_m)));
    }
    auto motion = std::make_unique<btDefaultMotionState>(internal::toBt(solid.X_WG));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, motion.get(), shape.get());
    info.m_friction = static_cast<btScalar>(params.friction);
    info.m_restitution = static_cast<btScalar>(params.restitution);
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(static_cast<int>(i));  // which solid, for DropResult::support_id
    impl->world.addRigidBody(body.get());
    impl->shapes.push_back(std::move(shape));
    impl->motion_states.push_back(std::move(motion));
    impl->bodies.push_back(std::move(body));
  }
  return PhysicsWorld(std::move(impl));
}

std::vector<DropResult> PhysicsWorld::dropSpheres(const std::vector<DropSphere>& spheres,
                                                  const DropParams& params) {
  ARTISAN_THROW_UNLESS(params.time_step_s > 0 && params.time_step_s <= 0.1,
                       "dropSpheres: time_step_s must be in (0, 0.1], got ", params.time_step_s);
  ARTISAN_THROW_UNLESS(params.max_time_s > 0 && std::isfinite(params.max_time_s),
                       "dropSpheres: max_time_s must be > 0, got ", params.max_time_s);
  ARTISAN_THROW_UNLESS(std::isfinite(params.floor_z_m), "dropSpheres: non-finite floor_z_m ",
                       params.floor_z_m);
  ARTISAN_THROW_UNLESS(params.rest_speed_mps > 0, "dropSpheres: rest_speed_mps must be > 0, got ",
                       params.rest_speed_mps);
  ARTISAN_THROW_UNLESS(params.rest_duration_s >= 0,
                       "dropSpheres: rest_duration_s must be >= 0, got ", params.rest_duration_s);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const DropSphere& s = spheres[i];
    ARTISAN_THROW_UNLESS(s.p_W_start.allFinite(), "dropSpheres: sphere ", i, ": non-finite start [",
                         s.p_W_start.transpose(), "]");
    ARTISAN_THROW_UNLESS(s.radius_m > 0 && std::isfinite(s.radius_m), "dropSpheres: sphere ", i,
                         ": radius_m must be > 0, got ", s.radius_m);
    ARTISAN_THROW_UNLESS(s.mass_kg > 0 && std::isfinite(s.mass_kg), "dropSpheres: sphere ", i,
                         ": mass_kg must be > 0, got ", s.mass_kg);
  }

  btDiscreteDynamicsWorld& world = impl_->world;
  struct Dropped {
    std::unique_ptr<btSphereShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    bool done = false;
    bool in_world = true;
    double slow_since_s = -1.0;  ///< time its speed went below rest_speed_mps, or -1
  };
  std::vector<Dropped> dropped(spheres.size());
  std::vector<DropResult> results(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const DropSphere& s = spheres[i];
    Dropped& d = dropped[i];
    d.shape = std::make_unique<btSphereShape>(static_cast<btScalar>(s.radius_m));
    btVector3 inertia(0, 0, 0);
    d.shape->calculateLocalInertia(static_cast<btScalar>(s.mass_kg), inertia);
    btTransform start;
    start.setIdentity();
    start.setOrigin(internal::toBt(s.p_W_start));
    d.motion = std::make_unique<btDefaultMotionState>(start);
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(s.mass_kg), d.motion.get(),
                                                  d.shape.get(), inertia);
    info.m_friction = 0.7f;
    info.m_restitution = 0.0f;
    // Rolling friction so a sphere on a level face stops instead of drifting forever.
    info.m_rollingFriction = 0.01f;
    d.body = std::make_unique<btRigidBody>(info);
    d.body->setUserIndex(-1 - static_cast<int>(i));  // negative: a dropped body, not a solid
    d.body->setActivationState(DISABLE_DEACTIVATION);
    // Continuous collision detection: fast spheres must not tunnel through thin plane slabs.
    d.body->setCcdMotionThreshold(static_cast<btScalar>(0.25 * s.radius_m));
    d.body->setCcdSweptSphereRadius(static_cast<btScalar>(0.9 * s.radius_m));
    world.addRigidBody(d.body.get());
    results[i].p_W_final = s.p_W_start;
  }

  const int max_steps = static_cast<int>(std::ceil(params.max_time_s / params.time_step_s));
  std::size_t remaining = spheres.size();
  for (int step = 1; step <= max_steps && remaining > 0; ++step) {
    world.stepSimulation(static_cast<btScalar>(params.time_step_s), 0);
    const double t_s = step * params.time_step_s;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      Dropped& d = dropped[i];
      if (d.done) continue;
      const Eigen::Vector3d p_W = internal::fromBt(d.body->getWorldTransform().getOrigin());
      results[i].p_W_final = p_W;
      results[i].time_s = t_s;
      if (p_W.z() < params.floor_z_m) {
        results[i].outcome = DropResult::Outcome::kFellThrough;
        world.removeRigidBody(d.body.get());
        d.in_world = false;
        d.done = true;
        --remaining;
        continue;
      }
      const double speed = internal::fromBt(d.body->getLinearVelocity()).norm();
      if (speed < params.rest_speed_mps) {
        if (d.slow_since_s < 0) d.slow_since_s = t_s;
        if (t_s - d.slow_since_s >= params.rest_duration_s) {
          results[i].outcome = DropResult::Outcome::kAtRest;
          d.done = true;
          --remaining;
        }
      } else {
        d.slow_since_s = -1.0;
      }
    }
  }

  // What each body touches now: the static solid in a manifold with a contact point.
  const int manifolds = world.getDispatcher()->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = world.getDispatcher()->getManifoldByIndexInternal(m);
    if (manifold->getNumContacts() == 0) continue;
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      touching = touching || manifold->getContactPoint(c).getDistance() <= btScalar(1e-3);
    }
    if (!touching) continue;
    const int a = manifold->getBody0()->getUserIndex();
    const int b = manifold->getBody1()->getUserIndex();
    const int sphere = a < 0 ? -1 - a : (b < 0 ? -1 - b : -1);
    const int solid = a >= 0 ? a : (b >= 0 ? b : -1);
    if (sphere >= 0 && solid >= 0 && dropped[sphere].in_world &&
        results[sphere].support_id.empty()) {
      results[sphere].support_id = impl_->solids[solid].id;
    }
  }
  for (Dropped& d : dropped) {
    if (d.in_world) world.removeRigidBody(d.body.get());
  }
  return results;
}

}  // namespace artisan::twin
