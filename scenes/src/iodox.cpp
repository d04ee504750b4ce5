/// The IODOX-like process cell generator (see iodox.h).
#include "artisan/scenes/iodox.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"
#include "artisan/scenes/scene_file.h"

namespace artisan::scenes {
namespace {

constexpr double kInch_m = 0.0254;
constexpr double kPi = std::numbers::pi;
/// Axis sampling step for clearance checks: a sample's distance is within step / 2 of every
/// axis point it stands for, so requiring `radius + clearance + step / 2` is conservative.
constexpr double kSampleStep_m = 0.01;

/// A wide-flange I-section (AISC W shapes, dimensions in inches converted to metres).
struct ISection {
  double depth_m, flange_width_m, flange_thickness_m, web_thickness_m;
};
const ISection kColumnW8x31{8.0 * kInch_m, 7.995 * kInch_m, 0.435 * kInch_m, 0.285 * kInch_m};
const ISection kBeamW8x18{8.14 * kInch_m, 5.25 * kInch_m, 0.33 * kInch_m, 0.23 * kInch_m};
constexpr double kBarHeight_m = 1.25 * kInch_m;  // grating bearing bar: 1 1/4" x 3/16"
constexpr double kBarThickness_m = 0.1875 * kInch_m;

Material paint(double albedo, double r, double g, double b) { return {albedo, {r, g, b}}; }
const Material kFramePaint = paint(0.45, 0.85, 0.62, 0.1);  // safety-yellow painted steel
const Material kGalvanised = paint(0.4, 0.55, 0.57, 0.58);
const Material kTankWhite = paint(0.7, 0.9, 0.9, 0.88);
const Material kPipePaint = paint(0.35, 0.45, 0.5, 0.55);
const Material kInsulation = paint(0.8, 0.82, 0.84, 0.86);  // aluminium jacketing
const Material kValveRed = paint(0.3, 0.75, 0.12, 0.1);
const Material kPumpBlue = paint(0.3, 0.15, 0.3, 0.7);
const Material kCabinet = paint(0.55, 0.7, 0.72, 0.7);
const Material kSupportSteel = paint(0.35, 0.4, 0.4, 0.42);

/// A rotation whose columns are the given x and y axes (and their cross product).
Eigen::Matrix3d frame(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(1) = y.normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p,
                       const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

/// A rotation taking z to `axis`.
Eigen::Matrix3d zTo(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}

/// A connection point of a line: the pipe leaves `p` along `dir` (a world axis); the pipe's
/// axis starts at `p_start` (inside the equipment wall so that the joint is closed).
struct Nozzle {
  Eigen::Vector3d p;
  Eigen::Vector3d dir;
  Eigen::Vector3d p_start;
  std::vector<int> exempt;  ///< objects the line may touch (its equipment, its parent pipe)
};

/// A piece of pipe axis: a straight segment or a circular arc, for clearance sampling.
struct AxisPiece {
  bool arc = false;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  ///< segment ends
  /// Arc: centre + R (cos s u + sin s v), s in [0, sweep].
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::UnitX(),
                  v = Eigen::Vector3d::UnitY();
  double radius_m = 0.0, sweep_rad = 0.0;
  std::vector<Eigen::Vector3d> samples() const {
    std::vector<Eigen::Vector3d> out;
    const double length = arc ? radius_m * sweep_rad : (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / kSampleStep_m)));
    for (int i = 0; i <= n; ++i) {
      const double f = static_cast<double>(i) / n;
      out.push_back(arc ? Eigen::Vector3d(centre + radius_m * (std::cos(f * sweep_rad) * u +
                                                               std::sin(f * sweep_rad) * v))
                        : Eigen::Vector3d(a + f * (b - a)));
    }
    return out;
  }
};

struct StraightPiece {
  int object = -1;
  Eigen::Vector3d a, b;
};

struct Line {
  std::string group;
  double radius_m = 0.0;
  std::vector<int> objects;
  std::vector<StraightPiece> straights;
};

class Builder {
 public:
  explicit Builder(const IodoxParams& params) : p_(params), rng_(params.seed) {
    top_m_ = p_.stories * p_.story_height_m;
  }

  Scene build() {
    scene_.name = "iodox";
    scene_.description = artisan::internal::concat(
        "IODOX-like process cell, ", p_.stories, " stories of ", p_.story_height_m, " m, ",
        p_.width_x_m, " m x ", p_.depth_y_m, " m, generated with seed ", p_.seed);
    addFloor();
    addFrame();
    addEquipmentAndLines();
    addGrating();
    rotateLayout();
    addSensorPoses();
    if (!unrouted_.empty()) {
      std::string names;
      for (const std::string& n : unrouted_) names += " " + n;
      scene_.description += "; lines without a clear route, left out:" + names;
    }
    return std::move(scene_);
  }

 private:
  /// A seeded factor in [1 - f, 1 + f] for equipment sizes.
  double vary(double f) { return std::uniform_real_distribution<double>(1.0 - f, 1.0 + f)(rng_); }

  int add(const std::string& name, const std::string& group, Role role, const Material& material,
          const Eigen::Isometry3d& X_WO, Shape shape) {
    ARTISAN_DEMAND(names_.insert(name).second);
    Object o;
    o.name = name;
    o.group = group;
    o.role = role;
    o.material = material;
    o.X_WO = X_WO;
    o.shape = std::move(shape);
    scene_.objects.push_back(std::move(o));
    return static_cast<int>(scene_.objects.size()) - 1;
  }

  int addBox(const std::string& name, const std::string& group, Role role, const Material& m,
             const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
             const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    return add(name, group, role, m, pose(centre, R), Box{0.5 * size});
  }

  int addCylinder(const std::string& name, const std::string& group, Role role, const Material& m,
                  const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m) {
    return add(name, group, role, m, pose(0.5 * (a + b), zTo((b - a).normalized())),
               Cylinder{radius_m, (b - a).norm(), true});
  }

  /// An I-member from `a` to `b` (axis-aligned), web in the plane of the axis and `depth_dir`.
  void addIMember(const std::string& name, const std::string& group, const ISection& s,
                  const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& depth_dir) {
    const Eigen::Vector3d axis = (b - a).normalized();
    const Eigen::Vector3d width_dir = depth_dir.cross(axis);
    const Eigen::Matrix3d R = frame(axis, width_dir);  // x: axis, y: width, z: depth
    const Eigen::Vector3d c = 0.5 * (a + b);
    const double length = (b - a).norm();
    const double flange_offset = 0.5 * (s.depth_m - s.flange_thickness_m);
    const std::string sub = group + "/" + name;
    for (int side : {-1, 1}) {
      addBox(name + (side < 0 ? "-flange-a" : "-flange-b"), sub, Role::kStructure, kFramePaint,
             c + side * flange_offset * R.col(2), {length, s.flange_width_m, s.flange_thickness_m},
             R);
    }
    addBox(name + "-web", sub, Role::kStructure, kFramePaint, c,
           {length, s.web_thickness_m, s.depth_m - 2.0 * s.flange_thickness_m}, R);
  }

  void addFloor() {
    const double margin = 2.0;
    add("floor", "", Role::kFloor, paint(0.3, 0.5, 0.5, 0.48),
        pose({0.5 * p_.width_x_m, 0.5 * p_.depth_y_m, 0.0}),
        PlanePatch{{0.5 * p_.width_x_m + margin, 0.5 * p_.depth_y_m + margin}});
  }

  void addFrame() {
    const double W = p_.width_x_m, D = p_.depth_y_m;
    const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(0, 0), Eigen::Vector2d(W, 0),
                                                 Eigen::Vector2d(W, D), Eigen::Vector2d(0, D)};
    for (int i = 0; i < 4; ++i) {
      addIMember(artisan::internal::concat("column-", i + 1), "frame/columns", kColumnW8x31,
                 {corners[i].x(), corners[i].y(), 0.0}, {corners[i].x(), corners[i].y(), top_m_},
                 Eigen::Vector3d::UnitX());
    }
    // Beams at every floor level, top flange flush with the level, between column faces.
    const double col_half = 0.5 * kColumnW8x31.depth_m;
    for (int k = 1; k <= p_.stories; ++k) {
      const double z = k * p_.story_height_m - 0.5 * kBeamW8x18.depth_m;
      const std::string group = artisan::internal::concat("frame/level-", k);
      addIMember(artisan::internal::concat("beam-", k, "-south"), group, kBeamW8x18,
                 {col_half, 0, z}, {W - col_half, 0, z}, Eigen::Vector3d::UnitZ());
      addIMember(artisan::internal::concat("beam-", k, "-north"), group, kBeamW8x18,
                 {col_half, D, z}, {W - col_half, D, z}, Eigen::Vector3d::UnitZ());
      const double flange_half = 0.5 * kColumnW8x31.flange_width_m;
      addIMember(artisan::internal::concat("beam-", k, "-west"), group, kBeamW8x18,
                 {0, flange_half, z}, {0, D - flange_half, z}, Eigen::Vector3d::UnitZ());
      addIMember(artisan::internal::concat("beam-", k, "-east"), group, kBeamW8x18,
                 {W, flange_half, z}, {W, D - flange_half, z}, Eigen::Vector3d::UnitZ());
    }
  }

  /// Floor surface of story k (1-based): the ground, or the top of the grating bars.
  double floorZ(int story) const {
    return story == 1 ? 0.0 : (story - 1) * p_.story_height_m + kBarHeight_m;
  }

  /// A vertical tank; returns its object index range.
  struct Tank {
    Eigen::Vector3d centre;  ///< at the bottom
    double radius_m, height_m;
    std::vector<int> objects;
  };
  Tank addTank(const std::string& name, const Eigen::Vector2d& xy, int story, double radius_m,
               double height_m) {
    Tank t{{xy.x(), xy.y(), floorZ(story)}, radius_m, height_m, {}};
    t.objects.push_back(addCylinder(name, "equipment/" + name, Role::kTank, kTankWhite, t.centre,
                                    t.centre + Eigen::Vector3d(0, 0, height_m), radius_m));
    tanks_.push_back(t);
    return t;
  }

  /// A flanged nozzle on a tank side at height z above its bottom, leaving along `dir`.
  Nozzle tankSideNozzle(Tank& t, double z_above_m, const Eigen::Vector3d& dir, double pipe_r) {
    const Eigen::Vector3d wall = t.centre + Eigen::Vector3d(0, 0, z_above_m) + t.radius_m * dir;
    const double sag = t.radius_m - std::sqrt(t.radius_m * t.radius_m - pipe_r * pipe_r);
    return nozzleAt(t, wall, dir, pipe_r, sag);
  }
  Nozzle tankEndNozzle(Tank& t, bool top, double offset_x, double offset_y, double pipe_r) {
    const Eigen::Vector3d p =
        t.centre + Eigen::Vector3d(offset_x, offset_y, top ? t.height_m : 0.0);
    return nozzleAt(t, p, Eigen::Vector3d(0, 0, top ? 1.0 : -1.0), pipe_r, 0.0);
  }
  Nozzle nozzleAt(Tank& t, const Eigen::Vector3d& wall, const Eigen::Vector3d& dir, double pipe_r,
                  double sag) {
    const std::string name = artisan::internal::concat(
        scene_.objects[static_cast<std::size_t>(t.objects[0])].name, "-nozzle-", t.objects.size());
    const double flange_len = 0.03;
    t.objects.push_back(addCylinder(
        name, "equipment/" + scene_.objects[static_cast<std::size_t>(t.objects[0])].name,
        Role::kTank, kTankWhite, wall - (sag + 0.002) * dir, wall + flange_len * dir,
        std::max(1.8 * pipe_r, pipe_r + 0.02)));
    return Nozzle{wall + flange_len * dir, dir, wall - (sag + 0.002) * dir, t.objects};
  }

  // --- Clearance ------------------------------------------------------------------------------

  /// True when no sample is within radius + clearance (+ step / 2) of any non-exempt object.
  bool clear(const std::vector<Eigen::Vector3d>& samples, double radius_m,
             const std::set<int>& exempt) const {
    const double need = radius_m + p_.pipe_clearance_m + 0.5 * kSampleStep_m;
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      if (exempt.count(static_cast<int>(i))) continue;
      const Object& o = scene_.objects[i];
      if (o.role == Role::kFloor) continue;  // checked by the z bounds
      Eigen::AlignedBox3d box = worldBounds(o);
      box.min().array() -= need;
      box.max().array() += need;
      const Eigen::Isometry3d X_OW = o.X_WO.inverse();
      for (const Eigen::Vector3d& s : samples) {
        if (!box.contains(s)) continue;
        if (signedDistance(o.shape, X_OW * s) < need) return false;
      }
    }
    return true;
  }

  bool insideCell(const Eigen::Vector3d& p, double radius_m) const {
    const double m = 0.0;
    return p.x() > m && p.x() < p_.width_x_m - m && p.y() > m && p.y() < p_.depth_y_m - m &&
           p.z() > 0.1 + radius_m && p.z() < top_m_ - 0.3;
  }

  /// Pieces (straights and elbows) of a polyline with 90-degree corners, or nullopt when a
  /// segment is too short for its elbows.
  struct Geometry {
    std::vector<AxisPiece> pieces;
  };
  static std::optional<Geometry> roundCorners(const std::vector<Eigen::Vector3d>& pts,
                                              double bend_m) {
    Geometry g;
    Eigen::Vector3d cursor = pts[0];
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Eigen::Vector3d d1 = (pts[i] - pts[i - 1]).normalized();
      const bool corner = i + 1 < pts.size();
      const Eigen::Vector3d end = corner ? Eigen::Vector3d(pts[i] - bend_m * d1) : pts[i];
      if ((end - cursor).dot(d1) < (corner ? 0.02 : 0.0)) return std::nullopt;
      AxisPiece straight;
      straight.a = cursor;
      straight.b = end;
      g.pieces.push_back(straight);
      if (!corner) break;
      const Eigen::Vector3d d2 = (pts[i + 1] - pts[i]).normalized();
      if (std::abs(d1.dot(d2)) > 1e-9) return std::nullopt;  // only square corners
      AxisPiece elbow;
      elbow.arc = true;
      elbow.radius_m = bend_m;
      elbow.sweep_rad = kPi / 2.0;
      elbow.centre = end + bend_m * d2;
      elbow.u = -d2;
      elbow.v = d1;
      g.pieces.push_back(elbow);
      cursor = pts[i] + bend_m * d2;
    }
    return g;
  }

  static std::vector<Eigen::Vector3d> simplify(const std::vector<Eigen::Vector3d>& in) {
    std::vector<Eigen::Vector3d> out;
    for (const Eigen::Vector3d& p : in) {
      if (!out.empty() && (p - out.back()).norm() < 1e-9) continue;
      if (out.size() >= 2) {
        const Eigen::Vector3d d1 = (out.back() - out[out.size() - 2]).normalized();
        const Eigen::Vector3d d2 = (p - out.back()).normalized();
        if (d1.dot(d2) > 1.0 - 1e-12) {
          out.back() = p;
          continue;
        }
      }
      out.push_back(p);
    }
    return out;
  }

  /// Routes a line between two nozzles: Manhattan paths through seeded axis orders, directly or
  /// via an intermediate height, keeping the first that clears everything.
  std::optional<Geometry> route(const Nozzle& a, const Nozzle& b, double radius_m, double bend_m) {
    std::set<int> exempt(a.exempt.begin(), a.exempt.end());
    exempt.insert(b.exempt.begin(), b.exempt.end());
    std::vector<std::vector<Eigen::Vector3d>> candidates;
    std::array<int, 3> order{0, 1, 2};
    std::vector<std::array<int, 3>> orders;
    do orders.push_back(order);
    while (std::next_permutation(order.begin(), order.end()));
    std::shuffle(orders.begin(), orders.end(), rng_);
    // Longer stubs (straight runs out of the nozzles) open more routes.
    for (const auto& [extra_a, extra_b] :
         {std::pair{0.06, 0.06}, std::pair{0.4, 0.06}, std::pair{0.06, 0.4}, std::pair{0.4, 0.4},
          std::pair{0.8, 0.06}, std::pair{0.06, 0.8}}) {
      const Eigen::Vector3d a1 = a.p + (bend_m + extra_a) * a.dir;
      const Eigen::Vector3d b1 = b.p + (bend_m + extra_b) * b.dir;
      for (const auto& o : orders) {
        std::vector<Eigen::Vector3d> pts{a.p_start, a.p, a1};
        Eigen::Vector3d cur = a1;
        for (int axis : o) {
          cur[axis] = b1[axis];
          pts.push_back(cur);
        }
        pts.push_back(b.p);
        pts.push_back(b.p_start);
        candidates.push_back(pts);
      }
      // Via a height just under each floor level or above each floor.
      std::vector<double> heights;
      for (int k = 1; k <= p_.stories; ++k) {
        heights.push_back(k * p_.story_height_m - kBeamW8x18.depth_m - 0.12 - radius_m);
        heights.push_back(floorZ(k) + 0.35 + radius_m);
      }
      std::shuffle(heights.begin(), heights.end(), rng_);
      for (double z : heights) {
        for (int first : {0, 1}) {
          std::vector<Eigen::Vector3d> pts{a.p_start, a.p, a1};
          Eigen::Vector3d cur = a1;
          cur.z() = z;
          pts.push_back(cur);
          cur[first] = b1[first];
          pts.push_back(cur);
          cur[1 - first] = b1[1 - first];
          pts.push_back(cur);
          pts.push_back(b1);
          pts.push_back(b.p);
          pts.push_back(b.p_start);
          candidates.push_back(pts);
        }
      }
    }
    for (const auto& raw : candidates) {
      const std::vector<Eigen::Vector3d> pts = simplify(raw);
      const auto g = roundCorners(pts, bend_m);
      if (!g) continue;
      bool ok = true;
      for (std::size_t i = 2; i + 2 < pts.size() && ok; ++i) ok = insideCell(pts[i], radius_m);
      for (const AxisPiece& piece : g->pieces) {
        if (!ok) break;
        const std::vector<Eigen::Vector3d> samples = piece.samples();
        // Away from vertical straights (which get a hole cut), keep clear of the grating slabs.
        const bool vertical = !piece.arc && std::abs((piece.b - piece.a).normalized().z()) > 0.5;
        if (!vertical) {
          const double need = radius_m + p_.pipe_clearance_m + 0.5 * kSampleStep_m;
          for (const Eigen::Vector3d& sample : samples) {
            for (int k = 1; k <= p_.stories && ok; ++k) {
              const double level = k * p_.story_height_m;
              ok = std::max({level - sample.z(), sample.z() - level - kBarHeight_m, 0.0}) >= need;
            }
          }
        }
        if (!ok) break;
        ok = clear(samples, radius_m, exempt);
      }
      if (ok) return g;
    }
    return std::nullopt;
  }

  /// Adds a routed line's objects; returns false (adding nothing) when no route clears.
  bool addLine(const std::string& name, const Nozzle& a, const Nozzle& b, double radius_m,
               const Material& m, Line* out = nullptr) {
    const double bend = 3.0 * radius_m;  // long-radius elbow: 1.5 x OD
    const auto g = route(a, b, radius_m, bend);
    if (!g) {
      unrouted_.push_back(name);
      return false;
    }
    Line line;
    line.group = "pipes/" + name;
    line.radius_m = radius_m;
    int seg = 0, elbow = 0;
    for (const AxisPiece& piece : g->pieces) {
      if (piece.arc) {
        const Eigen::Matrix3d R = frame(piece.u, piece.v);
        line.objects.push_back(add(artisan::internal::concat(name, "-elbow-", ++elbow), line.group,
                                   Role::kPipe, m, pose(piece.centre, R),
                                   TorusSegment{piece.radius_m, radius_m, piece.sweep_rad}));
      } else {
        if ((piece.b - piece.a).norm() < 1e-6) continue;
        const int index = addCylinder(artisan::internal::concat(name, "-pipe-", ++seg), line.group,
                                      Role::kPipe, m, piece.a, piece.b, radius_m);
        line.objects.push_back(index);
        line.straights.push_back({index, piece.a, piece.b});
      }
    }
    lines_.push_back(line);
    if (out) *out = line;
    return true;
  }

  /// A tee: a branch nozzle on the longest usable straight of `line` (away from its ends),
  /// leaving along `dir` (perpendicular to that straight).
  std::optional<Nozzle> teeOn(const Line& line, const Eigen::Vector3d& dir, double branch_r) {
    const StraightPiece* best = nullptr;
    for (const StraightPiece& s : line.straights) {
      const Eigen::Vector3d axis = (s.b - s.a).normalized();
      if (std::abs(axis.dot(dir)) > 1e-9) continue;
      if (!best || (s.b - s.a).norm() > (best->b - best->a).norm()) best = &s;
    }
    if (!best || (best->b - best->a).norm() < 0.8) return std::nullopt;
    const Eigen::Vector3d t = best->a + 0.35 * (best->b - best->a);
    const double out = line.radius_m + 0.02;
    (void)branch_r;
    return Nozzle{t + out * dir, dir, t, {best->object}};
  }

  /// A gate valve on the line's longest straight away from floor levels: flanged body, stem
  /// and hand wheel (a full torus with two spokes).
  void addValve(const std::string& name, const Line& line) {
    std::vector<const StraightPiece*> order;
    for (const StraightPiece& s : line.straights) order.push_back(&s);
    std::sort(order.begin(), order.end(), [](const StraightPiece* x, const StraightPiece* y) {
      return (x->b - x->a).norm() > (y->b - y->a).norm();
    });
    const double r = line.radius_m;
    const double body_r = std::max(1.7 * r, r + 0.02), flange_r = std::max(2.0 * r, r + 0.03);
    const double wheel_R = 0.08 + r, stem_len = 0.15 + body_r;
    for (const StraightPiece* s : order) {
      const double length = (s->b - s->a).norm();
      if (length < 2.0 * (body_r + 0.1)) continue;
      const Eigen::Vector3d axis = (s->b - s->a) / length;
      for (double f : {0.5, 0.3, 0.7}) {
        const Eigen::Vector3d c = s->a + f * (s->b - s->a);
        bool near_floor = false;
        for (int k = 1; k <= p_.stories; ++k)
          near_floor |= std::abs(c.z() - k * p_.story_height_m) < 0.4;
        if (near_floor) continue;
        std::vector<Eigen::Vector3d> stems;
        if (std::abs(axis.z()) < 0.5) stems.push_back(Eigen::Vector3d::UnitZ());
        for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                         Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)})
          if (std::abs(d.dot(axis)) < 0.5) stems.push_back(d);
        for (const Eigen::Vector3d& stem : stems) {
          const Eigen::Vector3d wheel_c = c + stem_len * stem;
          std::set<int> exempt(line.objects.begin(), line.objects.end());
          if (!clear({wheel_c}, wheel_R + 0.012, exempt)) continue;
          if (!clear({c}, flange_r, exempt)) continue;
          const std::string group = "valves/" + name;
          add(name + "-body", group, Role::kValve, kValveRed, pose(c), Sphere{body_r});
          for (int side : {-1, 1}) {
            const Eigen::Vector3d fc = c + side * (body_r + 0.0125) * axis;
            addCylinder(name + (side < 0 ? "-flange-a" : "-flange-b"), group, Role::kValve,
                        kValveRed, fc - 0.0125 * axis, fc + 0.0125 * axis, flange_r);
          }
          addCylinder(name + "-stem", group, Role::kValve, kSupportSteel, c, wheel_c, 0.012);
          const Eigen::Vector3d e1 = stem.cross(axis).normalized();
          add(name + "-handwheel", group, Role::kValve, kValveRed, pose(wheel_c, frame(e1, axis)),
              TorusSegment{wheel_R, 0.01, 2.0 * kPi});
          addCylinder(name + "-spoke-1", group, Role::kValve, kValveRed, wheel_c - wheel_R * e1,
                      wheel_c + wheel_R * e1, 0.006);
          addCylinder(name + "-spoke-2", group, Role::kValve, kValveRed, wheel_c - wheel_R * axis,
                      wheel_c + wheel_R * axis, 0.006);
          return;
        }
      }
    }
  }

  /// Hangers from the level above (or stands from the floor below) for horizontal straights,
  /// riser clamps where vertical straights cross a floor.
  void addSupports(const Line& line, int& counter) {
    const double r = line.radius_m;
    for (const StraightPiece& s : line.straights) {
      const Eigen::Vector3d d = s.b - s.a;
      const double length = d.norm();
      if (std::abs(d.z()) < 1e-9 && length > 0.6) {
        const int story =
            std::clamp(static_cast<int>(s.a.z() / p_.story_height_m) + 1, 1, p_.stories);
        const double z_floor = floorZ(story);
        const double z_ceiling = story * p_.story_height_m;  // underside of the grating above
        for (double f : {0.5, 0.3, 0.7}) {
          const Eigen::Vector3d c = s.a + f * d;
          std::set<int> exempt{s.object};
          const bool stand = c.z() - r - z_floor < 0.8;
          const Eigen::Vector3d from = stand ? Eigen::Vector3d(c.x(), c.y(), z_floor)
                                             : Eigen::Vector3d(c.x(), c.y(), c.z() + r);
          const Eigen::Vector3d to = stand ? Eigen::Vector3d(c.x(), c.y(), c.z() - r)
                                           : Eigen::Vector3d(c.x(), c.y(), z_ceiling);
          if (to.z() - from.z() < 0.02) break;
          std::vector<Eigen::Vector3d> samples;
          for (double t = 0.03; t < 0.97; t += 0.02) samples.push_back(from + t * (to - from));
          if (!clear(samples, 0.03, exempt)) continue;
          const std::string name = artisan::internal::concat("support-", ++counter);
          const double w = stand ? 0.05 : 0.016;
          addBox(name, "supports", Role::kStructure, kSupportSteel, 0.5 * (from + to),
                 {w, w, to.z() - from.z()});
          break;
        }
      }
      if (std::abs(d.z()) > 1e-9) {
        const double z0 = std::min(s.a.z(), s.b.z()), z1 = std::max(s.a.z(), s.b.z());
        for (int k = 1; k <= p_.stories; ++k) {
          const double level = k * p_.story_height_m;
          if (!(z0 < level + kBarHeight_m && z1 > level)) continue;
          const double hole = 2.0 * r + 0.05;
          holes_.push_back({k, Eigen::Vector2d(s.a.x(), s.a.y()), hole});
          if (!(level > z0 + 0.1 && level + kBarHeight_m + 0.05 < z1)) continue;
          const std::string name = artisan::internal::concat("riser-clamp-", ++counter);
          const Eigen::Vector3d c(s.a.x(), s.a.y(), level + kBarHeight_m + 0.01);
          for (int side : {-1, 1}) {
            addBox(name + (side < 0 ? "-a" : "-b"), "supports", Role::kStructure, kSupportSteel,
                   c + Eigen::Vector3d(0, side * (r + 0.01), 0), {2.0 * hole + 0.1, 0.02, 0.02});
          }
        }
      }
    }
  }

  void addEquipmentAndLines() {
    const double W = p_.width_x_m, D = p_.depth_y_m, H = p_.story_height_m;
    auto nps = [](double od_inch) { return 0.5 * od_inch * kInch_m; };  // outside radius
    // Story 1: a tall tank and a pump.
    // Equipment sits on a coarse grid (so that paired nozzles are aligned or well apart, which
    // square-cornered routing needs); the seed varies sizes, routing orders and the layout's
    // rotation about the cell centre.
    // Random draws go into named values first: the order of evaluation of function arguments
    // is unspecified (g++ and clang++ differ), and a seed must give one scene everywhere.
    // Height before radius: the order the committed iodox.yaml was generated in.
    const double t1_height = std::min(1.9 * vary(0.05), H - 0.5);
    const double t1_radius = 0.5 * vary(0.1);
    Tank t1 = addTank("tank-1", {0.28 * W, 0.70 * D}, 1, t1_radius, t1_height);
    const Eigen::Vector3d pump_c(0.68 * W, 0.26 * D, 0.0);
    std::vector<int> pump;
    const std::string pg = "equipment/pump-1";
    const double axis_z = 0.36;
    pump.push_back(addBox("pump-1-base", pg, Role::kPump, kPumpBlue,
                          pump_c + Eigen::Vector3d(0.1, 0, 0.06), {1.0, 0.4, 0.12}));
    pump.push_back(addCylinder("pump-1-motor", pg, Role::kPump, kPumpBlue,
                               pump_c + Eigen::Vector3d(0.05, 0, axis_z),
                               pump_c + Eigen::Vector3d(0.55, 0, axis_z), 0.15));
    pump.push_back(addBox("pump-1-motor-foot", pg, Role::kPump, kPumpBlue,
                          pump_c + Eigen::Vector3d(0.3, 0, 0.165), {0.3, 0.24, 0.09}));
    pump.push_back(addCylinder("pump-1-coupling", pg, Role::kPump, kSupportSteel,
                               pump_c + Eigen::Vector3d(-0.12, 0, axis_z),
                               pump_c + Eigen::Vector3d(0.05, 0, axis_z), 0.05));
    pump.push_back(addCylinder("pump-1-casing", pg, Role::kPump, kPumpBlue,
                               pump_c + Eigen::Vector3d(-0.32, 0, axis_z),
                               pump_c + Eigen::Vector3d(-0.12, 0, axis_z), 0.2));
    pump.push_back(addBox("pump-1-pedestal", pg, Role::kPump, kPumpBlue,
                          pump_c + Eigen::Vector3d(-0.22, 0, 0.14), {0.16, 0.2, 0.16}));
    const double suction_r = nps(3.5), discharge_r = nps(2.375);
    const Eigen::Vector3d suction_face = pump_c + Eigen::Vector3d(-0.32, 0, axis_z);
    pump.push_back(addCylinder("pump-1-suction-flange", pg, Role::kPump, kPumpBlue,
                               suction_face + Eigen::Vector3d(0.01, 0, 0),
                               suction_face - Eigen::Vector3d(0.04, 0, 0), suction_r + 0.03));
    const Eigen::Vector3d discharge_top = pump_c + Eigen::Vector3d(-0.22, 0, axis_z + 0.2);
    pump.push_back(addCylinder("pump-1-discharge-flange", pg, Role::kPump, kPumpBlue,
                               discharge_top - Eigen::Vector3d(0, 0, 0.02),
                               discharge_top + Eigen::Vector3d(0, 0, 0.05), discharge_r + 0.03));
    const Nozzle pump_suction{suction_face - Eigen::Vector3d(0.04, 0, 0), -Eigen::Vector3d::UnitX(),
                              suction_face + Eigen::Vector3d(0.01, 0, 0), pump};
    const Nozzle pump_discharge{discharge_top + Eigen::Vector3d(0, 0, 0.05),
                                Eigen::Vector3d::UnitZ(),
                                discharge_top - Eigen::Vector3d(0, 0, 0.02), pump};
    // Story 2 and 3 vessels, standing on the grating.
    const double t2_height = 1.4 * vary(0.1);
    const double t2_radius = 0.42 * vary(0.1);
    Tank t2 = addTank("tank-2", {0.70 * W, 0.70 * D}, 2, t2_radius, t2_height);
    const int top_story = p_.stories;
    const double t3_height = std::min(1.2 * vary(0.1), H - 0.8);
    const double t3_radius = 0.35 * vary(0.1);
    Tank t3 = addTank("tank-3", {0.28 * W, 0.28 * D}, top_story, t3_radius, t3_height);
    // Control boxes on column flanges.
    const double col_face = 0.5 * kColumnW8x31.depth_m;
    const int cb1 = addBox("control-box-1", "equipment/control-box-1", Role::kControlBox, kCabinet,
                           {W - col_face - 0.1, 0.0, 1.4}, {0.2, 0.5, 0.6});
    const int cb2 = addBox("control-box-2", "equipment/control-box-2", Role::kControlBox, kCabinet,
                           {col_face + 0.1, D, H + 1.3}, {0.2, 0.5, 0.6});
    auto boxNozzle = [&](int box, const Eigen::Vector3d& p) {
      return Nozzle{p - Eigen::Vector3d(0, 0, 0.01),
                    -Eigen::Vector3d::UnitZ(),
                    p + Eigen::Vector3d(0, 0, 0.01),
                    {box}};
    };

    int line_no = 0, supports = 0;
    auto next = [&]() { return artisan::internal::concat("line-", ++line_no); };
    std::vector<std::string> valve_lines;
    Line l_suction, l_discharge;
    // 3" suction: tank-1 bottom side -> pump suction.
    {
      const Nozzle a = tankSideNozzle(t1, axis_z, Eigen::Vector3d::UnitX(), suction_r);
      if (addLine(next(), a, pump_suction, suction_r, kPipePaint, &l_suction))
        addValve("valve-1", l_suction);
    }
    // 2" discharge: pump -> tank-2 side (a riser through the first floor).
    if (p_.stories >= 2) {
      const Nozzle b = tankSideNozzle(t2, 0.4, -Eigen::Vector3d::UnitY(), discharge_r);
      if (addLine(next(), pump_discharge, b, discharge_r, kPipePaint, &l_discharge)) {
        addValve("valve-2", l_discharge);
        // 1 1/2" recirculation branch off the discharge riser (a tee) back to tank-1.
        const double branch_r = nps(1.9);
        const Nozzle b2 = tankSideNozzle(t1, 1.2, Eigen::Vector3d::UnitY(), branch_r);
        for (const Eigen::Vector3d& dir :
             std::array<Eigen::Vector3d, 4>{Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                            Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0)}) {
          const auto tee = teeOn(l_discharge, dir, branch_r);
          if (!tee) continue;
          Line branch;
          const std::string name = artisan::internal::concat(next(), "");
          if (addLine(name, *tee, b2, branch_r, kPipePaint, &branch)) {
            // The branch belongs to the discharge line's group: re-home it.
            for (int index : branch.objects)
              scene_.objects[static_cast<std::size_t>(index)].group = l_discharge.group + "/tee";
            addValve("valve-3", branch);
            break;
          }
          --line_no;
        }
      }
    }
    // 8" OD insulated line: tank-2 top -> tank-3 side (through the second floor).
    if (p_.stories >= 3) {
      const double r_ins = nps(8.0);
      const Nozzle a = tankEndNozzle(t2, true, 0.0, 0.0, r_ins);
      const Nozzle b = tankSideNozzle(t3, 0.5, Eigen::Vector3d::UnitX(), r_ins);
      addLine(next(), a, b, r_ins, kInsulation);
    }
    // 6" OD insulated line: tank-1 top -> tank-3 bottom, riser through the floors.
    if (p_.stories >= 2) {
      const double r_ins = nps(6.0);
      const Nozzle a = tankEndNozzle(t1, true, 0.0, 0.0, r_ins);
      const Nozzle b = tankEndNozzle(t3, false, 0.0, 0.0, r_ins);
      addLine(next(), a, b, r_ins, kInsulation);
    }
    // 4" line: tank-2 bottom side -> tank-1 side (drain), under the second floor.
    if (p_.stories >= 2) {
      const double r4 = nps(4.5);
      const Nozzle a = tankSideNozzle(t2, 0.25, -Eigen::Vector3d::UnitX(), r4);
      const Nozzle b = tankSideNozzle(t1, 0.9, Eigen::Vector3d::UnitX(), r4);
      addLine(next(), a, b, r4, kPipePaint);
    }
    // 1" line: tank-1 -> tank-2, and instrument tubing (1/2", 1/4") from the control boxes.
    if (p_.stories >= 2) {
      const double r1 = nps(1.315);
      const Nozzle a = tankSideNozzle(t1, 1.6, -Eigen::Vector3d::UnitY(), r1);
      const Nozzle b = tankSideNozzle(t2, 1.0, Eigen::Vector3d::UnitY(), r1);
      addLine(next(), a, b, r1, kPipePaint);
    }
    {
      const double r_half = nps(0.5), r_quarter = nps(0.25);
      const Nozzle a = boxNozzle(cb1, {W - col_face - 0.1, 0.1, 1.1});
      const Nozzle b = tankSideNozzle(t1, 1.4, Eigen::Vector3d::UnitX(), r_half);
      addLine(next(), a, b, r_half, kPipePaint);
      const Nozzle c = boxNozzle(cb1, {W - col_face - 0.1, -0.1, 1.1});
      const Nozzle d = tankSideNozzle(t1, 1.0, -Eigen::Vector3d::UnitY(), r_quarter);
      addLine(next(), c, d, r_quarter, kPipePaint);
      if (p_.stories >= 2) {
        const Nozzle e = boxNozzle(cb2, {col_face + 0.1, D - 0.1, H + 1.0});
        const Nozzle f = tankSideNozzle(t2, 1.2, -Eigen::Vector3d::UnitX(), r_half);
        addLine(next(), e, f, r_half, kPipePaint);
      }
    }
    for (const Line& line : lines_) addSupports(line, supports);
  }

  struct Hole {
    int level;
    Eigen::Vector2d centre;
    double half_size_m;
  };

  /// Open lattice grating on every level: bearing bars along x, cross bars along y, cut
  /// around the pipes that pass through.
  void addGrating() {
    const double W = p_.width_x_m, D = p_.depth_y_m;
    const double edge = 0.5 * kColumnW8x31.flange_width_m + 0.02;
    for (int k = 1; k <= p_.stories; ++k) {
      const std::string group = artisan::internal::concat("grating/level-", k);
      const double zc = k * p_.story_height_m + 0.5 * kBarHeight_m;
      int bar = 0;
      auto addBars = [&](int along, double lo, double hi, double across, double t) {
        // Cut [lo, hi] along axis `along` at coordinate `across` of the other axis.
        std::vector<std::pair<double, double>> pieces{{lo, hi}};
        for (const Hole& h : holes_) {
          if (h.level != k) continue;
          if (std::abs(across - h.centre[1 - along]) > h.half_size_m + 0.5 * t) continue;
          std::vector<std::pair<double, double>> next;
          const double c0 = h.centre[along] - h.half_size_m, c1 = h.centre[along] + h.half_size_m;
          for (const auto& [a, b] : pieces) {
            if (c1 <= a || c0 >= b) {
              next.push_back({a, b});
              continue;
            }
            if (c0 > a) next.push_back({a, c0});
            if (c1 < b) next.push_back({c1, b});
          }
          pieces = next;
        }
        for (const auto& [a, b] : pieces) {
          if (b - a < 0.04) continue;
          Eigen::Vector3d c, size;
          c[along] = 0.5 * (a + b);
          c[1 - along] = across;
          c.z() = zc;
          size[along] = b - a;
          size[1 - along] = t;
          size.z() = kBarHeight_m;
          addBox(artisan::internal::concat("grating-", k, "-bar-", ++bar), group, Role::kGrating,
                 kGalvanised, c, size);
        }
      };
      const int bearing = static_cast<int>(std::floor((D - 2.0 * edge) / p_.grating_pitch_m));
      const double y0 = 0.5 * (D - bearing * p_.grating_pitch_m);
      for (int j = 0; j <= bearing; ++j)
        addBars(0, 0.0, W, y0 + j * p_.grating_pitch_m, kBarThickness_m);
      const int cross = static_cast<int>(std::floor((W - 2.0 * edge) / p_.cross_bar_pitch_m));
      const double x0 = 0.5 * (W - cross * p_.cross_bar_pitch_m);
      for (int i = 0; i <= cross; ++i)
        addBars(1, edge, D - edge, x0 + i * p_.cross_bar_pitch_m, kBarThickness_m);
    }
  }

  /// Turns everything about the cell's vertical centre line by a seeded multiple of 90 degrees
  /// (180 degrees only when the plan is not square).
  void rotateLayout() {
    const bool square = std::abs(p_.width_x_m - p_.depth_y_m) < 1e-9;
    const int quarter_turns = static_cast<int>(rng_() % (square ? 4 : 2)) * (square ? 1 : 2);
    if (quarter_turns == 0) return;
    const Eigen::Vector3d c(0.5 * p_.width_x_m, 0.5 * p_.depth_y_m, 0.0);
    const Eigen::Isometry3d X_turn =
        Eigen::Translation3d(c) *
        Eigen::AngleAxisd(quarter_turns * kPi / 2.0, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(-c);
    for (Object& o : scene_.objects) o.X_WO = X_turn * o.X_WO;
  }

  void addSensorPoses() {
    const double W = p_.width_x_m, D = p_.depth_y_m;
    const Eigen::Vector3d centre(0.5 * W, 0.5 * D, 0.45 * top_m_);
    scene_.sensor_poses.push_back({"southwest", lookAt({-4.0, -5.0, 0.55 * top_m_}, centre)});
    scene_.sensor_poses.push_back({"west", lookAt({-6.5, 0.5 * D, 0.35 * top_m_}, centre)});
    scene_.sensor_poses.push_back(
        {"southeast-high", lookAt({W + 3.5, -4.5, 0.9 * top_m_}, centre)});
  }

  IodoxParams p_;
  std::mt19937_64 rng_;
  double top_m_ = 0.0;
  Scene scene_;
  std::set<std::string> names_;
  std::vector<Tank> tanks_;
  std::vector<Line> lines_;
  std::vector<Hole> holes_;

 public:
  std::vector<std::string> unrouted_;  ///< lines for which no clear route was found
};

}  // namespace

Scene generateIodox(const IodoxParams& params) {
  ARTISAN_THROW_UNLESS(params.stories >= 2 && params.stories <= 4,
                       "iodox: stories must be in [2, 4], got ", params.stories);
  ARTISAN_THROW_UNLESS(params.story_height_m > 2.0 && params.story_height_m < 6.0,
                       "iodox: story_height_m must be in (2, 6) m, got ", params.story_height_m);
  ARTISAN_THROW_UNLESS(params.width_x_m >= 3.0 && params.width_x_m <= 8.0,
                       "iodox: width_x_m must be in [3, 8] m, got ", params.width_x_m);
  ARTISAN_THROW_UNLESS(params.depth_y_m >= 3.0 && params.depth_y_m <= 8.0,
                       "iodox: depth_y_m must be in [3, 8] m, got ", params.depth_y_m);
  ARTISAN_THROW_UNLESS(params.grating_pitch_m >= 0.05 && params.grating_pitch_m <= 0.5,
                       "iodox: grating_pitch_m must be in [0.05, 0.5] m, got ",
                       params.grating_pitch_m);
  ARTISAN_THROW_UNLESS(params.cross_bar_pitch_m >= 0.2 && params.cross_bar_pitch_m <= 2.0,
                       "iodox: cross_bar_pitch_m must be in [0.2, 2] m, got ",
                       params.cross_bar_pitch_m);
  ARTISAN_THROW_UNLESS(params.pipe_clearance_m > 0.0 && params.pipe_clearance_m < 0.5,
                       "iodox: pipe_clearance_m must be in (0, 0.5) m, got ",
                       params.pipe_clearance_m);
  return Builder(params).build();
}

}  // namespace artisan::scenes
