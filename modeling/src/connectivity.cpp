#include "artisan/modeling/connectivity.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <variant>

#include "artisan/common/error.h"

namespace artisan::modeling {

std::string toString(PipeJointKind kind) {
  switch (kind) {
    case PipeJointKind::kInline:
      return "inline";
    case PipeJointKind::kElbow:
      return "elbow";
    case PipeJointKind::kTee:
      return "tee";
  }
  return "inline";
}

namespace {

struct Pipe {
  const Primitive* primitive;
  const CylinderPrimitive* c;
  /// The axis point at the start and end of the extent.
  [[nodiscard]] Eigen::Vector3d end(double t) const {
    return c->axis_point_F + t * c->axis_direction_F;
  }
  [[nodiscard]] Eigen::Vector3d start() const { return end(c->extent_min_m); }
  [[nodiscard]] Eigen::Vector3d finish() const { return end(c->extent_max_m); }
};

/// Where `t` (an axis parameter of `p`) lies relative to p's extent, allowing `gap_m` beyond
/// either end: at an end (within gap of it, inside or out), inside (further than gap from
/// both ends), or off (beyond an end by more than gap).
enum class Place { kEnd, kInside, kOff };
Place placeOf(const Pipe& p, double t, double gap_m) {
  const double t0 = p.c->extent_min_m, t1 = p.c->extent_max_m;
  if (t < t0 - gap_m || t > t1 + gap_m) return Place::kOff;
  if (std::abs(t - t0) <= gap_m || std::abs(t - t1) <= gap_m) return Place::kEnd;
  return Place::kInside;
}

std::optional<PipeJoint> inlineJoint(const Pipe& a, const Pipe& b,
                                     const PipeConnectivityParams& params) {
  const double ra = a.c->radius_m, rb = b.c->radius_m;
  if (std::max(ra, rb) > params.max_radius_ratio * std::min(ra, rb)) return std::nullopt;
  const Eigen::Vector3d d = a.c->axis_direction_F;
  // b's extent on a's axis (b's direction may be flipped).
  const double s0 = (b.start() - a.c->axis_point_F).dot(d);
  const double s1 = (b.finish() - a.c->axis_point_F).dot(d);
  const double b_lo = std::min(s0, s1), b_hi = std::max(s0, s1);
  const double a_lo = a.c->extent_min_m, a_hi = a.c->extent_max_m;
  // Overlapping extents are two fits of one pipe, or parallel pipes: not a joint.
  if (b_lo < a_hi && a_lo < b_hi) return std::nullopt;
  const double gap = b_lo >= a_hi ? b_lo - a_hi : a_lo - b_hi;
  if (gap > params.max_gap_radii * std::max(ra, rb)) return std::nullopt;
  const double t_mid = b_lo >= a_hi ? a_hi + 0.5 * gap : b_hi + 0.5 * gap;
  const Eigen::Vector3d p_mid = a.end(t_mid);
  // b's axis at the gap's middle, compared with a's.
  const Eigen::Vector3d db = b.c->axis_direction_F;
  const Eigen::Vector3d q = b.c->axis_point_F + (p_mid - b.c->axis_point_F).dot(db) * db;
  if ((q - p_mid).norm() > params.max_axis_offset_radii * 0.5 * (ra + rb)) return std::nullopt;
  return PipeJoint{a.primitive->id, b.primitive->id, PipeJointKind::kInline, 0.5 * (p_mid + q)};
}

std::optional<PipeJoint> branchJoint(const Pipe& a, const Pipe& b,
                                     const PipeConnectivityParams& params) {
  const Eigen::Vector3d da = a.c->axis_direction_F, db = b.c->axis_direction_F;
  const Eigen::Vector3d n = da.cross(db);
  const double sin_angle = n.norm();
  if (sin_angle < std::sin(params.min_branch_angle_rad)) return std::nullopt;
  // Closest points of the two axis lines: a.p + ta da and b.p + tb db.
  const Eigen::Vector3d w = a.c->axis_point_F - b.c->axis_point_F;
  const double c = da.dot(db);
  const double denom = 1.0 - c * c;  // > 0: not parallel
  const double ta = (c * db.dot(w) - da.dot(w)) / denom;
  const double tb = (db.dot(w) - c * da.dot(w)) / denom;
  const Eigen::Vector3d pa = a.end(ta), pb = b.end(tb);
  const double r_max = std::max(a.c->radius_m, b.c->radius_m);
  if ((pa - pb).norm() > params.max_axis_distance_radii * r_max) return std::nullopt;
  const double gap = params.max_gap_radii * r_max;
  const Place place_a = placeOf(a, ta, gap), place_b = placeOf(b, tb, gap);
  const Eigen::Vector3d p = 0.5 * (pa + pb);
  if (place_a == Place::kEnd && place_b == Place::kEnd)
    return PipeJoint{a.primitive->id, b.primitive->id, PipeJointKind::kElbow, p};
  // A tee: the branch ends on the run's side (the run's own radius decides "inside").
  if (place_a == Place::kEnd && place_b == Place::kInside)
    return PipeJoint{a.primitive->id, b.primitive->id, PipeJointKind::kTee, p};
  if (place_b == Place::kEnd && place_a == Place::kInside)
    return PipeJoint{b.primitive->id, a.primitive->id, PipeJointKind::kTee, p};
  return std::nullopt;  // crossing pipes, or too far from either end
}

}  // namespace

std::vector<PipeJoint> findPipeJoints(const std::vector<Primitive>& primitives,
                                      const PipeConnectivityParams& params) {
  constexpr double kHalfPi = 1.5707963267948966;
  ARTISAN_THROW_UNLESS(params.max_inline_angle_rad > 0 && params.max_inline_angle_rad < kHalfPi,
                       "pipe connectivity: max_inline_angle_rad must be in (0, pi/2), got ",
                       params.max_inline_angle_rad);
  ARTISAN_THROW_UNLESS(params.max_radius_ratio >= 1,
                       "pipe connectivity: max_radius_ratio must be >= 1, got ",
                       params.max_radius_ratio);
  ARTISAN_THROW_UNLESS(params.max_axis_offset_radii > 0 && params.max_gap_radii >= 0 &&
                           params.max_axis_distance_radii > 0,
                       "pipe connectivity: offsets and distances must be > 0 (gap >= 0), got ",
                       params.max_axis_offset_radii, ", ", params.max_gap_radii, ", ",
                       params.max_axis_distance_radii);
  ARTISAN_THROW_UNLESS(params.min_branch_angle_rad > params.max_inline_angle_rad &&
                           params.min_branch_angle_rad <= kHalfPi,
                       "pipe connectivity: min_branch_angle_rad must be in (max_inline_angle_rad, "
                       "pi/2], got ",
                       params.min_branch_angle_rad);
  std::vector<Pipe> pipes;
  for (const Primitive& p : primitives) {
    const auto* c = std::get_if<CylinderPrimitive>(&p.shape);
    if (c == nullptr || !(c->radius_m > 0) || !c->axis_direction_F.allFinite() ||
        !c->axis_point_F.allFinite() || !(c->extent_max_m >= c->extent_min_m))
      continue;
    pipes.push_back({&p, c});
  }
  std::vector<PipeJoint> joints;
  const double cos_inline = std::cos(params.max_inline_angle_rad);
  for (std::size_t i = 0; i < pipes.size(); ++i) {
    for (std::size_t j = i + 1; j < pipes.size(); ++j) {
      const double c = std::abs(pipes[i].c->axis_direction_F.dot(pipes[j].c->axis_direction_F));
      const std::optional<PipeJoint> joint = c >= cos_inline
                                                 ? inlineJoint(pipes[i], pipes[j], params)
                                                 : branchJoint(pipes[i], pipes[j], params);
      if (joint) joints.push_back(*joint);
    }
  }
  return joints;
}

std::vector<std::vector<std::string>> pipeRuns(const std::vector<PipeJoint>& joints) {
  std::map<std::string, std::size_t> index;
  std::vector<std::string> ids;
  const auto idOf = [&](const std::string& id) {
    const auto [it, added] = index.emplace(id, ids.size());
    if (added) ids.push_back(id);
    return it->second;
  };
  std::vector<std::size_t> parent;
  const auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const PipeJoint& j : joints) {
    const std::size_t a = idOf(j.a), b = idOf(j.b);
    while (parent.size() < ids.size()) parent.push_back(parent.size());
    parent[find(a)] = find(b);
  }
  std::map<std::size_t, std::size_t> run_of_root;
  std::vector<std::vector<std::string>> runs;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto [it, added] = run_of_root.emplace(find(k), runs.size());
    if (added) runs.emplace_back();
    runs[it->second].push_back(ids[k]);
  }
  return runs;
}

std::vector<ValveComposite> findValves(const std::vector<Primitive>& primitives,
                                       const ValveParams& params) {
  ARTISAN_THROW_UNLESS(
      params.max_end_gap_radii > 0 && params.min_body_radii > 0 &&
          params.max_body_radii > params.min_body_radii && params.min_part_angle_rad > 0 &&
          params.min_part_angle_rad <= 1.5707963267948966 && params.max_inline_angle_rad > 0 &&
          params.max_inline_angle_rad < 1.5707963267948966,
      "valves: need max_end_gap_radii > 0, 0 < min_body_radii < max_body_radii, "
      "0 < min_part_angle_rad <= pi/2 and 0 < max_inline_angle_rad < pi/2, got ",
      params.max_end_gap_radii, ", ", params.min_body_radii, ", ", params.max_body_radii, ", ",
      params.min_part_angle_rad, ", ", params.max_inline_angle_rad);
  const auto distanceToLine = [](const Eigen::Vector3d& p, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& dir) {
    const Eigen::Vector3d d = p - point;
    return (d - d.dot(dir) * dir).norm();
  };
  std::vector<ValveComposite> out;
  for (const Primitive& body : primitives) {
    const auto compact = compactBody(body.shape);
    if (!compact) continue;
    const Eigen::Vector3d centre = compact->centre_F;
    const double half = compact->half_size_m;
    // Pipes ending at the body, with the side of the body each comes from.
    struct End {
      const Primitive* pipe;
      Eigen::Vector3d axis;  ///< unit, pointing from the body towards the pipe
    };
    std::vector<End> ends;
    for (const Primitive& p : primitives) {
      const auto* c = std::get_if<CylinderPrimitive>(&p.shape);
      if (c == nullptr) continue;
      const Eigen::Vector3d a = c->axis_direction_F.normalized();
      if (distanceToLine(centre, c->axis_point_F, a) > std::max(c->radius_m, half)) continue;
      if (half < params.min_body_radii * c->radius_m || half > params.max_body_radii * c->radius_m)
        continue;
      const double s = (centre - c->axis_point_F).dot(a);
      const double gap = std::max(c->extent_min_m - s, s - c->extent_max_m);  // < 0: inside
      if (gap < 0 || gap > half + params.max_end_gap_radii * c->radius_m) continue;
      ends.push_back({&p, s < c->extent_min_m ? a : Eigen::Vector3d(-a)});
    }
    if (ends.empty()) continue;
    // Two pipes from opposite sides, collinear: the line through the valve.
    ValveComposite v;
    v.body = body.id;
    v.p_F = centre;
    std::optional<std::pair<std::size_t, std::size_t>> line;
    for (std::size_t i = 0; i < ends.size() && !line; ++i) {
      for (std::size_t j = i + 1; j < ends.size() && !line; ++j) {
        if (ends[i].axis.dot(ends[j].axis) < -std::cos(params.max_inline_angle_rad))
          line = std::pair{i, j};
      }
    }
    // Without a line through it, the body's pipe is the widest cylinder ending at it (a stem
    // or an actuator standing on the body ends at it too).
    std::size_t widest = 0;
    for (std::size_t i = 1; i < ends.size(); ++i) {
      if (std::get<CylinderPrimitive>(ends[i].pipe->shape).radius_m >
          std::get<CylinderPrimitive>(ends[widest].pipe->shape).radius_m)
        widest = i;
    }
    const std::size_t first = line ? line->first : widest;
    const Eigen::Vector3d line_axis = ends[first].axis;
    if (line) {
      v.pipes = {ends[line->first].pipe->id, ends[line->second].pipe->id};
    } else {
      v.pipes = {ends[widest].pipe->id};
    }
    // Parts across the line through the body.
    for (const Primitive& p : primitives) {
      Eigen::Vector3d axis, point;
      double reach = 0.0;  // the part's distance from the centre along its axis
      if (const auto* c = std::get_if<CylinderPrimitive>(&p.shape)) {
        if (std::find(v.pipes.begin(), v.pipes.end(), p.id) != v.pipes.end()) continue;
        axis = c->axis_direction_F.normalized();
        point = c->axis_point_F;
        const double s = (centre - point).dot(axis);
        reach = std::max({c->extent_min_m - s, s - c->extent_max_m, 0.0});
      } else if (const auto* t = std::get_if<TorusSegmentPrimitive>(&p.shape)) {
        axis = t->X_FT.linear().col(2);
        point = t->X_FT.translation();
        reach = std::abs((point - centre).dot(axis));
      } else {
        continue;
      }
      if (std::abs(axis.dot(line_axis)) > std::cos(params.min_part_angle_rad)) continue;
      if (distanceToLine(centre, point, axis) > half) continue;
      if (reach > 3.0 * half) continue;
      v.parts.push_back(p.id);
    }
    if (!line && v.parts.empty()) continue;  // one pipe and nothing on it: a cap, a tank
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace artisan::modeling
