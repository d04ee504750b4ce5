#pragma once
/// @file
/// Pipe runs: which reconstructed cylinders join, and how (issue 6, composites). A pipe seen
/// behind a support, or split by a flange or a valve, comes out as collinear cylinders; a bend
/// as two cylinders whose ends meet; a branch as a cylinder ending on another's side. The
/// joints are found from the fitted cylinders alone (axes, radii, extents), so they work the
/// same for one view and for fused views. A pipe run is a connected component of the joints.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "artisan/modeling/primitive.h"

namespace artisan::modeling {

enum class PipeJointKind {
  kInline,  ///< collinear, about the same radius, ends a short gap apart (occlusion, flange)
  kElbow,   ///< axes at an angle, the two ends meet (a bend between them)
  kTee,     ///< one cylinder's end meets the other's side (a branch)
};

/// "inline", "elbow", "tee".
std::string toString(PipeJointKind kind);

/// One joint between two cylinders, by primitive id.
struct PipeJoint {
  std::string a;  ///< for a tee: the branch (its end is on b's side)
  std::string b;
  PipeJointKind kind = PipeJointKind::kInline;
  /// Where they join, metres in F: the middle of the gap (inline) or the meeting point of the
  /// axes (elbow, tee).
  Eigen::Vector3d p_F = Eigen::Vector3d::Zero();
};

struct PipeConnectivityParams {
  /// Inline: axes within this angle, radians (0, pi/2). Default 5 degrees.
  double max_inline_angle_rad = 5.0 * 3.14159265358979323846 / 180.0;
  /// Inline: larger radius over smaller at most this (>= 1). Default 1.3: a reducer is not a
  /// straight run.
  double max_radius_ratio = 1.3;
  /// Inline: the distance between the two axes (measured at the gap) at most this many mean
  /// radii. Default 0.5.
  double max_axis_offset_radii = 0.5;
  /// The gap between joined ends at most this many radii (of the larger pipe). Default 4: a
  /// flange or valve body, or a support in front (inline); a bend's radius is 1-1.5 pipe
  /// diameters, so its straight ends stop 2-3 radii short of the axes' meeting point (elbow).
  double max_gap_radii = 4.0;
  /// Elbow, tee: axes at least this angle apart, radians (0, pi/2]. Default 30 degrees.
  double min_branch_angle_rad = 30.0 * 3.14159265358979323846 / 180.0;
  /// Elbow, tee: the closest distance between the two axis lines at most this many radii of
  /// the larger pipe. Default 0.75.
  double max_axis_distance_radii = 0.75;
};

/// The joints between the cylinders among `primitives` (other kinds are ignored), each pair
/// at most once, in the order of the primitives. Throws artisan::Error for bad params.
std::vector<PipeJoint> findPipeJoints(const std::vector<Primitive>& primitives,
                                      const PipeConnectivityParams& params = {});

/// The pipe runs: groups of two or more cylinder ids joined directly or through others, each
/// in the order of first appearance in `joints`.
std::vector<std::vector<std::string>> pipeRuns(const std::vector<PipeJoint>& joints);

/// A valve (issue 6, composites): a body (a sphere or a box) on a pipe line, the pipes that end
/// at it, and the parts on it across the line (a stem, an actuator, a hand wheel).
struct ValveComposite {
  std::string body;                ///< the sphere's or box's id
  std::vector<std::string> pipes;  ///< cylinders ending at the body on its axis line (1 or 2)
  std::vector<std::string> parts;  ///< cylinders and torus segments on it across the line
  Eigen::Vector3d p_F = Eigen::Vector3d::Zero();  ///< the body's centre, metres in F
};

struct ValveParams {
  /// A pipe ends at the body when its axis passes within max(pipe radius, the body's
  /// half-size) of the body's centre and its nearer end lies within the body's half-size plus
  /// this many pipe radii of it (flanges between). Default 4 (PipeConnectivityParams'
  /// max_gap_radii). > 0.
  double max_end_gap_radii = 4.0;
  /// The body is wider than its pipes: half-size at least this many of the larger pipe's
  /// radius, and at most max_body_radii (a tank on a nozzle is no valve). Ranges > 0, min < max.
  double min_body_radii = 1.2;
  double max_body_radii = 5.0;
  /// A part's axis (a cylinder's; a torus' bend-plane normal, a hand wheel's spindle) at least
  /// this angle from the pipes', passes within the body's half-size of its centre, and the part
  /// reaches within 3 half-sizes of it. Radians, (0, pi/2]. Default 60 degrees.
  double min_part_angle_rad = 60.0 * 3.14159265358979323846 / 180.0;
  /// Two pipes make the line through the body when their axes are within this angle
  /// (PipeConnectivityParams::max_inline_angle_rad). Radians, (0, pi/2). Default 5 degrees.
  double max_inline_angle_rad = 5.0 * 3.14159265358979323846 / 180.0;
};

/// The valves among `primitives`: every sphere or box that two pipes end at from either side
/// (collinear within max_inline_angle_rad), or one pipe (the widest) and at least one part,
/// with its parts. A ball or a box with no pipe on it is not a valve. In the order of the
/// bodies. Throws artisan::Error for bad params.
std::vector<ValveComposite> findValves(const std::vector<Primitive>& primitives,
                                       const ValveParams& params = {});

}  // namespace artisan::modeling
