#include "artisan/planning/path_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/planning/robot_model.h"

namespace artisan::planning {
namespace {

Path samplePath() {
  Path path;
  path.robot = "planar3";
  path.robot_file = "robots/planar3.urdf";
  path.X_WB = basePoseFromXyzYaw(1.5, -0.25, 0.3, 0.7);
  path.joint_names = {"joint_1", "joint_2", "joint_3"};
  path.waypoints = {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(-1.0 / 3.0, 2.0, 1e-17),
                    Eigen::Vector3d(1, 1, 1)};
  path.planner = "RRTConnect";
  path.planning_time_s = 0.0125;
  return path;
}

std::filesystem::path scratchDir() {
  static const auto dir = artisan::test_files::scratchDir("path_io", "files");
  return dir;
}

TEST(PathIo, RoundTripsExactly) {
  const Path path = samplePath();
  const auto file = scratchDir() / "path.json";
  savePath(path, file);
  const Path loaded = loadPath(file);
  EXPECT_EQ(loaded.robot, path.robot);
  EXPECT_EQ(loaded.robot_file, path.robot_file);
  EXPECT_EQ(loaded.joint_names, path.joint_names);
  ASSERT_EQ(loaded.waypoints.size(), path.waypoints.size());
  for (std::size_t i = 0; i < path.waypoints.size(); ++i)
    EXPECT_EQ(loaded.waypoints[i], path.waypoints[i]) << "JSON keeps every double exactly";
  // The rotation goes through a quaternion: equal to rounding.
  EXPECT_TRUE(loaded.X_WB.isApprox(path.X_WB, 1e-15));
  EXPECT_EQ(loaded.planner, "RRTConnect");
  EXPECT_DOUBLE_EQ(loaded.planning_time_s, 0.0125);
  EXPECT_NEAR(pathLength(loaded), pathLength(path), 1e-15);
  std::filesystem::remove_all(file.parent_path());
}

TEST(PathIo, MalformedFilesAreRejectedWithReasons) {
  const nlohmann::json good = nlohmann::json::parse(pathToJson(samplePath()));
  auto edited = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return j.dump();
  };
  struct Case {
    const char* description;
    std::string text;
    const char* message_part;
  };
  const Case cases[] = {
      {"not JSON", "{\"format\":", "not valid JSON"},
      {"wrong format", edited([](auto& j) { j["format"] = "artisan-world"; }),
       "\"format\" must be \"artisan-path\""},
      {"future version", edited([](auto& j) { j["version"] = 2; }), "unsupported version 2"},
      {"short waypoint", edited([](auto& j) { j["waypoints"][2].erase(0); }),
       "waypoints[2] must have 3 values, got 2"},
      {"string in waypoint", edited([](auto& j) { j["waypoints"][0][0] = "x"; }),
       "waypoints[0][0] must be a number"},
      {"missing joints", edited([](auto& j) { j.erase("joint_names"); }),
       "missing \"joint_names\""},
      {"no waypoints", edited([](auto& j) { j["waypoints"] = nlohmann::json::array(); }),
       "\"waypoints\" must be a non-empty array"},
      {"non-unit quaternion", edited([](auto& j) {
         j["base_pose"]["rotation_wxyz"] = {2.0, 0.0, 0.0, 0.0};
       }),
       "base_pose.rotation_wxyz is not a unit quaternion (norm 2)"},
  };
  for (const Case& c : cases) {
    try {
      pathFromJson(c.text, "test.json");
      ADD_FAILURE() << c.description << ": no exception";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.message_part), std::string::npos)
          << c.description << ": " << message;
      EXPECT_EQ(message.rfind("test.json: ", 0), 0u) << c.description << ": names the source";
    }
  }
}

TEST(PathIo, MissingFileIsNamed) {
  try {
    loadPath("/nonexistent/dir/path.json");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/path.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace artisan::planning
