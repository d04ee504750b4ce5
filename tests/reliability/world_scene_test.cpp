// Hostile world files (twin/world_model.h) and scene files (scenes/scene_file.h) through their
// public parsers: only artisan::Error comes out, with the file and the problem in one line.
#include <gtest/gtest.h>

#include <string>

#include "artisan/common/error.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/world_model.h"
#include "hostile.h"

namespace artisan::reliability {
namespace {

const std::string kCylinder =
    R"({"id":"cyl-1","type":"cylinder","radius":0.05,"axis":{"point":[0,0,0],)"
    R"("direction":[0,0,1]},"extent":[0,1]})";

std::string world(const std::string& primitives, const std::string& version = "1") {
  return R"({"format":"artisan-world","version":)" + version + R"(,"primitives":[)" + primitives +
         "]}";
}

struct BadText {
  const char* description;
  std::string text;
  const char* message;
};

/// Each text is refused by the world reader with one short line "w.json: ..." naming its
/// problem.
template <std::size_t N>
void expectWorldErrors(const BadText (&cases)[N]) {
  for (const BadText& c : cases) {
    SCOPED_TRACE(c.description);
    try {
      (void)twin::worldFromJsonString(c.text, "w.json");
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("w.json: ", 0), 0u) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_LT(what.size(), 400u) << what;
    }
  }
}

TEST(HostileWorld, MalformedWorldFilesAreOneLineErrors) {
  std::string deep(100000, '[');
  const BadText cases[] = {
      {"empty", "", "not valid JSON"},
      {"truncated", world(kCylinder).substr(0, 60), "not valid JSON"},
      {"not an object", "[1,2,3]", "expected a JSON object"},
      {"wrong format", R"({"format":"artisan-scene","version":1,"primitives":[]})", "format"},
      {"newer version", world("", "2"), "newer than this artisan reads"},
      {"version wrapping to 1 as int", world("", "4294967297"), "newer than this artisan reads"},
      {"version 2^64-1", world("", "18446744073709551615"), "newer than this artisan reads"},
      {"version 0", world("", "0"), "unknown version"},
      {"fractional version", world("", "1.5"), "expected an integer"},
      {"unknown top-level key", R"({"format":"artisan-world","version":1,"primitives":[],"x":1})",
       "unknown key 'x'"},
      {"zero radius",
       world(R"({"id":"c","type":"cylinder","radius":0,"axis":{"point":[0,0,0],)"
             R"("direction":[0,0,1]},"extent":[0,1]})"),
       "radius must be > 0"},
      {"radius overflowing a double",
       world(R"({"id":"c","type":"cylinder","radius":1e999,"axis":{"point":[0,0,0],)"
             R"("direction":[0,0,1]},"extent":[0,1]})"),
       "not valid JSON"},
      {"radius as a string",
       world(R"({"id":"c","type":"cylinder","radius":"5cm","axis":{"point":[0,0,0],)"
             R"("direction":[0,0,1]},"extent":[0,1]})"),
       "expected a number"},
      {"zero axis",
       world(R"({"id":"c","type":"cylinder","radius":1,"axis":{"point":[0,0,0],)"
             R"("direction":[0,0,0]},"extent":[0,1]})"),
       "unit vector"},
      {"inverted extent",
       world(R"({"id":"c","type":"cylinder","radius":1,"axis":{"point":[0,0,0],)"
             R"("direction":[0,0,1]},"extent":[1,0]})"),
       "t1 < t0"},
      {"two-element point",
       world(R"({"id":"c","type":"cylinder","radius":1,"axis":{"point":[0,0],)"
             R"("direction":[0,0,1]},"extent":[0,1]})"),
       "expected [x, y, z]"},
      {"unknown primitive key",
       world(R"({"id":"p","type":"plane","normal":[0,0,1],"offset":0,)"
             R"("colour":"red"})"),
       "unknown key 'colour'"},
      {"unknown type", world(R"({"id":"s","type":"torus"})"), "unknown primitive type"},
      {"negative points",
       world(R"({"id":"p","type":"plane","normal":[0,0,1],"offset":0,)"
             R"("points":-5})"),
       "expected a count"},
      {"region past int",
       world(R"({"id":"p","type":"plane","normal":[0,0,1],"offset":0,)"
             R"("source":{"region":99999999999}})"),
       "region label out of range"},
      {"deeply nested value", world(R"({"id":"c","type":"cylinder","radius":)" + deep), "JSON"},
      {"nested array as a number",
       world(R"({"id":"c","type":"cylinder","radius":)" + std::string(5000, '[') +
             std::string(5000, ']') + R"(,"axis":{}})"),
       "expected a number, got an array of 1"},
  };
  expectWorldErrors(cases);
}

TEST(HostileWorld, MissingWorldFileNamesIt) {
  const fs::path file = scratchDir("missing_world") / "world.json";
  try {
    (void)twin::loadWorld(file);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

// A plane whose boundary is collinear (or missing) has no area: the collision world refuses it
// instead of building a zero-size box.
TEST(HostileWorld, DegeneratePlaneBoundaryIsBadInputForTheCollisionWorld) {
  const std::string collinear = world(R"({"id":"p","type":"plane","normal":[0,0,1],"offset":0,)"
                                      R"("boundary":[[0,0,0],[1,0,0],[2,0,0]]})");
  const std::string none = world(R"({"id":"p","type":"plane","normal":[0,0,1],"offset":0})");
  for (const std::string& text : {collinear, none}) {
    const twin::WorldModel model = twin::worldFromJsonString(text, "w.json");
    EXPECT_THROW((void)twin::buildCollisionWorld(model, {}), Error) << text;
  }
}

TEST(HostileScene, MalformedScenesAreOneLineErrorsWithALocation) {
  const std::string head = "format: artisan-scene\nversion: 1\n";
  const BadText cases[] = {
      {"empty", "", "must be a YAML mapping"},
      {"YAML syntax", head + "objects: [\n", "YAML syntax error"},
      {"unknown top-level key", head + "colour: red\n", "unknown key 'colour'"},
      {"unknown object key",
       head + "objects:\n  - {name: a, shape: {type: sphere, radius: 1}, colour: red}\n",
       "unknown key 'colour'"},
      {"newer version", "format: artisan-scene\nversion: 2\n", "newer than this artisan reads"},
      {"zero radius",
       head + "objects:\n  - {name: a, shape: {type: cylinder, radius: 0, length: 1}}\n",
       "radius must be > 0"},
      {"NaN radius", head + "objects:\n  - {name: a, shape: {type: sphere, radius: .nan}}\n",
       "must be finite"},
      {"infinite length",
       head + "objects:\n  - {name: a, shape: {type: cylinder, radius: 1, length: .inf}}\n",
       "must be finite"},
      {"unknown unit",
       head + "objects:\n  - {name: a, shape: {type: sphere, radius: {furlong: 1}}}\n",
       "unknown unit"},
      {"zero axis",
       head +
           "objects:\n  - {name: a, pose: {z_axis: [0, 0, 0]}, shape: {type: sphere, radius: 1}}\n",
       "zero vector"},
      {"duplicate names",
       head + "objects:\n  - {name: a, shape: {type: sphere, radius: 1}}\n"
              "  - {name: a, shape: {type: sphere, radius: 1}}\n",
       "duplicate object name"},
      {"missing mesh", head + "objects:\n  - {name: a, shape: {type: mesh, path: nope.obj}}\n",
       "does not exist"},
      {"look_at the sensor itself",
       head + "sensor_poses:\n  - {name: s, xyz: [1, 2, 3], look_at: [1, 2, 3]}\n", "look_at"},
  };
  for (const BadText& c : cases) {
    SCOPED_TRACE(c.description);
    try {
      (void)scenes::parseScene(c.text, "/nonexistent/s.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("/nonexistent/s.yaml", 0), 0u) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// A scalar where a mapping is expected makes yaml-cpp throw BadSubscript from node[key]; it is
// caught and rethrown as artisan::Error with the location.
TEST(HostileScene, ScalarWhereAMappingIsExpectedIsAnError) {
  const std::string head = "format: artisan-scene\nversion: 1\n";
  for (const std::string& text :
       {head + "objects:\n  - {name: a, shape: sphere}\n",
        head + "objects:\n  - {name: a, pose: 5, shape: {type: sphere, radius: 1}}\n",
        head + "sensor_poses:\n  - front\n", head + "materials:\n  m: 0.5\n"}) {
    SCOPED_TRACE(text);
    EXPECT_THROW((void)scenes::parseScene(text, "/nonexistent/s.yaml"), Error);
  }
}

// Scenes past the size limits (scenes::SceneLimits) are refused before the scanner sees them.
TEST(HostileScene, ScenesPastTheSizeLimitsAreRefused) {
  std::string text = "format: artisan-scene\nversion: 1\nobjects:\n";
  for (int i = 0; i < 5; ++i)
    text += "  - {name: s" + std::to_string(i) + ", shape: {type: sphere, radius: 1}}\n";
  EXPECT_EQ(scenes::parseScene(text, "/nonexistent/s.yaml").objects.size(), 5u);
  const auto expectRefused = [&](const scenes::SceneLimits& limits, const std::string& message) {
    try {
      (void)scenes::parseScene(text, "/nonexistent/s.yaml", limits);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("/nonexistent/s.yaml: ", 0), 0u) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what;
    }
  };
  scenes::SceneLimits few_objects;
  few_objects.max_objects = 4;
  expectRefused(few_objects, "5 objects, over the limit of 4");
  scenes::SceneLimits small_file;
  small_file.max_file_bytes = 100;
  expectRefused(small_file, "over the limit of 100 bytes");
  // The file is measured before it is read.
  const fs::path dir = scratchDir("scene_limits");
  // Mesh triangles count over every mesh object: a square of 2 triangles, twice.
  writeBytes(dir / "square.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const std::string meshes =
      "format: artisan-scene\nversion: 1\nobjects:\n"
      "  - {name: a, shape: {type: mesh, path: square.obj}}\n"
      "  - {name: b, shape: {type: mesh, path: square.obj}}\n";
  writeBytes(dir / "meshes.yaml", meshes);
  scenes::SceneLimits few_triangles;
  few_triangles.max_mesh_triangles = 3;
  EXPECT_EQ(scenes::loadScene(dir / "meshes.yaml").objects.size(), 2u);
  try {
    (void)scenes::loadScene(dir / "meshes.yaml", few_triangles);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("4 mesh triangles, over the limit of 3"),
              std::string::npos)
        << e.what();
  }
  writeBytes(dir / "big.yaml", text);
  try {
    (void)scenes::loadScene(dir / "big.yaml", small_file);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("big.yaml: scene file of"), std::string::npos) << e.what();
  }
}

// Pipe joints ("joints", twin/world_model.h) must name two different cylinders of the world,
// a known kind and a finite point.
TEST(HostileWorld, BadPipeJointsAreOneLineErrors) {
  const std::string two =
      kCylinder + "," +
      R"({"id":"cyl-2","type":"cylinder","radius":0.05,"axis":{"point":[0,0,2],)"
      R"("direction":[0,0,1]},"extent":[0,1]},)"
      R"({"id":"pl-1","type":"plane","normal":[0,0,1],"offset":0})";
  const auto withJoints = [&](const std::string& joints) {
    return R"({"format":"artisan-world","version":1,"primitives":[)" + two + R"(],"joints":)" +
           joints + "}";
  };
  EXPECT_EQ(
      twin::worldFromJsonString(
          withJoints(R"([{"a":"cyl-1","b":"cyl-2","kind":"inline","point":[0,0,1.5]}])"), "w.json")
          .joints.size(),
      1u);
  const BadText cases[] = {
      {"not an array", withJoints(R"({"a":"cyl-1"})"), "joints: expected an array"},
      {"missing cylinder",
       withJoints(R"([{"a":"cyl-1","b":"cyl-9","kind":"tee","point":[0,0,0]}])"),
       "\"cyl-9\" is not a cylinder of this world"},
      {"a plane", withJoints(R"([{"a":"pl-1","b":"cyl-2","kind":"tee","point":[0,0,0]}])"),
       "is not a cylinder"},
      {"itself", withJoints(R"([{"a":"cyl-1","b":"cyl-1","kind":"inline","point":[0,0,0]}])"),
       "joined to itself"},
      {"unknown kind", withJoints(R"([{"a":"cyl-1","b":"cyl-2","kind":"weld","point":[0,0,0]}])"),
       "expected inline, elbow or tee"},
      {"non-finite point",
       withJoints(R"([{"a":"cyl-1","b":"cyl-2","kind":"inline","point":[0,"x",0]}])"),
       "expected a number"},
      {"unknown key",
       withJoints(R"([{"a":"cyl-1","b":"cyl-2","kind":"inline","point":[0,0,0],"r":1}])"),
       "unknown key 'r'"},
      {"id not a string", withJoints(R"([{"a":7,"b":"cyl-2","kind":"inline","point":[0,0,0]}])"),
       "expected a primitive id"},
  };
  expectWorldErrors(cases);
}

}  // namespace
}  // namespace artisan::reliability
