// Hostile input through the `artisan` binary, where the command line is the interface: a
// one-line "artisan: error: FILE: problem", exit code 1, and no output file (not even a
// temporary one); an unreachable goal is exit code 2.
#include <gtest/gtest.h>

#include <string>

#include "artisan/common/pcd_io.h"
#include "artisan/common/ply_io.h"
#include "artisan/twin/world_model.h"
#include "hostile.h"

namespace artisan::reliability {
namespace {

TEST(HostileCli, ModelRefusesBadScansAndWritesNothing) {
  const fs::path dir = scratchDir("cli_model");
  const fs::path truncated = dir / "truncated.pcd";
  writeBytes(truncated, pcdHeader("4", "4", "binary") + std::string(20, '\0'));
  const fs::path absurd = dir / "absurd.pcd";
  writeBytes(absurd, pcdHeader("1000000", "1000000", "binary"));
  const fs::path out = dir / "out";
  fs::create_directories(out);
  struct Case {
    const char* description;
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"truncated scan", truncated.string(), truncated.string() + ": truncated data"},
      {"10^12-point header", absurd.string(), absurd.string() + ": absurd size"},
      {"missing scan", (dir / "nope.pcd").string(), "nope.pcd"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    expectBadInput(runCli("model " + c.args + " -o " + (out / "world.json").string(), dir),
                   c.message);
    EXPECT_TRUE(listFiles(out).empty());
  }
}

TEST(HostileCli, ModelRoiOutsideTheImageIsAClearError) {
  const fs::path dir = scratchDir("cli_roi");
  writePcd(dir / "wall.pcd", wallScan(32, 0.01, 7));
  const fs::path out = dir / "out";
  fs::create_directories(out);
  for (const char* roi :
       {"0,0,33,32", "40,40,50,50", "-1,0,10,10", "5,5,5,9", "a,b,c,d", "0,0,10"}) {
    SCOPED_TRACE(roi);
    const CliResult r = runCli("model " + (dir / "wall.pcd").string() + " --roi " + roi + " -o " +
                                   (out / "w.json").string(),
                               dir);
    EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
    EXPECT_TRUE(r.stderr_text.find("--roi") != std::string::npos ||
                r.stderr_text.find("region of interest") != std::string::npos)
        << r.stderr_text;
    EXPECT_TRUE(listFiles(out).empty());
  }
}

// --roi values past any image size are refused before the cast to int (1e10 once became
// INT_MIN, which means "to the edge", and the model ran on the whole image).
TEST(HostileCli, ModelRoiPastIntIsAnError) {
  const fs::path dir = scratchDir("cli_roi_big");
  writePcd(dir / "wall.pcd", wallScan(32, 0.01, 7));
  const CliResult r = runCli(
      "model " + (dir / "wall.pcd").string() + " --roi 0,0,1e10,32 -o " + (dir / "w.json").string(),
      dir);
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "w.json"));
}

TEST(HostileCli, ModelOfAnAllDropoutScanWritesAnEmptyWorld) {
  const fs::path dir = scratchDir("cli_dropout");
  writePcd(dir / "dark.pcd", OrganizedScan::empty(32, 32));
  const CliResult r =
      runCli("model " + (dir / "dark.pcd").string() + " -o " + (dir / "w.json").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(twin::loadWorld(dir / "w.json").primitives.empty());
}

TEST(HostileCli, UnwritableOutputIsAnErrorAndLeavesNoTemporary) {
  const fs::path dir = scratchDir("cli_unwritable");
  writePcd(dir / "wall.pcd", wallScan(32, 0.01, 8));
  const fs::path missing = dir / "no-such-dir" / "w.json";
  expectBadInput(runCli("model " + (dir / "wall.pcd").string() + " -o " + missing.string(), dir),
                 missing.string());
  // The output path is an existing directory: rename fails, the temporary is removed.
  fs::create_directories(dir / "taken");
  expectBadInput(
      runCli("model " + (dir / "wall.pcd").string() + " -o " + (dir / "taken").string(), dir),
      (dir / "taken").string());
  const auto files = listFiles(dir);
  EXPECT_EQ(files, std::vector<std::string>{"wall.pcd"});
}

TEST(HostileCli, WorldFromANewerVersionIsRefused) {
  const fs::path dir = scratchDir("cli_newer");
  writeBytes(dir / "w.json", R"({"format":"artisan-world","version":7,"primitives":[]})");
  expectBadInput(
      runCli("export " + (dir / "w.json").string() + " --urdf " + (dir / "w.urdf").string(), dir),
      "newer than this artisan reads");
  EXPECT_FALSE(fs::exists(dir / "w.urdf"));
}

TEST(HostileCli, UnreachableGoalIsExitTwoWithAReasonAndNoPathFile) {
  const fs::path dir = scratchDir("cli_unreachable");
  writeBytes(dir / "w.json", kWallAcrossThePlanarArmWorld);
  const std::string args = "plan " + (dir / "w.json").string() + " --robot " +
                           std::string(ARTISAN_SOURCE_DIR) +
                           "/robots/planar3.urdf --start=-1,0,0 --goal 1,0,0 --timeout 0.5 -o " +
                           (dir / "path.json").string();
  const CliResult r = runCli(args, dir);
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "path.json"));
}

// Other scanners from the command line: image size, field of view and range window.
TEST(HostileCli, ScanTakesAnotherScannersGeometry) {
  const fs::path dir = scratchDir("cli_scanner");
  const CliResult r =
      runCli("scan testbed --ideal --resolution 64,48 --fov 90,45 --range 1,30 -o " +
                 (dir / "out").string(),
             dir);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const OrganizedScan scan = readPcd(dir / "out" / "frame-000.pcd");
  EXPECT_EQ(scan.width, 64);
  EXPECT_EQ(scan.height, 48);
  EXPECT_GT(scan.countValid(), 0u);
  for (const char* bad : {"--resolution 0,10", "--resolution 10.5,10", "--resolution 64",
                          "--fov 400,10", "--fov 0,10", "--range 30,2", "--range=-1,nan"}) {
    SCOPED_TRACE(bad);
    const fs::path out = dir / "bad";
    const CliResult b = runCli(std::string("scan testbed ") + bad + " -o " + out.string(), dir);
    EXPECT_EQ(b.exit_code, 1) << b.stderr_text;
    EXPECT_EQ(b.stderr_text.rfind("artisan: error: ", 0), 0u) << b.stderr_text;
    EXPECT_FALSE(fs::exists(out / "frame-000.pcd"));
  }
}

// Points from a cloud are obstacles: an empty world with a wall of points between start and
// goal has no path; without the cloud it has one; a bad cloud is bad input.
TEST(HostileCli, PlanTakesObstaclePointsFromACloud) {
  const fs::path dir = scratchDir("cli_cloud");
  writeBytes(dir / "w.json", R"({"format":"artisan-world","version":1,"primitives":[]})");
  std::vector<Eigen::Vector3d> wall;
  for (double x = 0.1; x <= 3.0; x += 0.04)
    for (double z = -1.0; z <= 1.0; z += 0.04) wall.emplace_back(x, 0.0, z);
  writePly(dir / "wall.ply", wall);
  const std::string plan = "plan " + (dir / "w.json").string() + " --robot " +
                           std::string(ARTISAN_SOURCE_DIR) +
                           "/robots/planar3.urdf --start=-1,0,0 --goal 1,0,0 --timeout 0.5 -o " +
                           (dir / "path.json").string();
  const CliResult free = runCli(plan, dir);
  EXPECT_EQ(free.exit_code, 0) << free.stderr_text;
  EXPECT_TRUE(fs::exists(dir / "path.json"));
  fs::remove(dir / "path.json");
  const CliResult blocked = runCli(plan + " --obstacle-points " + (dir / "wall.ply").string(), dir);
  EXPECT_EQ(blocked.exit_code, 2) << blocked.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "path.json"));
  writeBytes(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 5\nend_header\n");
  expectBadInput(runCli(plan + " --obstacle-points " + (dir / "bad.ply").string(), dir),
                 (dir / "bad.ply").string());
  EXPECT_FALSE(fs::exists(dir / "path.json"));
}

// `plan --observed SCAN...`: the scans are read as `model` reads them; a bad one, or one with no
// return at all (nothing observed), is exit 1 naming the file and no path file.
TEST(HostileCli, PlanObservedSpaceFromBadScansIsAClearError) {
  const fs::path dir = scratchDir("cli_observed");
  writeBytes(dir / "w.json", R"({"format":"artisan-world","version":1,"primitives":[]})");
  const fs::path truncated = dir / "truncated.pcd";
  writeBytes(truncated, pcdHeader("4", "4", "binary") + std::string(20, '\0'));
  const fs::path dark = dir / "dark.pcd";
  writePcd(dark, OrganizedScan::empty(32, 32));
  const std::string plan = "plan " + (dir / "w.json").string() + " --robot " +
                           std::string(ARTISAN_SOURCE_DIR) +
                           "/robots/planar3.urdf --start=-1,0,0 --goal 1,0,0 --timeout 0.5 -o " +
                           (dir / "path.json").string() + " --observed ";
  expectBadInput(runCli(plan + truncated.string(), dir), truncated.string() + ": truncated data");
  EXPECT_FALSE(fs::exists(dir / "path.json"));
  const CliResult r = runCli(plan + dark.string(), dir);
  expectBadInput(r, dark.string());
  EXPECT_NE(r.stderr_text.find("no return"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "path.json"));
}

}  // namespace
}  // namespace artisan::reliability
