#include "artisan/twin/world_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "../test_files.h"
#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

using modeling::CylinderPrimitive;
using modeling::PlanePrimitive;

WorldModel sampleWorld() {
  WorldModel world;
  WorldPrimitive cyl;
  cyl.primitive.id = "cyl-1";
  CylinderPrimitive c;
  c.axis_point_F = {1.0, 2.0, 3.0};
  c.axis_direction_F = Eigen::Vector3d(0.0, 0.6, 0.8);
  c.radius_m = 0.051;
  c.radius_quadric_m = 0.04;
  c.extent_min_m = -0.5;
  c.extent_max_m = 1.25;
  cyl.primitive.shape = c;
  cyl.primitive.fit_rms_m = 0.004;
  cyl.primitive.point_count = 812;
  cyl.primitive.region = 17;
  cyl.primitive.sigma_radius_m = 0.002;
  cyl.source_scans = {"a.pcd"};
  world.primitives.push_back(cyl);
  WorldPrimitive plane;
  plane.primitive.id = "pl-1";
  PlanePrimitive p;
  p.normal_F = {0, 0, 1};
  p.offset_m = 0.25;
  p.boundary_F = {{0, 0, 0.25}, {1, 0, 0.25}, {1, 1, 0.25}};
  plane.primitive.shape = p;
  plane.status = Status::kAccepted;
  world.primitives.push_back(plane);
  return world;
}

TEST(WorldModel, RoundTripsThroughJson) {
  const WorldModel world = sampleWorld();
  const WorldModel back = worldFromJsonString(worldToJsonString(world), "mem.json");
  ASSERT_EQ(back.primitives.size(), 2u);
  const auto& c = std::get<CylinderPrimitive>(back.primitives[0].primitive.shape);
  constexpr double kTol = 1e-12;  // JSON keeps doubles to round-trip precision
  EXPECT_NEAR(c.radius_m, 0.051, kTol);
  EXPECT_NEAR(c.radius_quadric_m, 0.04, kTol);
  EXPECT_NEAR((c.axis_direction_F - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0.0, kTol);
  EXPECT_NEAR(c.extent_max_m, 1.25, kTol);
  EXPECT_EQ(back.primitives[0].primitive.point_count, 812u);
  EXPECT_EQ(back.primitives[0].primitive.region, 17);
  EXPECT_EQ(back.primitives[0].source_scans, std::vector<std::string>{"a.pcd"});
  EXPECT_NEAR(back.primitives[0].primitive.sigma_radius_m, 0.002, kTol);
  EXPECT_TRUE(std::isnan(back.primitives[0].primitive.sigma_axis_rad));  // unknown stays unknown
  EXPECT_EQ(back.primitives[1].status, Status::kAccepted);
  const auto& p = std::get<PlanePrimitive>(back.primitives[1].primitive.shape);
  EXPECT_EQ(p.boundary_F.size(), 3u);
  EXPECT_NEAR(p.offset_m, 0.25, kTol);
}

TEST(WorldModel, PipeJointsRoundTripAndAreFoundByConnectPipes) {
  WorldModel world = sampleWorld();  // cyl-3 along (0, 0.6, 0.8) and a plane
  // A second piece of cyl-3's pipe beyond a 10 cm gap: connectPipes finds one inline joint.
  WorldPrimitive next = world.primitives[0];
  next.primitive.id = "cyl-4";
  auto& c = std::get<CylinderPrimitive>(next.primitive.shape);
  c.extent_min_m = 1.35;
  c.extent_max_m = 2.5;
  world.primitives.push_back(next);
  connectPipes(world);
  ASSERT_EQ(world.joints.size(), 1u);
  EXPECT_EQ(world.joints[0].kind, modeling::PipeJointKind::kInline);
  const WorldModel back = worldFromJsonString(worldToJsonString(world), "mem.json");
  ASSERT_EQ(back.joints.size(), 1u);
  EXPECT_EQ(back.joints[0].a, world.joints[0].a);
  EXPECT_EQ(back.joints[0].b, "cyl-4");
  EXPECT_EQ(back.joints[0].kind, modeling::PipeJointKind::kInline);
  EXPECT_NEAR((back.joints[0].p_F - world.joints[0].p_F).norm(), 0.0, 1e-12);
  // A world without joints writes no "joints" key (files stay as before).
  EXPECT_EQ(worldToJsonString(sampleWorld()).find("joints"), std::string::npos);
  EXPECT_EQ(worldToJsonString(sampleWorld()).find("valves"), std::string::npos);
}

TEST(WorldModel, ValvesRoundTripAndAreFoundByConnectPipes) {
  WorldModel world = sampleWorld();  // cyl-1 along (0, 0.6, 0.8) and a plane
  // A copy: the push_backs below reallocate world.primitives.
  const CylinderPrimitive c = std::get<CylinderPrimitive>(world.primitives[0].primitive.shape);
  // A valve body just beyond cyl-1's far end, a second pipe beyond it.
  const Eigen::Vector3d a = c.axis_direction_F.normalized();
  const Eigen::Vector3d centre = c.axis_point_F + (c.extent_max_m + 0.15) * a;
  WorldPrimitive body;
  body.primitive.id = "sph-1";
  body.primitive.shape = modeling::SpherePrimitive{centre, 0.13};
  world.primitives.push_back(body);
  WorldPrimitive next = world.primitives[0];
  next.primitive.id = "cyl-4";
  auto& n = std::get<CylinderPrimitive>(next.primitive.shape);
  n.extent_min_m = c.extent_max_m + 0.3;
  n.extent_max_m = c.extent_max_m + 1.0;
  world.primitives.push_back(next);
  connectPipes(world);
  ASSERT_EQ(world.valves.size(), 1u);
  EXPECT_EQ(world.valves[0].body, "sph-1");
  EXPECT_EQ(world.valves[0].pipes, (std::vector<std::string>{"cyl-1", "cyl-4"}));
  const WorldModel back = worldFromJsonString(worldToJsonString(world), "mem.json");
  ASSERT_EQ(back.valves.size(), 1u);
  EXPECT_EQ(back.valves[0].body, "sph-1");
  EXPECT_EQ(back.valves[0].pipes, world.valves[0].pipes);
  EXPECT_TRUE(back.valves[0].parts.empty());
  EXPECT_NEAR((back.valves[0].p_F - centre).norm(), 0.0, 1e-12);
  // A valve naming a plane as its body, or no pipe, is refused with the place named.
  std::string text = worldToJsonString(world);
  const std::string bad_body =
      std::regex_replace(text, std::regex("\"body\": \"sph-1\""), "\"body\": \"pl-1\"");
  ASSERT_NE(bad_body, text);
  try {
    worldFromJsonString(bad_body, "v.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("valves[0].body"), std::string::npos) << e.what();
  }
}

TEST(WorldModel, SaveAndLoadFile) {
  const auto path = test_files::scratchDir("world_model", "round_trip") / "world.json";
  saveWorld(sampleWorld(), path);
  EXPECT_EQ(loadWorld(path).primitives.size(), 2u);
}

struct BadCase {
  const char* description;
  const char* json;
  const char* expected_message_part;
};

TEST(WorldModel, RejectsBadInputWithAClearMessage) {
  const BadCase cases[] = {
      {"not json", "{\"format\":", "not valid JSON"},
      {"wrong format", R"({"format":"x","version":1,"primitives":[]})", "artisan-world"},
      {"newer version", R"({"format":"artisan-world","version":7,"primitives":[]})",
       "newer than this artisan reads"},
      {"unknown top key", R"({"format":"artisan-world","version":1,"primitives":[],"colour":1})",
       "unknown key 'colour'"},
      {"wrong units", R"({"format":"artisan-world","version":1,"units":"mm","primitives":[]})",
       "units"},
      {"negative radius",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"c","type":"cylinder",
        "radius":-1,"axis":{"point":[0,0,0],"direction":[0,0,1]},"extent":[0,1]}]})",
       "radius must be > 0"},
      {"non-unit axis",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"c","type":"cylinder",
        "radius":1,"axis":{"point":[0,0,0],"direction":[0,0,2]},"extent":[0,1]}]})",
       "unit vector"},
      {"unknown type",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"c","type":"torus"}]})",
       "unknown primitive type 'torus'"},
      {"missing offset",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"p","type":"plane",
        "normal":[0,0,1]}]})",
       "missing key 'offset'"},
      {"string for a number",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"p","type":"plane",
        "normal":[0,0,1],"offset":"1"}]})",
       "expected a number"},
      {"bad status",
       R"({"format":"artisan-world","version":1,"primitives":[{"id":"p","type":"plane",
        "normal":[0,0,1],"offset":1,"status":"maybe"}]})",
       "unknown status"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.description);
    try {
      worldFromJsonString(c.json, "bad.json");
      ADD_FAILURE() << "no error for: " << c.description;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
      EXPECT_NE(message.find(c.expected_message_part), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
  }
}

TEST(WorldModel, MissingFileNamesThePath) {
  try {
    loadWorld("/nonexistent/world.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace artisan::twin
