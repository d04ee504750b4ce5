#pragma once
/// @file
/// A Bullet physics world of the reconstructed twin: every world-model solid (twin/solids.h, the
/// same boxes and cylinders the collision world and exports use) is a static body, and test
/// bodies can be dropped into it to see where they come to rest. The typical question: "does a
/// part dropped here land on the reconstructed grating, or fall through a gap?"
///
/// Bullet (3.24, single precision in Debian) is hidden behind this header: the public API speaks
/// Artisan's types. Bullet allows a small resting penetration and works in single precision, so
/// rest heights agree with the analytic ones to within a millimetre, not exactly (see the test).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {

struct PhysicsParams {
  SolidParams solids;  ///< which primitives become bodies, plane slab thickness, inflation
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  ///< m/s^2, finite
  double friction = 0.7;                       ///< Coulomb coefficient of every static body, >= 0
  double restitution = 0.0;                    ///< in [0, 1]; 0 lets dropped bodies settle quickly
};

/// A sphere to drop: starts at rest at p_W_start.
struct DropSphere {
  Eigen::Vector3d p_W_start = Eigen::Vector3d::Zero();
  double radius_m = 0.05;  ///< > 0
  double mass_kg = 1.0;    ///< > 0
};

struct DropParams {
  double time_step_s = 1.0 / 240.0;  ///< fixed simulation step, in (0, 0.1]
  double max_time_s = 10.0;          ///< simulated time limit, > 0
  /// A body whose centre falls below this height (z_W, metres) fell through: it is removed.
  double floor_z_m = -10.0;
  /// A body is at rest once its speed stays below rest_speed_mps for rest_duration_s.
  double rest_speed_mps = 1e-3;   ///< > 0
  double rest_duration_s = 0.25;  ///< >= 0
};

/// Where one dropped body ended.
struct DropResult {
  enum class Outcome {
    kAtRest,       ///< came to rest (on some solid, see support_id)
    kFellThrough,  ///< passed below DropParams::floor_z_m
    kStillMoving,  ///< still moving at max_time_s (e.g. rolling)
  };
  Outcome outcome = Outcome::kStillMoving;
  Eigen::Vector3d p_W_final = Eigen::Vector3d::Zero();  ///< centre when the run ended for it
  double time_s = 0.0;  ///< simulated time when it came to rest / fell / the limit was hit
  /// Id of the world primitive it touches at the end ("" if none: in flight or fell through).
  std::string support_id;
};

std::string toString(DropResult::Outcome outcome);

/// Static Bullet bodies for a world model. Move-only. Not thread-safe: one thread at a time.
class PhysicsWorld {
 public:
  PhysicsWorld(PhysicsWorld&&) noexcept;
  PhysicsWorld& operator=(PhysicsWorld&&) noexcept;
  ~PhysicsWorld();

  /// The static solids, in the order of their bodies.
  const std::vector<Solid>& solids() const;

  /// Drops the spheres together (they can hit each other), steps the simulation with a fixed
  /// step until every sphere is at rest, fell through, or max_time_s passes, and removes them
  /// again: the world is unchanged afterwards, so drops can be repeated (and are deterministic).
  /// Throws artisan::Error on bad sphere or drop parameters.
  std::vector<DropResult> dropSpheres(const std::vector<DropSphere>& spheres,
                                      const DropParams& params = {});

 private:
  struct Impl;
  explicit PhysicsWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend PhysicsWorld buildPhysicsWorld(const WorldModel&, const PhysicsParams&);
};

/// One static btBoxShape / btCylinderShapeZ per solid of `world` (worldSolids with
/// params.solids). Throws artisan::Error on bad parameters.
PhysicsWorld buildPhysicsWorld(const WorldModel& world, const PhysicsParams& params = {});

}  // namespace artisan::twin
