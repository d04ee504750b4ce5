// End to end: the `artisan` executable runs the whole chain and its outputs agree with the
// ground truth. These run the real binary, as a user would.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/planning/path_io.h"
#include "artisan/twin/world_model.h"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(ARTISAN_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("artisan_e2e_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(Demo, TestbedChainFindsPipesAndPlansAClearPath) {
  const fs::path dir = freshDir("demo_testbed");
  ASSERT_EQ(run("demo --scene testbed --frames 8 --seed 3 -o " + dir.string()), 0);
  for (const char* f : {"world.json", "world.urdf", "world.sdf", "world.mjcf.xml", "report.json",
                        "scans/frame-000.pcd", "scans/frame-007.pcd"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const auto world = artisan::twin::loadWorld(dir / "world.json");
  EXPECT_FALSE(world.primitives.empty());
  std::ifstream in(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  // The testbed's large pipes (8.0 and 13.0 cm) must be found at the Perceptron's 6 cm noise
  // with 8-frame averaging; a found pipe's radius within 2 cm of the truth (the paper's own
  // error was 1.2-1.3 cm).
  constexpr double kRadiusTol_m = 0.02;
  int found_large = 0;
  for (const auto& c : report["cylinders"]) {
    if (!c.contains("radius_m")) continue;
    EXPECT_NEAR(c["radius_m"].get<double>(), c["true_radius_m"].get<double>(), kRadiusTol_m)
        << c.dump();
    if (c["true_radius_m"].get<double>() >= 0.08) ++found_large;
  }
  EXPECT_GE(found_large, 2) << report.dump(2);
  // The plan, when there is one, is checked against the truth: it must not collide.
  ASSERT_EQ(report["plan"]["status"], "solved") << report["plan"].dump();
  EXPECT_TRUE(report["plan"]["truth_collision_free"].get<bool>()) << report["plan"].dump();
  EXPECT_GT(report["plan"]["truth_min_clearance_m"].get<double>(), 0.0);
  const auto path = artisan::planning::loadPath(dir / "path.json");
  EXPECT_GE(path.waypoints.size(), 2u);
}

TEST(Demo, CheckCommandAgreesWithTheDemo) {
  const fs::path dir = freshDir("demo_check");
  ASSERT_EQ(run("demo --scene testbed --frames 4 --seed 5 -o " + dir.string()), 0);
  if (!fs::exists(dir / "path.json")) GTEST_SKIP() << "the demo found no path to check";
  EXPECT_EQ(run("check " + (dir / "path.json").string() + " --truth testbed"), 0);
  // The same path against a different scene (the IODOX cell) is a different question, but it
  // must still be answered: 0 or 2, never a crash.
  const int other = run("check " + (dir / "path.json").string() + " --truth iodox");
  EXPECT_TRUE(other == 0 || other == 2) << other;
}

TEST(Cli, BadInputIsAOneLineErrorAndNoOutput) {
  const fs::path dir = freshDir("bad_input");
  fs::create_directories(dir);
  {
    std::ofstream bad(dir / "bad.pcd");
    bad << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH 4\nHEIGHT 4\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 16\nDATA binary\n";  // no data
  }
  const fs::path out = dir / "world.json";
  EXPECT_EQ(run("model " + (dir / "bad.pcd").string() + " -o " + out.string()), 1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("export " + (dir / "bad.pcd").string() + " --urdf " + (dir / "x.urdf").string()),
            1);
  EXPECT_FALSE(fs::exists(dir / "x.urdf"));
  EXPECT_EQ(run("scan no-such-scene -o " + (dir / "scan").string()), 1);
}

}  // namespace
