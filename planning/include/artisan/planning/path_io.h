#pragma once
/// @file
/// A joint-space path and its JSON file:
/// ```
/// {"format":"artisan-path","version":1,"robot":"artisan_arm","robot_file":"robots/artisan_arm.urdf",
///  "base_pose":{"translation":[x,y,z],"rotation_wxyz":[w,x,y,z]},
///  "joint_names":["joint_1",...],"waypoints":[[q1,...],...],
///  "planner":"RRTConnect","planning_time_s":0.12}
/// ```
/// Waypoints are joint values (rad, m for prismatic joints) in joint_names order; the motion
/// between consecutive waypoints is the straight line in joint space.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

namespace artisan::planning {

struct Path {
  static constexpr int kFormatVersion = 1;
  std::string robot;       ///< robot name (URDF <robot name>)
  std::string robot_file;  ///< where the robot was loaded from, informative ("" if unknown)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< robot base in the world
  std::vector<std::string> joint_names;
  std::vector<Eigen::VectorXd> waypoints;
  std::string planner;
  double planning_time_s = 0.0;
};

/// Joint-space length: sum of Euclidean distances between consecutive waypoints.
double pathLength(const Path& path);

std::string pathToJson(const Path& path);
/// Parses and validates (format, version, finite numbers, every waypoint as long as
/// joint_names, a rigid base pose); `origin` names the source in error messages.
Path pathFromJson(const std::string& text, const std::string& origin);
/// Writes atomically (temporary file, then rename).
void savePath(const Path& path, const std::filesystem::path& file);
/// Throws artisan::Error naming the file on any problem.
Path loadPath(const std::filesystem::path& file);

}  // namespace artisan::planning
