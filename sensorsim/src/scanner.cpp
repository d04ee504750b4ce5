#include "artisan/sensorsim/scanner.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"
#include "artisan/common/thread_sanitizer.h"

namespace artisan::sensorsim {

// ---------------------------------------------------------------------------------------------
// Params

ScannerParams ScannerParams::ideal() const {
  ScannerParams p = *this;
  p.noise.range_noise = false;
  p.noise.mixed_pixels = false;
  p.noise.dropouts = false;
  p.noise.quantisation = false;
  return p;
}

void ScannerParams::validate() const {
  constexpr double kPi = 3.14159265358979323846;
  ARTISAN_THROW_UNLESS(width >= 1 && height >= 1 && width <= 1 << 15 && height <= 1 << 15,
                       "scanner: width and height must be in 1..32768, got ", width, "x", height);
  ARTISAN_THROW_UNLESS(fov_azimuth_rad > 0 && fov_azimuth_rad < 2 * kPi,
                       "scanner: fov_azimuth_rad must be in (0, 2 pi), got ", fov_azimuth_rad);
  ARTISAN_THROW_UNLESS(fov_elevation_rad > 0 && fov_elevation_rad < kPi,
                       "scanner: fov_elevation_rad must be in (0, pi), got ", fov_elevation_rad);
  ARTISAN_THROW_UNLESS(min_range_m >= 0 && max_range_m > min_range_m && std::isfinite(max_range_m),
                       "scanner: need 0 <= min_range_m < max_range_m < inf, got ", min_range_m,
                       " and ", max_range_m);
  ARTISAN_THROW_UNLESS(frame_rate_hz > 0, "scanner: frame_rate_hz must be > 0, got ",
                       frame_rate_hz);
  ARTISAN_THROW_UNLESS(num_threads >= 0, "scanner: num_threads must be >= 0, got ", num_threads);
  const ScannerNoiseParams& n = noise;
  ARTISAN_THROW_UNLESS(n.reference_range_m > 0, "scanner: reference_range_m must be > 0, got ",
                       n.reference_range_m);
  ARTISAN_THROW_UNLESS(n.range_sigma_m >= 0 && std::isfinite(n.range_sigma_m),
                       "scanner: range_sigma_m must be >= 0, got ", n.range_sigma_m);
  ARTISAN_THROW_UNLESS(n.range_sigma_per_m >= 0, "scanner: range_sigma_per_m must be >= 0, got ",
                       n.range_sigma_per_m);
  ARTISAN_THROW_UNLESS(n.range_sigma_signal_exponent >= 0,
                       "scanner: range_sigma_signal_exponent must be >= 0, got ",
                       n.range_sigma_signal_exponent);
  ARTISAN_THROW_UNLESS(n.reference_signal > 0 && n.reference_signal <= 1,
                       "scanner: reference_signal must be in (0, 1], got ", n.reference_signal);
  ARTISAN_THROW_UNLESS(n.beam_divergence_rad > 0 && n.beam_divergence_rad < 0.1,
                       "scanner: beam_divergence_rad must be in (0, 0.1), got ",
                       n.beam_divergence_rad);
  ARTISAN_THROW_UNLESS(n.mixed_pixel_min_separation_m > 0,
                       "scanner: mixed_pixel_min_separation_m must be > 0, got ",
                       n.mixed_pixel_min_separation_m);
  ARTISAN_THROW_UNLESS(n.dropout_signal_50 > 0 && n.dropout_steepness > 0,
                       "scanner: dropout_signal_50 and dropout_steepness must be > 0, got ",
                       n.dropout_signal_50, " and ", n.dropout_steepness);
  ARTISAN_THROW_UNLESS(n.max_incidence_rad > 0 && n.max_incidence_rad <= kPi / 2,
                       "scanner: max_incidence_rad must be in (0, pi/2], got ",
                       n.max_incidence_rad);
  ARTISAN_THROW_UNLESS(n.range_quantum_m > 0, "scanner: range_quantum_m must be > 0, got ",
                       n.range_quantum_m);
  ARTISAN_THROW_UNLESS(n.reflectance_levels >= 2, "scanner: reflectance_levels must be >= 2, got ",
                       n.reflectance_levels);
}

namespace {

Eigen::Vector3d directionFromAngles(double azimuth_rad, double elevation_rad) {
  const double ce = std::cos(elevation_rad);
  return {ce * std::cos(azimuth_rad), ce * std::sin(azimuth_rad), std::sin(elevation_rad)};
}

double azimuthOf(const ScannerParams& p, double col) {
  return 0.5 * p.fov_azimuth_rad - col * p.fov_azimuth_rad / p.width;
}
double elevationOf(const ScannerParams& p, double row) {
  return 0.5 * p.fov_elevation_rad - row * p.fov_elevation_rad / p.height;
}

}  // namespace

Eigen::Vector3d pixelDirection_S(const ScannerParams& params, double row, double col) {
  return directionFromAngles(azimuthOf(params, col), elevationOf(params, row));
}

Eigen::Vector3d pixelDirection_S(const ScannerParams& params, int row, int col) {
  return pixelDirection_S(params, row + 0.5, col + 0.5);
}

// ---------------------------------------------------------------------------------------------
// Embree glue

namespace {

/// What an Embree geometry refers to. For meshes, the world-frame vertices in double precision
/// (the exact hit is recomputed on the triangle Embree reports).
struct ObjectData {
  const scenes::Object* object = nullptr;
  int index = -1;
  Eigen::Isometry3d X_OW = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d bounds_W;
  /// The shape's bounds in O, padded: a slab test against this oriented box rejects most rays
  /// that pass through the (looser) world-aligned box before the exact intersection runs.
  Eigen::AlignedBox3d bounds_O;
  bool is_mesh = false;
  std::vector<Eigen::Vector3d> vertices_W;
  const std::vector<Eigen::Vector3i>* triangles = nullptr;
};

/// Rays traced together: one packet of coherent neighbouring pixels (Embree's packet
/// traversal amortises the BVH walk over them), or a single ray.
constexpr unsigned kPacketSize = 8;

/// Per-ray state for the user-geometry callbacks: the exact double-precision ray and the
/// nearest analytic hit found so far. A callback finds its ray's state through the ray's `id`,
/// which is the index in RayContext::lane, so it does not depend on how Embree packs lanes.
struct LaneState {
  const scenes::Ray* ray_W = nullptr;
  double t_min = 0.0;
  double best_t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_normal_W = Eigen::Vector3d::UnitZ();
  int best_object = -1;
};

struct RayContext {
  RTCIntersectContext context;  // first member: Embree hands back a pointer to it
  std::array<LaneState, kPacketSize> lane;
};

void boundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* data = static_cast<const ObjectData*>(args->geometryUserPtr);
  // Runs on Embree's build threads: the object was written before rtcCommitScene.
  tsanAcquire(data);
  // Pad so that the float box contains the double box despite rounding, and so that flat
  // shapes (plane patches) have a non-degenerate box.
  const double pad = 1e-4 + 1e-6 * data->bounds_W.sizes().maxCoeff();
  const Eigen::Vector3d lo = data->bounds_W.min().array() - pad;
  const Eigen::Vector3d hi = data->bounds_W.max().array() + pad;
  args->bounds_o->lower_x = static_cast<float>(lo.x());
  args->bounds_o->lower_y = static_cast<float>(lo.y());
  args->bounds_o->lower_z = static_cast<float>(lo.z());
  args->bounds_o->upper_x = static_cast<float>(hi.x());
  args->bounds_o->upper_y = static_cast<float>(hi.y());
  args->bounds_o->upper_z = static_cast<float>(hi.z());
  tsanRelease(data);
}

/// Slab test: does the ray meet `box` for some t in [t_min, t_max]? (Conservative: the box is
/// padded at construction.)
bool rayMeetsBox(const scenes::Ray& ray, const Eigen::AlignedBox3d& box, double t_min,
                 double t_max) {
  for (int k = 0; k < 3; ++k) {
    const double o = ray.origin[k], d = ray.direction[k];
    if (d == 0.0) {
      if (o < box.min()[k] || o > box.max()[k]) return false;
      continue;
    }
    const double inv = 1.0 / d;
    double t0 = (box.min()[k] - o) * inv, t1 = (box.max()[k] - o) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

void intersectCallback(const RTCIntersectFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<RayContext*>(args->context);
  const auto* data = static_cast<const ObjectData*>(args->geometryUserPtr);
  const unsigned n = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned k = 0; k < n; ++k) {
    if (!args->valid[k]) continue;
    const unsigned id = RTCRayN_id(rays, n, k);
    ARTISAN_DEMAND(id < kPacketSize);
    LaneState& lane = ctx->lane[id];
    // Embree's tfar is the float nearest hit so far (possibly a triangle); allow for rounding.
    float& tfar_f = RTCRayN_tfar(rays, n, k);
    const double tfar = static_cast<double>(tfar_f);
    const double t_max = std::min(lane.best_t, tfar + 1e-6 * (1.0 + tfar));
    const scenes::Ray ray_O{data->X_OW * lane.ray_W->origin,
                            data->X_OW.linear() * lane.ray_W->direction};
    if (!rayMeetsBox(ray_O, data->bounds_O, lane.t_min, t_max)) continue;
    const std::optional<scenes::ShapeHit> hit =
        scenes::intersectShape(data->object->shape, ray_O, lane.t_min, t_max);
    if (!hit || hit->t >= lane.best_t) continue;
    lane.best_t = hit->t;
    lane.best_object = data->index;
    lane.best_normal_W = data->X_OW.linear().transpose() * hit->normal;
    tfar_f = static_cast<float>(hit->t);
    RTCHitN_Ng_x(hits, n, k) = static_cast<float>(lane.best_normal_W.x());
    RTCHitN_Ng_y(hits, n, k) = static_cast<float>(lane.best_normal_W.y());
    RTCHitN_Ng_z(hits, n, k) = static_cast<float>(lane.best_normal_W.z());
    RTCHitN_u(hits, n, k) = 0.0f;
    RTCHitN_v(hits, n, k) = 0.0f;
    RTCHitN_primID(hits, n, k) = args->primID;
    RTCHitN_geomID(hits, n, k) = args->geomID;
    RTCHitN_instID(hits, n, k, 0) = args->context->instID[0];
  }
}

void occludedCallback(const RTCOccludedFunctionNArguments* args) {
  const auto* data = static_cast<const ObjectData*>(args->geometryUserPtr);
  const unsigned n = args->N;
  for (unsigned k = 0; k < n; ++k) {
    if (!args->valid[k]) continue;
    float& tfar = RTCRayN_tfar(args->ray, n, k);
    const Eigen::Vector3d origin_W(RTCRayN_org_x(args->ray, n, k), RTCRayN_org_y(args->ray, n, k),
                                   RTCRayN_org_z(args->ray, n, k));
    const Eigen::Vector3d direction_W =
        Eigen::Vector3d(RTCRayN_dir_x(args->ray, n, k), RTCRayN_dir_y(args->ray, n, k),
                        RTCRayN_dir_z(args->ray, n, k))
            .normalized();
    const scenes::Ray ray_O{data->X_OW * origin_W, data->X_OW.linear() * direction_W};
    if (scenes::intersectShape(data->object->shape, ray_O, RTCRayN_tnear(args->ray, n, k), tfar)) {
      tfar = -std::numeric_limits<float>::infinity();
    }
  }
}

/// Exact (double) ray-triangle intersection (Moller-Trumbore), for refining Embree's float hit.
std::optional<double> intersectTriangle(const scenes::Ray& ray, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = ray.direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return std::nullopt;
  const Eigen::Vector3d s = ray.origin - a;
  const Eigen::Vector3d q = s.cross(e1);
  const double t = e2.dot(q) / det;
  if (!std::isfinite(t)) return std::nullopt;
  return t;
}

void throwOnDeviceError(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  ARTISAN_THROW_UNLESS(error == RTC_ERROR_NONE, "sensorsim: Embree error ", static_cast<int>(error),
                       " in ", what);
}

// ---------------------------------------------------------------------------------------------
// Counter-based random numbers: each pixel's stream is keyed by (seed, frame, pixel).

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class PixelRandom {
 public:
  PixelRandom() = default;
  PixelRandom(std::uint64_t seed, int frame_index, std::size_t pixel)
      : state_(splitmix64(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(frame_index)) ^
                          static_cast<std::uint64_t>(pixel))) {}
  /// Uniform in (0, 1), never 0 or 1.
  double uniform() {
    state_ = splitmix64(state_);
    return (static_cast<double>(state_ >> 11) + 0.5) * 0x1.0p-53;
  }
  /// Standard normal (Box-Muller; one value per call, deterministic call order).
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_ = 0;
};

/// One traced beam (centre ray or sub-beam).
struct BeamSample {
  bool hit = false;       ///< a surface within [0, max_range]
  bool too_near = false;  ///< the first hit is nearer than min_range
  double range_m = 0.0;
  int object = -1;
  int surface = 0;  ///< scenes::surfaceIndex of the hit on its object
  double cos_incidence = 0.0;
  double signal = 0.0;  ///< albedo * cos(incidence) * (reference_range / range)^2
  [[nodiscard]] bool returns() const { return hit && !too_near; }
};

}  // namespace

struct Scanner::Impl {
  scenes::Scene scene;
  ScannerParams params;
  RTCDevice device = nullptr;
  RTCScene rtc_scene = nullptr;
  std::vector<ObjectData> objects;
  std::vector<Eigen::Vector3d> directions_S;  ///< pixel-centre rays, row-major

  ~Impl() {
    if (rtc_scene != nullptr) rtcReleaseScene(rtc_scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  void build() {
    device = rtcNewDevice(nullptr);
    ARTISAN_THROW_UNLESS(device != nullptr, "sensorsim: cannot create the Embree device");
    rtc_scene = rtcNewScene(device);
    rtcSetSceneFlags(rtc_scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rtc_scene, RTC_BUILD_QUALITY_HIGH);
    objects.resize(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const scenes::Object& object = scene.objects[i];
      ObjectData& data = objects[i];
      data.object = &object;
      data.index = static_cast<int>(i);
      data.X_OW = object.X_WO.inverse();
      RTCGeometry geometry = nullptr;
      if (const auto* mesh = std::get_if<scenes::TriangleMesh>(&object.shape)) {
        data.is_mesh = true;
        data.triangles = &mesh->triangles;
        geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh->vertices_O.size()));
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh->triangles.size()));
        ARTISAN_THROW_UNLESS(vertices != nullptr && indices != nullptr,
                             "sensorsim: Embree cannot allocate mesh buffers for '", object.name,
                             "'");
        data.vertices_W.reserve(mesh->vertices_O.size());
        for (std::size_t v = 0; v < mesh->vertices_O.size(); ++v) {
          const Eigen::Vector3d p_W = object.X_WO * mesh->vertices_O[v];
          data.vertices_W.push_back(p_W);
          for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(p_W[k]);
        }
        const int n_vertices = static_cast<int>(mesh->vertices_O.size());
        for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
          for (int k = 0; k < 3; ++k) {
            const int vi = mesh->triangles[t][k];
            ARTISAN_THROW_UNLESS(vi >= 0 && vi < n_vertices, "sensorsim: mesh '", object.name,
                                 "' triangle ", t, " has vertex index ", vi, " out of 0..",
                                 n_vertices - 1);
            indices[3 * t + k] = static_cast<unsigned>(vi);
          }
        }
      } else {
        data.bounds_W = scenes::worldBounds(object);
        data.bounds_O = scenes::localBounds(object.shape);
        const double pad = 1e-6 + 1e-9 * data.bounds_O.sizes().maxCoeff();
        data.bounds_O.min().array() -= pad;
        data.bounds_O.max().array() += pad;
        geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(geometry, 1);
        rtcSetGeometryUserData(geometry, &data);
        rtcSetGeometryBoundsFunction(geometry, boundsCallback, nullptr);
        rtcSetGeometryIntersectFunction(geometry, intersectCallback);
        rtcSetGeometryOccludedFunction(geometry, occludedCallback);
      }
      rtcCommitGeometry(geometry);
      rtcAttachGeometryByID(rtc_scene, geometry, static_cast<unsigned>(i));
      rtcReleaseGeometry(geometry);
      throwOnDeviceError(device, object.name.c_str());
    }
    // Embree builds the BVH on its own threads and calls boundsCallback there.
    for (const ObjectData& data : objects) tsanRelease(&data);
    rtcCommitScene(rtc_scene);
    for (const ObjectData& data : objects) tsanAcquire(&data);
    throwOnDeviceError(device, "building the scene");

    directions_S.resize(static_cast<std::size_t>(params.width) * params.height);
    for (int row = 0; row < params.height; ++row) {
      for (int col = 0; col < params.width; ++col) {
        directions_S[static_cast<std::size_t>(row) * params.width + col] =
            pixelDirection_S(params, row, col);
      }
    }
  }

  /// The hit of one ray after a query, from Embree's answer for it (geomID, primID, tfar) and
  /// the exact analytic hit its callbacks recorded in `lane`.
  std::optional<scenes::SceneHit> finish(unsigned geom_id, unsigned prim_id, float tfar,
                                         const LaneState& lane, double t_max) const {
    if (geom_id == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    const scenes::Ray& ray_W = *lane.ray_W;
    const ObjectData& data = objects[geom_id];
    scenes::SceneHit hit;
    hit.object_index = data.index;
    if (data.is_mesh) {
      const Eigen::Vector3i& tri = (*data.triangles)[prim_id];
      const Eigen::Vector3d& a = data.vertices_W[tri[0]];
      const Eigen::Vector3d& b = data.vertices_W[tri[1]];
      const Eigen::Vector3d& c = data.vertices_W[tri[2]];
      const std::optional<double> t = intersectTriangle(ray_W, a, b, c);
      hit.t = t ? *t : static_cast<double>(tfar);
      if (hit.t < lane.t_min || hit.t > t_max) return std::nullopt;
      Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
      if (normal.dot(ray_W.direction) > 0) normal = -normal;
      hit.normal_W = normal;
    } else {
      ARTISAN_DEMAND(lane.best_object == data.index);
      hit.t = lane.best_t;
      hit.normal_W = lane.best_normal_W;
    }
    hit.p_W = ray_W.origin + hit.t * ray_W.direction;
    return hit;
  }

  static float embreeTfar(double t_max) {
    return static_cast<float>(t_max) * (1.0f + 1e-6f) + 1e-6f;
  }

  std::optional<scenes::SceneHit> cast(const scenes::Ray& ray_W, double t_min, double t_max) const {
    RayContext ctx;
    rtcInitIntersectContext(&ctx.context);
    ctx.lane[0] = LaneState{&ray_W, t_min, t_max};
    RTCRayHit rayhit;
    rayhit.ray.org_x = static_cast<float>(ray_W.origin.x());
    rayhit.ray.org_y = static_cast<float>(ray_W.origin.y());
    rayhit.ray.org_z = static_cast<float>(ray_W.origin.z());
    rayhit.ray.dir_x = static_cast<float>(ray_W.direction.x());
    rayhit.ray.dir_y = static_cast<float>(ray_W.direction.y());
    rayhit.ray.dir_z = static_cast<float>(ray_W.direction.z());
    rayhit.ray.tnear = static_cast<float>(t_min);
    rayhit.ray.tfar = embreeTfar(t_max);
    rayhit.ray.mask = 0xFFFFFFFFu;
    rayhit.ray.flags = 0;
    rayhit.ray.time = 0.0f;
    rayhit.ray.id = 0;
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtc_scene, &ctx.context, &rayhit);
    return finish(rayhit.hit.geomID, rayhit.hit.primID, rayhit.ray.tfar, ctx.lane[0], t_max);
  }

  /// cast() for up to kPacketSize rays at once (a packet query; same answers ray by ray).
  void castPacket(const scenes::Ray* rays_W, unsigned count, double t_min, double t_max,
                  std::optional<scenes::SceneHit>* out) const {
    ARTISAN_DEMAND(count <= kPacketSize);
    RayContext ctx;
    rtcInitIntersectContext(&ctx.context);
    ctx.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) int valid[kPacketSize];
    RTCRayHit8 rayhit;
    for (unsigned k = 0; k < kPacketSize; ++k) {
      const scenes::Ray& ray_W = rays_W[k < count ? k : 0];
      valid[k] = k < count ? -1 : 0;
      ctx.lane[k] = LaneState{&ray_W, t_min, t_max};
      rayhit.ray.org_x[k] = static_cast<float>(ray_W.origin.x());
      rayhit.ray.org_y[k] = static_cast<float>(ray_W.origin.y());
      rayhit.ray.org_z[k] = static_cast<float>(ray_W.origin.z());
      rayhit.ray.dir_x[k] = static_cast<float>(ray_W.direction.x());
      rayhit.ray.dir_y[k] = static_cast<float>(ray_W.direction.y());
      rayhit.ray.dir_z[k] = static_cast<float>(ray_W.direction.z());
      rayhit.ray.tnear[k] = static_cast<float>(t_min);
      rayhit.ray.tfar[k] = embreeTfar(t_max);
      rayhit.ray.mask[k] = 0xFFFFFFFFu;
      rayhit.ray.flags[k] = 0;
      rayhit.ray.time[k] = 0.0f;
      rayhit.ray.id[k] = k;
      rayhit.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rayhit.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, rtc_scene, &ctx.context, &rayhit);
    for (unsigned k = 0; k < count; ++k) {
      out[k] = finish(rayhit.hit.geomID[k], rayhit.hit.primID[k], rayhit.ray.tfar[k], ctx.lane[k],
                      t_max);
    }
  }

  /// The beam sample of a ray that found `hit` (or nothing).
  BeamSample sample(const std::optional<scenes::SceneHit>& hit,
                    const Eigen::Vector3d& direction_W) const {
    BeamSample sample;
    if (!hit) return sample;
    sample.hit = true;
    sample.range_m = hit->t;
    sample.object = hit->object_index;
    const ObjectData& data = objects[static_cast<std::size_t>(hit->object_index)];
    sample.surface = scenes::surfaceIndex(data.object->shape, data.X_OW * hit->p_W);
    sample.too_near = hit->t < params.min_range_m;
    sample.cos_incidence = std::min(1.0, std::abs(hit->normal_W.dot(direction_W)));
    const double albedo = scene.objects[hit->object_index].material.albedo;
    const double r_ratio = params.noise.reference_range_m / std::max(hit->t, 1e-9);
    sample.signal = albedo * sample.cos_incidence * r_ratio * r_ratio;
    return sample;
  }

  /// Traces `count` (<= kPacketSize) beams from one origin as a packet.
  void tracePacket(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* directions_W,
                   unsigned count, BeamSample* out) const {
    std::array<scenes::Ray, kPacketSize> rays;
    std::array<std::optional<scenes::SceneHit>, kPacketSize> hits;
    for (unsigned k = 0; k < count; ++k) rays[k] = scenes::Ray{origin_W, directions_W[k]};
    castPacket(rays.data(), count, 0.0, params.max_range_m, hits.data());
    for (unsigned k = 0; k < count; ++k) out[k] = sample(hits[k], directions_W[k]);
  }
};

Scanner::Scanner(const scenes::Scene& scene, const ScannerParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.validate();
  impl_->scene = scene;
  impl_->params = params;
  impl_->build();
}

Scanner::~Scanner() = default;
Scanner::Scanner(Scanner&&) noexcept = default;
Scanner& Scanner::operator=(Scanner&&) noexcept = default;

const ScannerParams& Scanner::params() const { return impl_->params; }
const scenes::Scene& Scanner::scene() const { return impl_->scene; }

std::optional<scenes::SceneHit> Scanner::castRay(const scenes::Ray& ray_W, double t_min,
                                                 double t_max) const {
  return impl_->cast(ray_W, t_min, t_max);
}

SimulatedFrame Scanner::scanFrame(const Eigen::Isometry3d& X_WS, std::uint64_t seed,
                                  int frame_index) const {
  const Impl& impl = *impl_;
  const ScannerParams& params = impl.params;
  const ScannerNoiseParams& noise = params.noise;
  const int width = params.width, height = params.height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  const Eigen::Vector3d origin_W = X_WS.translation();
  const Eigen::Matrix3d R_WS = X_WS.rotation();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  SimulatedFrame frame;
  frame.scan = OrganizedScan::empty(width, height);
  frame.scan.X_FS = X_WS;
  frame.scan.source = "sensorsim:" + impl.scene.name + " frame " + std::to_string(frame_index);
  frame.label.assign(n, -1);
  frame.surface_label.assign(n, -1);
  frame.range_m.assign(n, nan);
  frame.flags.assign(n, 0);
  frame.frame_index = frame_index;
  frame.time_s = frame_index / params.frame_rate_hz;

  // The sub-beam pattern for mixed pixels: the centre and a hexagon at 2/3 of the footprint's
  // 1/e^2 radius, weighted by the Gaussian beam profile exp(-2 rho^2 / R^2).
  const double footprint_radius_rad = 0.5 * noise.beam_divergence_rad;
  const double ring_rad = footprint_radius_rad * 2.0 / 3.0;
  const double ring_weight = std::exp(-2.0 * (2.0 / 3.0) * (2.0 / 3.0));
  const double tan_ring = std::tan(ring_rad);
  std::array<double, 6> ring_cos{}, ring_sin{};
  for (int k = 0; k < 6; ++k) {
    ring_cos[static_cast<std::size_t>(k)] = std::cos(k * (3.14159265358979323846 / 3.0));
    ring_sin[static_cast<std::size_t>(k)] = std::sin(k * (3.14159265358979323846 / 3.0));
  }
  const double max_cos_floor = std::cos(noise.max_incidence_rad);

  std::vector<BeamSample> centre(n);
  // Pass 2 reads pass 1's neighbouring rows, and the caller reads the frame: the fork and join
  // edges TBB provides, stated for ThreadSanitizer (a no-op in other builds).
  const TsanForkJoin sync;
  sync.fork();
  tbb::task_arena arena(params.num_threads > 0 ? params.num_threads : tbb::task_arena::automatic);
  arena.execute([&] {
    sync.enter();
    // Pass 1: centre rays.
    sync.fork();
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
      sync.enter();
      for (int row = rows.begin(); row != rows.end(); ++row) {
        for (int col = 0; col < width; col += static_cast<int>(kPacketSize)) {
          const std::size_t i = static_cast<std::size_t>(row) * width + col;
          const unsigned count = static_cast<unsigned>(std::min<int>(kPacketSize, width - col));
          std::array<Eigen::Vector3d, kPacketSize> directions_W;
          for (unsigned k = 0; k < count; ++k) directions_W[k] = R_WS * impl.directions_S[i + k];
          impl.tracePacket(origin_W, directions_W.data(), count, &centre[i]);
        }
      }
      sync.leave();
    });
    sync.join();
    // Pass 2: mixed pixels, dropouts, noise, quantisation.
    sync.fork();
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
      sync.enter();
      for (int row = rows.begin(); row != rows.end(); ++row) {
        for (int col = 0; col < width; ++col) {
          const std::size_t i = static_cast<std::size_t>(row) * width + col;
          const BeamSample& c = centre[i];
          const int centre_object = c.returns() ? c.object : -1;
          bool sub_beams = false;
          if (noise.mixed_pixels) {
            sub_beams = noise.mixed_pixels_everywhere;
            for (int dr = -1; dr <= 1 && !sub_beams; ++dr) {
              for (int dc = -1; dc <= 1 && !sub_beams; ++dc) {
                const int r2 = row + dr, c2 = col + dc;
                if (r2 < 0 || r2 >= height || c2 < 0 || c2 >= width) continue;
                const BeamSample& s = centre[static_cast<std::size_t>(r2) * width + c2];
                sub_beams = (s.returns() ? s.object : -1) != centre_object;
              }
            }
          }
          double range_m = c.range_m;
          double signal = c.signal;
          double cos_incidence = c.cos_incidence;
          int label = c.hit ? c.object : -1;
          int surface = c.surface;
          bool returns = c.returns();
          bool mixed = false;
          if (sub_beams) {
            // The ring of sub-beams on a circular cone of half-angle ring_rad about the centre
            // ray: offsets along the unit azimuth and elevation tangents of the centre ray.
            const Eigen::Vector3d& d_c = impl.directions_S[i];
            const double cos_el = std::max(std::hypot(d_c.x(), d_c.y()), 1e-12);
            const Eigen::Vector3d e_az(-d_c.y() / cos_el, d_c.x() / cos_el, 0.0);
            const Eigen::Vector3d e_el = d_c.cross(e_az);  // unit: e_az is orthogonal to d_c
            BeamSample samples[7];
            double weights[7];
            samples[0] = c;
            weights[0] = 1.0;
            std::array<Eigen::Vector3d, 6> ring_W;
            for (int k = 0; k < 6; ++k) {
              ring_W[static_cast<std::size_t>(k)] =
                  R_WS * (d_c + tan_ring * (ring_cos[k] * e_az + ring_sin[k] * e_el)).normalized();
              weights[k + 1] = ring_weight;
            }
            impl.tracePacket(origin_W, ring_W.data(), 6, &samples[1]);
            double total_weight = 0, energy = 0, energy_range = 0;
            double min_range = std::numeric_limits<double>::infinity(), max_range = -min_range;
            int first_object = -2;
            bool several_objects = false;
            std::array<std::pair<int, double>, 7> energy_storage;
            std::size_t n_energy = 0;
            for (int k = 0; k < 7; ++k) {
              total_weight += weights[k];
              const BeamSample& s = samples[k];
              if (!s.returns()) continue;
              const double e = weights[k] * s.signal;
              energy += e;
              energy_range += e * s.range_m;
              min_range = std::min(min_range, s.range_m);
              max_range = std::max(max_range, s.range_m);
              if (first_object == -2) first_object = s.object;
              several_objects |= s.object != first_object;
              const auto energy_end = energy_storage.begin() + n_energy;
              auto it = std::find_if(energy_storage.begin(), energy_end,
                                     [&](const auto& p) { return p.first == s.object; });
              if (it == energy_end) {
                energy_storage[n_energy++] = {s.object, e};
              } else {
                it->second += e;
              }
            }
            if (energy > 0) {
              returns = true;
              signal = energy / total_weight;
              const auto best = std::max_element(
                  energy_storage.begin(), energy_storage.begin() + n_energy,
                  [](const auto& a, const auto& b) { return a.second < b.second; });
              label = best->first;
              for (int k = 0; k < 7; ++k) {
                if (samples[k].returns() && samples[k].object == label) {
                  cos_incidence = samples[k].cos_incidence;
                  surface = samples[k].surface;
                  break;
                }
              }
              mixed = several_objects && max_range - min_range > noise.mixed_pixel_min_separation_m;
              // A single surface keeps its exact centre range; a footprint straddling surfaces
              // (or only partly on one) returns the energy-weighted mean range.
              range_m = (mixed || !c.returns()) ? energy_range / energy : c.range_m;
            } else {
              returns = false;
            }
          }
          frame.label[i] = label;
          frame.surface_label[i] = label < 0 ? -1 : label * scenes::kMaxSurfacesPerShape + surface;
          std::uint8_t flags = 0;
          if (c.too_near && !returns) flags |= kPixelTooNear;
          if (mixed) flags |= kPixelMixed;
          // Seeded per pixel only where it is used (an ideal frame draws no numbers).
          PixelRandom random = (noise.dropouts || noise.range_noise)
                                   ? PixelRandom(seed, frame_index, i)
                                   : PixelRandom();
          if (returns && noise.dropouts) {
            const double u = random.uniform();
            const double x = signal / noise.dropout_signal_50;
            const double p_drop = 1.0 / (1.0 + (noise.dropout_steepness == 4.0
                                                    ? (x * x) * (x * x)
                                                    : std::pow(x, noise.dropout_steepness)));
            if (cos_incidence < max_cos_floor || u < p_drop) {
              returns = false;
              flags |= kPixelDropout;
            }
          }
          if (returns) {
            if (noise.range_noise) {
              double sigma_m = noise.range_sigma_m + noise.range_sigma_per_m * range_m;
              if (noise.range_sigma_signal_exponent > 0) {
                const double factor = std::pow(noise.reference_signal / std::max(signal, 1e-12),
                                               noise.range_sigma_signal_exponent);
                sigma_m *= std::clamp(factor, 0.25, 4.0);
              }
              range_m += sigma_m * random.normal();
            }
            double reflectance = std::clamp(signal, 0.0, 1.0);
            if (noise.quantisation) {
              range_m = std::round(range_m / noise.range_quantum_m) * noise.range_quantum_m;
              const double levels = noise.reflectance_levels - 1;
              reflectance = std::round(reflectance * levels) / levels;
            }
            flags |= kPixelReturn;
            frame.range_m[i] = range_m;
            const Eigen::Vector3d p_W = origin_W + range_m * (R_WS * impl.directions_S[i]);
            frame.scan.p_FP[i] = p_W.cast<float>();
            frame.scan.intensity[i] = static_cast<float>(reflectance);
          }
          frame.flags[i] = flags;
        }
      }
      sync.leave();
    });
    sync.join();
    sync.leave();
  });
  sync.join();
  return frame;
}

std::vector<SimulatedFrame> Scanner::scanSequence(const Eigen::Isometry3d& X_WS, int n_frames,
                                                  std::uint64_t seed) const {
  ARTISAN_THROW_UNLESS(n_frames >= 0, "scanSequence: n_frames must be >= 0, got ", n_frames);
  std::vector<SimulatedFrame> frames;
  frames.reserve(static_cast<std::size_t>(n_frames));
  for (int k = 0; k < n_frames; ++k) {
    throwIfCancelled("scanning");
    frames.push_back(scanFrame(X_WS, seed, k));
  }
  return frames;
}

}  // namespace artisan::sensorsim
