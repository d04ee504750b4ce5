#include "artisan/planning/path_io.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"

namespace artisan::planning {

namespace {

using nlohmann::json;

// A stored rotation must be orthonormal to this (JSON keeps 17 significant digits).
constexpr double kRotationTol = 1e-6;

double number(const json& value, const std::string& origin, const std::string& what) {
  ARTISAN_THROW_UNLESS(value.is_number(), origin, ": ", what, " must be a number");
  const double v = value.get<double>();
  ARTISAN_THROW_UNLESS(std::isfinite(v), origin, ": ", what, " is not finite (", v, ")");
  return v;
}

std::vector<double> numbers(const json& value, const std::string& origin, const std::string& what,
                            std::size_t expected_size) {
  ARTISAN_THROW_UNLESS(value.is_array(), origin, ": ", what, " must be an array");
  ARTISAN_THROW_UNLESS(value.size() == expected_size, origin, ": ", what, " must have ",
                       expected_size, " values, got ", value.size());
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i)
    out.push_back(number(value[i], origin, ::artisan::internal::concat(what, "[", i, "]")));
  return out;
}

const json& member(const json& object, const char* key, const std::string& origin) {
  ARTISAN_THROW_UNLESS(object.contains(key), origin, ": missing \"", key, "\"");
  return object.at(key);
}

}  // namespace

double pathLength(const Path& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i)
    length += (path.waypoints[i] - path.waypoints[i - 1]).norm();
  return length;
}

std::string pathToJson(const Path& path) {
  const Eigen::Quaterniond q_WB(path.X_WB.linear());
  json waypoints = json::array();
  for (const auto& q : path.waypoints) waypoints.push_back(std::vector<double>(q.begin(), q.end()));
  const Eigen::Vector3d p_WB = path.X_WB.translation();
  json out = {{"format", "artisan-path"},
              {"version", Path::kFormatVersion},
              {"robot", path.robot},
              {"robot_file", path.robot_file},
              {"base_pose",
               {{"translation", {p_WB.x(), p_WB.y(), p_WB.z()}},
                {"rotation_wxyz", {q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z()}}}},
              {"joint_names", path.joint_names},
              {"waypoints", waypoints},
              {"planner", path.planner},
              {"planning_time_s", path.planning_time_s}};
  return out.dump(1) + "\n";
}

Path pathFromJson(const std::string& text, const std::string& origin) {
  json in;
  try {
    in = json::parse(text);
  } catch (const json::parse_error& e) {
    ARTISAN_THROW(origin, ": not valid JSON (", e.what(), ")");
  } catch (const json::exception& e) {  // e.g. a number that overflows a double
    ARTISAN_THROW(origin, ": unreadable JSON value (", e.what(), ")");
  }
  ARTISAN_THROW_UNLESS(in.is_object(), origin, ": a path file must be a JSON object");
  const json& format = member(in, "format", origin);
  ARTISAN_THROW_UNLESS(format.is_string() && format.get<std::string>() == "artisan-path", origin,
                       ": \"format\" must be \"artisan-path\", got ", format.dump());
  const json& version = member(in, "version", origin);
  // Compared as 64-bit: a get<int>() would wrap 4294967297 to 1.
  const bool version_ok =
      version.is_number_unsigned()
          ? version.get<std::uint64_t>() == static_cast<std::uint64_t>(Path::kFormatVersion)
          : version.is_number_integer() && version.get<std::int64_t>() == Path::kFormatVersion;
  ARTISAN_THROW_UNLESS(version_ok, origin, ": unsupported version ",
                       version.is_number() ? version.dump() : std::string("(not a number)"),
                       " (this build reads ", Path::kFormatVersion, ")");
  Path path;
  const json& robot = member(in, "robot", origin);
  ARTISAN_THROW_UNLESS(robot.is_string(), origin, ": \"robot\" must be a string");
  path.robot = robot.get<std::string>();
  if (in.contains("robot_file") && in["robot_file"].is_string())
    path.robot_file = in["robot_file"].get<std::string>();

  const json& base = member(in, "base_pose", origin);
  ARTISAN_THROW_UNLESS(base.is_object(), origin, ": \"base_pose\" must be an object");
  const auto t = numbers(member(base, "translation", origin), origin, "base_pose.translation", 3);
  const auto r =
      numbers(member(base, "rotation_wxyz", origin), origin, "base_pose.rotation_wxyz", 4);
  const Eigen::Quaterniond q_WB(r[0], r[1], r[2], r[3]);
  ARTISAN_THROW_UNLESS(std::abs(q_WB.norm() - 1.0) < kRotationTol, origin,
                       ": base_pose.rotation_wxyz is not a unit quaternion (norm ", q_WB.norm(),
                       ")");
  path.X_WB = Eigen::Isometry3d::Identity();
  path.X_WB.linear() = q_WB.normalized().toRotationMatrix();
  path.X_WB.translation() = Eigen::Vector3d(t[0], t[1], t[2]);

  const json& names = member(in, "joint_names", origin);
  ARTISAN_THROW_UNLESS(names.is_array() && !names.empty(), origin,
                       ": \"joint_names\" must be a non-empty array");
  for (const auto& name : names) {
    ARTISAN_THROW_UNLESS(name.is_string(), origin, ": joint names must be strings");
    path.joint_names.push_back(name.get<std::string>());
  }
  const json& waypoints = member(in, "waypoints", origin);
  ARTISAN_THROW_UNLESS(waypoints.is_array() && !waypoints.empty(), origin,
                       ": \"waypoints\" must be a non-empty array");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const auto q = numbers(waypoints[i], origin, ::artisan::internal::concat("waypoints[", i, "]"),
                           path.joint_names.size());
    path.waypoints.push_back(
        Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())));
  }
  if (in.contains("planner") && in["planner"].is_string())
    path.planner = in["planner"].get<std::string>();
  if (in.contains("planning_time_s"))
    path.planning_time_s = number(in["planning_time_s"], origin, "planning_time_s");
  return path;
}

void savePath(const Path& path, const std::filesystem::path& file) {
  writeFileAtomically(file, pathToJson(path));
}

Path loadPath(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  ARTISAN_THROW_UNLESS(in.good(), "path file ", file.string(), ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return pathFromJson(text.str(), ::artisan::internal::concat("path file ", file.string()));
}

}  // namespace artisan::planning
