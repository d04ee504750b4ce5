#include "artisan/store/store.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <regex>
#include <thread>

#include "artisan/common/error.h"
#include "store_helpers.h"

namespace artisan::store {
namespace {

using namespace artisan::store::testing;
using modeling::CylinderPrimitive;
using modeling::PlanePrimitive;
using modeling::QuadricPrimitive;
using twin::Status;

/// The message of the artisan::Error `call` throws ("" and a test failure when it throws none).
std::string errorOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an artisan::Error: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return "";
}

/// One line, starting with the store file's name, containing `problem`.
void expectStoreError(const std::string& message, const fs::path& file,
                      const std::string& problem) {
  EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(problem), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// A JSON round trip keeps doubles to round-trip precision; the reader renormalises unit
// vectors and sigma_axis goes through degrees, which can move the last bit or two.
constexpr double kTol = 1e-15;

void expectSamePrimitive(const twin::WorldPrimitive& a, const twin::WorldPrimitive& b) {
  SCOPED_TRACE(a.primitive.id);
  EXPECT_EQ(a.primitive.id, b.primitive.id);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.source_scans, b.source_scans);
  EXPECT_EQ(a.primitive.point_count, b.primitive.point_count);
  EXPECT_EQ(a.primitive.region, b.primitive.region);
  EXPECT_EQ(a.primitive.fit_rms_m, b.primitive.fit_rms_m);
  const auto same = [](double x, double y) {
    if (std::isnan(x) || std::isnan(y)) {
      EXPECT_EQ(std::isnan(x), std::isnan(y));  // unknown stays unknown
    } else {
      EXPECT_NEAR(x, y, kTol);
    }
  };
  same(a.primitive.sigma_radius_m, b.primitive.sigma_radius_m);
  same(a.primitive.sigma_axis_rad, b.primitive.sigma_axis_rad);
  same(a.primitive.sigma_position_m, b.primitive.sigma_position_m);
  ASSERT_EQ(a.primitive.shape.index(), b.primitive.shape.index());
  if (const auto* ca = std::get_if<CylinderPrimitive>(&a.primitive.shape)) {
    const auto& cb = std::get<CylinderPrimitive>(b.primitive.shape);
    EXPECT_EQ(ca->axis_point_F, cb.axis_point_F);
    EXPECT_NEAR((ca->axis_direction_F - cb.axis_direction_F).norm(), 0.0, kTol);
    EXPECT_EQ(ca->radius_m, cb.radius_m);
    same(ca->radius_quadric_m, cb.radius_quadric_m);
    EXPECT_EQ(ca->extent_min_m, cb.extent_min_m);
    EXPECT_EQ(ca->extent_max_m, cb.extent_max_m);
  } else if (const auto* pa = std::get_if<PlanePrimitive>(&a.primitive.shape)) {
    const auto& pb = std::get<PlanePrimitive>(b.primitive.shape);
    EXPECT_NEAR((pa->normal_F - pb.normal_F).norm(), 0.0, kTol);
    EXPECT_EQ(pa->offset_m, pb.offset_m);
    EXPECT_EQ(pa->boundary_F, pb.boundary_F);
  } else {
    EXPECT_EQ(std::get<QuadricPrimitive>(a.primitive.shape).coefficients,
              std::get<QuadricPrimitive>(b.primitive.shape).coefficients);
  }
}

void expectSameWorld(const twin::WorldModel& a, const twin::WorldModel& b) {
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (std::size_t i = 0; i < a.primitives.size(); ++i) {
    expectSamePrimitive(a.primitives[i], b.primitives[i]);
  }
}

/// A new store at dir/cell.db holding sampleWorld() as world 1.
fs::path storeWithSample(const fs::path& dir) {
  const fs::path file = dir / "cell.db";
  Store s = Store::open(file, OpenMode::kCreateIfMissing);
  EXPECT_EQ(s.importWorld(sampleWorld(), "sample", "mem"), 1);
  return file;
}

TEST(Store, RoundTripGivesBackTheWorld) {
  const fs::path dir = scratchDir("round_trip");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  const twin::WorldModel world = sampleWorld();
  const std::int64_t id = s.importWorld(world, "sample", "/data/world.json");
  const twin::WorldModel back = s.loadWorld(id);
  expectSameWorld(world, back);
  // And exactly what a world file would give: the same text after one more round trip.
  const twin::WorldModel via_file =
      twin::worldFromJsonString(twin::worldToJsonString(world), "mem.json");
  EXPECT_EQ(twin::worldToJsonString(back), twin::worldToJsonString(via_file));
  // The world as imported is kept verbatim.
  RawDb raw(dir / "cell.db");
  EXPECT_EQ(raw.rows("SELECT world_json FROM worlds WHERE id = 1"),
            twin::worldToJsonString(world) + "\n");
  // Empty worlds round-trip too.
  EXPECT_TRUE(s.loadWorld(s.importWorld(twin::WorldModel{}, "empty", "")).primitives.empty());
}

// Spheres and boxes (issue 6) go through the store like every other primitive type.
TEST(Store, SpheresAndBoxesRoundTripAndTakeDecisions) {
  const fs::path dir = scratchDir("shapes");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  twin::WorldModel world;
  twin::WorldPrimitive sphere;
  sphere.primitive.id = "sph-1";
  sphere.primitive.shape = modeling::SpherePrimitive{Eigen::Vector3d(5, 0.2, 1), 0.25};
  sphere.primitive.sigma_radius_m = 0.001;
  world.primitives.push_back(sphere);
  twin::WorldPrimitive box;
  box.primitive.id = "box-1";
  modeling::BoxPrimitive b;
  b.X_FB.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.X_FB.translation() = Eigen::Vector3d(4, -1, 0.25);
  b.size_m = Eigen::Vector3d(0.6, 0.4, 0.5);
  b.face_ids = {"pl-2", "pl-5", "pl-6"};
  b.face_regions = {2, 5, 6};
  box.primitive.shape = b;
  world.primitives.push_back(box);
  const std::int64_t id = s.importWorld(world, "shapes", "mem");
  s.recordDecision(id, "box-1", twin::Status::kAccepted, "matches the drawing", "ann");
  const twin::WorldModel back = s.loadWorld(id);
  ASSERT_EQ(back.primitives.size(), 2u);
  EXPECT_TRUE(
      std::holds_alternative<modeling::SpherePrimitive>(back.primitives[0].primitive.shape));
  const auto& bb = std::get<modeling::BoxPrimitive>(back.primitives[1].primitive.shape);
  EXPECT_NEAR((bb.X_FB.matrix() - b.X_FB.matrix()).norm(), 0.0, 1e-12);
  EXPECT_EQ(bb.face_ids, b.face_ids);
  EXPECT_EQ(back.primitives[1].status, twin::Status::kAccepted);
  EXPECT_EQ(back.primitives[0].status, twin::Status::kCandidate);
  // A store of schema version 1 (before spheres and boxes) refuses them with a clear error,
  // and keeps working for the other types.
  {
    RawDb raw(dir / "cell.db");
    raw.exec("UPDATE artisan_meta SET value = '1' WHERE key = 'schema_version'");
  }
  Store old = Store::open(dir / "cell.db", OpenMode::kReadWrite);
  try {
    old.importWorld(world, "shapes", "mem");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "a store of schema version 1 cannot hold sphere primitives (sph-1)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(old.listWorlds().size(), 1u);
  EXPECT_EQ(old.loadWorld(id).primitives.size(), 2u);
}

// Torus segments (schema version 3) go through the store; a version-2 store refuses them.
TEST(Store, TorusSegmentsNeedSchemaVersionThree) {
  const fs::path dir = scratchDir("torus");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  twin::WorldModel world = sampleWorld();
  twin::WorldPrimitive elbow;
  elbow.primitive.id = "tor-1";
  modeling::TorusSegmentPrimitive t;
  t.X_FT.translation() = Eigen::Vector3d(5, 0.3, 0.9);
  t.X_FT.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.major_radius_m = 0.25;
  t.minor_radius_m = 0.1;
  t.sweep_rad = M_PI / 2;
  t.joins = {"cyl-1", "cyl-2"};
  elbow.primitive.shape = t;
  world.primitives.push_back(elbow);
  const std::int64_t id = s.importWorld(world, "elbow", "mem");
  s.recordDecision(id, "tor-1", twin::Status::kAccepted, "seen on site", "ann");
  const twin::WorldModel back = s.loadWorld(id);
  const auto& tb =
      std::get<modeling::TorusSegmentPrimitive>(back.primitives.back().primitive.shape);
  EXPECT_NEAR((tb.X_FT.matrix() - t.X_FT.matrix()).norm(), 0.0, 1e-12);
  EXPECT_EQ(tb.joins, t.joins);
  EXPECT_EQ(back.primitives.back().status, twin::Status::kAccepted);
  {
    RawDb raw(dir / "cell.db");
    raw.exec("UPDATE artisan_meta SET value = '2' WHERE key = 'schema_version'");
  }
  Store old = Store::open(dir / "cell.db", OpenMode::kReadWrite);
  try {
    old.importWorld(world, "elbow", "mem");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "a store of schema version 2 cannot hold torus_segment primitives (tor-1)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(old.listWorlds().size(), 1u);
}

// Cones (issue 6) round-trip through the store; a schema version 2 store refuses them.
TEST(Store, ConesRoundTripAndOldStoresRefuseThem) {
  const fs::path dir = scratchDir("cones");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  twin::WorldModel world;
  twin::WorldPrimitive cone;
  cone.primitive.id = "cone-1";
  modeling::ConePrimitive c;
  c.axis_point_F = Eigen::Vector3d(5, 0, 1);
  c.axis_direction_F = Eigen::Vector3d(0, 1, 0);
  c.extent_min_m = -0.2;
  c.extent_max_m = 0.2;
  c.radius_min_end_m = 0.15;
  c.radius_max_end_m = 0.08;
  cone.primitive.shape = c;
  world.primitives.push_back(cone);
  const std::int64_t id = s.importWorld(world, "cones", "mem");
  s.recordDecision(id, "cone-1", twin::Status::kAccepted, "reducer on the drawing", "ann");
  const twin::WorldModel back = s.loadWorld(id);
  ASSERT_EQ(back.primitives.size(), 1u);
  const auto& cb = std::get<modeling::ConePrimitive>(back.primitives[0].primitive.shape);
  EXPECT_EQ(cb.radius_min_end_m, 0.15);
  EXPECT_EQ(cb.radius_max_end_m, 0.08);
  EXPECT_EQ(back.primitives[0].status, twin::Status::kAccepted);
  {
    RawDb raw(dir / "cell.db");
    raw.exec("UPDATE artisan_meta SET value = '2' WHERE key = 'schema_version'");
  }
  Store old = Store::open(dir / "cell.db", OpenMode::kReadWrite);
  try {
    old.importWorld(world, "cones", "mem");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "a store of schema version 2 cannot hold cone primitives (cone-1)"),
              std::string::npos)
        << e.what();
  }
}

// Pipe joints go through the store with the world and survive decisions.
TEST(Store, PipeJointsSurviveTheStoreAndDecisions) {
  const fs::path dir = scratchDir("joints");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  twin::WorldModel world = sampleWorld();
  twin::WorldPrimitive second;
  for (const auto& p : world.primitives) {
    if (std::holds_alternative<CylinderPrimitive>(p.primitive.shape)) second = p;
  }
  ASSERT_FALSE(second.primitive.id.empty());
  const std::string first_id = second.primitive.id;
  second.primitive.id = "cyl-next";
  world.primitives.push_back(second);
  world.joints.push_back({first_id, "cyl-next", modeling::PipeJointKind::kTee, {1, 2, 3}});
  const std::int64_t id = s.importWorld(world, "joints", "mem");
  s.recordDecision(id, "cyl-next", Status::kRejected, "duplicate", "test");
  const twin::WorldModel back = s.loadWorld(id);
  ASSERT_EQ(back.joints.size(), 1u);
  EXPECT_EQ(back.joints[0].a, first_id);
  EXPECT_EQ(back.joints[0].b, "cyl-next");
  EXPECT_EQ(back.joints[0].kind, modeling::PipeJointKind::kTee);
  EXPECT_EQ(back.joints[0].p_F, Eigen::Vector3d(1, 2, 3));
}

TEST(Store, NewStoreHasTheVersionedSchema) {
  const fs::path dir = scratchDir("schema");
  const fs::path file = dir / "cell.db";
  { Store::open(file, OpenMode::kCreateIfMissing); }
  RawDb raw(file);
  EXPECT_EQ(raw.rows("SELECT key, value FROM artisan_meta ORDER BY key"),
            "format|artisan-store\nschema_version|3\n");
  EXPECT_EQ(raw.rows("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE "
                     "'sqlite_%' ORDER BY name"),
            "artisan_meta\ndecisions\nprimitives\nworlds\n");
  EXPECT_EQ(raw.rows("PRAGMA journal_mode"), "delete\n");  // one file at rest (store.cpp)
  // Opening again (any mode) keeps it as it is.
  const std::string before = dumpStore(file);
  for (OpenMode mode : {OpenMode::kCreateIfMissing, OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    EXPECT_TRUE(Store::open(file, mode).listWorlds().empty());
  }
  EXPECT_EQ(dumpStore(file), before);
  EXPECT_EQ(Store::open(file, OpenMode::kReadOnly).path(), file);
}

TEST(Store, ListWorldsShowsLabelsSourcesAndStatusCounts) {
  const fs::path dir = scratchDir("list");
  Store s = Store::open(dir / "cell.db", OpenMode::kCreateIfMissing);
  EXPECT_EQ(s.importWorld(sampleWorld(), "first", "/data/a.json"), 1);
  EXPECT_EQ(s.importWorld(manyCylinders(5), "second", "/data/b.json"), 2);
  const auto worlds = s.listWorlds();
  ASSERT_EQ(worlds.size(), 2u);
  EXPECT_EQ(worlds[0].id, 1);
  EXPECT_EQ(worlds[0].label, "first");
  EXPECT_EQ(worlds[0].source, "/data/a.json");
  EXPECT_EQ(worlds[0].primitive_count, 3u);
  EXPECT_EQ(worlds[0].candidate_count, 1u);
  EXPECT_EQ(worlds[0].accepted_count, 1u);
  EXPECT_EQ(worlds[0].rejected_count, 1u);
  EXPECT_TRUE(std::regex_match(worlds[0].imported_at_utc,
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")))
      << worlds[0].imported_at_utc;
  EXPECT_EQ(worlds[1].id, 2);
  EXPECT_EQ(worlds[1].primitive_count, 5u);
  EXPECT_EQ(worlds[1].candidate_count, 5u);
}

TEST(Store, AcceptAndRejectUpdateStatusAndHistoryInOrder) {
  const fs::path dir = scratchDir("decide");
  const fs::path file = storeWithSample(dir);
  Store s = Store::open(file, OpenMode::kReadWrite);
  const std::int64_t other = s.importWorld(sampleWorld(), "other", "mem");
  const Decision first = s.recordDecision(1, "cyl-1", Status::kAccepted, "fits the drawing", "ann");
  EXPECT_EQ(first.from, Status::kCandidate);
  EXPECT_EQ(first.to, Status::kAccepted);
  s.recordDecision(1, "pl-1", Status::kRejected, "", "bob");
  s.recordDecision(1, "cyl-1", Status::kRejected, "second look: a shadow", "ann");
  s.recordDecision(1, "quad-1", Status::kCandidate, "undo", "bob");

  const twin::WorldModel world = s.loadWorld(1);
  EXPECT_EQ(world.primitives[0].status, Status::kRejected);
  EXPECT_EQ(world.primitives[1].status, Status::kRejected);
  EXPECT_EQ(world.primitives[2].status, Status::kCandidate);
  // Only the status changed: the geometry is the imported one.
  twin::WorldModel expected = sampleWorld();
  expected.primitives[0].status = expected.primitives[1].status = Status::kRejected;
  expected.primitives[2].status = Status::kCandidate;
  expectSameWorld(expected, world);
  // The other world is untouched.
  expectSameWorld(sampleWorld(), s.loadWorld(other));
  EXPECT_TRUE(s.history(other).empty());

  const auto history = s.history(1);
  struct Row {
    const char* id;
    Status from, to;
    const char* reason;
    const char* by;
  };
  const Row rows[] = {
      {"cyl-1", Status::kCandidate, Status::kAccepted, "fits the drawing", "ann"},
      {"pl-1", Status::kAccepted, Status::kRejected, "", "bob"},
      {"cyl-1", Status::kAccepted, Status::kRejected, "second look: a shadow", "ann"},
      {"quad-1", Status::kRejected, Status::kCandidate, "undo", "bob"}};
  ASSERT_EQ(history.size(), std::size(rows));
  for (std::size_t i = 0; i < history.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(history[i].world_id, 1);
    EXPECT_EQ(history[i].primitive_id, rows[i].id);
    EXPECT_EQ(history[i].from, rows[i].from);
    EXPECT_EQ(history[i].to, rows[i].to);
    EXPECT_EQ(history[i].reason, rows[i].reason);
    EXPECT_EQ(history[i].decided_by, rows[i].by);
    if (i > 0) {
      EXPECT_GT(history[i].sequence, history[i - 1].sequence);
      EXPECT_GE(history[i].decided_at_utc, history[i - 1].decided_at_utc);
    }
  }
  EXPECT_EQ(history[0].sequence, first.sequence);
  EXPECT_EQ(history[0].decided_at_utc, first.decided_at_utc);
  const auto listed = s.listWorlds();
  EXPECT_EQ(listed[0].rejected_count, 2u);
  EXPECT_EQ(listed[0].candidate_count, 1u);
}

TEST(Store, UnknownIdsAndNoOpDecisionsAreRefusedAndChangeNothing) {
  const fs::path dir = scratchDir("unknown");
  const fs::path file = storeWithSample(dir);
  Store s = Store::open(file, OpenMode::kReadWrite);
  const std::string before = dumpStore(file);
  struct Case {
    const char* description;
    std::function<void()> call;
    std::string problem;
  };
  const Case cases[] = {
      {"unknown primitive", [&] { s.recordDecision(1, "cyl-99", Status::kAccepted, "", "ann"); },
       "world 1 has no primitive 'cyl-99'"},
      {"unknown world", [&] { s.recordDecision(7, "cyl-1", Status::kAccepted, "", "ann"); },
       "no world 7 in the store"},
      {"same status (pl-1 is accepted)",
       [&] { s.recordDecision(1, "pl-1", Status::kAccepted, "", "ann"); },
       "primitive 'pl-1' is already accepted"},
      {"nobody decided", [&] { s.recordDecision(1, "cyl-1", Status::kAccepted, "", ""); },
       "empty decided_by"},
      {"load an unknown world", [&] { s.loadWorld(7); }, "no world 7 in the store"},
      {"history of an unknown world", [&] { s.history(0); }, "no world 0 in the store"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    expectStoreError(errorOf(c.call), file, c.problem);
  }
  EXPECT_EQ(dumpStore(file), before);
}

TEST(Store, ReadOnlyOpenRefusesWritesAndLeavesTheFileAsItWas) {
  const fs::path dir = scratchDir("read_only");
  const fs::path file = storeWithSample(dir);
  const std::string bytes = readBytes(file);
  Store s = Store::open(file, OpenMode::kReadOnly);
  EXPECT_TRUE(s.readOnly());
  expectStoreError(errorOf([&] { s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann"); }),
                   file, "read-only store: cannot record a decision");
  expectStoreError(errorOf([&] { s.importWorld(sampleWorld(), "x", "mem"); }), file,
                   "read-only store: cannot import a world");
  // Reading works.
  EXPECT_EQ(s.loadWorld(1).primitives.size(), 3u);
  EXPECT_EQ(s.listWorlds().size(), 1u);
  EXPECT_EQ(readBytes(file), bytes);
  EXPECT_EQ(fs::directory_iterator(dir)->path(), file);  // no journal left beside it
}

TEST(Store, WriteProtectedFileRefusesWrites) {
  if (::geteuid() == 0) {
    GTEST_SKIP() << "running as root: chmod 0444 does not stop root from writing (the "
                    "guaranteed read-only case is OpenMode::kReadOnly, tested above)";
  }
  const fs::path dir = scratchDir("chmod");
  const fs::path file = storeWithSample(dir);
  const std::string bytes = readBytes(file);
  ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
  for (OpenMode mode : {OpenMode::kReadWrite, OpenMode::kCreateIfMissing}) {
    Store s = Store::open(file, mode);
    EXPECT_TRUE(s.readOnly());
    expectStoreError(errorOf([&] { s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann"); }),
                     file, "read-only store: cannot record a decision");
    EXPECT_EQ(s.loadWorld(1).primitives.size(), 3u);
  }
  ::chmod(file.c_str(), 0644);
  EXPECT_EQ(readBytes(file), bytes);
}

TEST(Store, LockedStoreGivesTheLockedErrorWithinTheTimeoutAndLosesNothing) {
  const fs::path dir = scratchDir("locked");
  const fs::path file = storeWithSample(dir);
  StoreOptions options;
  options.busy_timeout_ms = 200;
  Store s = Store::open(file, OpenMode::kReadWrite, options);
  const std::string before = dumpStore(file);
  RawDb other(file);
  // The other process changes a status but has not committed yet, and holds the lock.
  other.exec("BEGIN EXCLUSIVE");
  other.exec("UPDATE primitives SET status = 'rejected' WHERE primitive_id = 'pl-1'");
  const struct {
    const char* description;
    std::function<void()> call;
  } cases[] = {
      {"decision", [&] { s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann"); }},
      {"import", [&] { s.importWorld(sampleWorld(), "x", "mem"); }},
      {"load", [&] { s.loadWorld(1); }},
      {"list", [&] { s.listWorlds(); }},
      {"open", [&] { Store::open(file, OpenMode::kReadOnly, options); }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.description);
    const auto start = std::chrono::steady_clock::now();
    const std::string message = errorOf(c.call);
    const double waited_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectStoreError(message, file,
                     "the store is locked by another process (timed out after 0.2 s)");
    // It waits for the lock (SQLite's busy handler never sleeps less than asked) and does not
    // hang: the upper bound is only there to turn a hang into a failure.
    EXPECT_GE(waited_s, 0.15);
    EXPECT_LT(waited_s, 30.0);
  }
  other.exec("ROLLBACK");
  EXPECT_EQ(dumpStore(file), before);
  // Once the lock is gone the same call succeeds.
  s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann");
  EXPECT_EQ(s.loadWorld(1).primitives[0].status, Status::kAccepted);
}

TEST(Store, CorruptOrForeignFilesGiveOneLineErrorsNamingTheFile) {
  const fs::path dir = scratchDir("corrupt");
  const fs::path good = storeWithSample(dir);
  const std::string store_bytes = readBytes(good);
  std::mt19937 rng(20240501);  // local, seeded: the same "random" bytes every run
  std::string random_bytes(16384, '\0');
  for (char& c : random_bytes) c = static_cast<char>(rng());
  std::string fake_header = random_bytes;
  fake_header.replace(0, 16, std::string("SQLite format 3\0", 16));

  struct Case {
    const char* description;
    std::string name;
    std::function<void(const fs::path&)> make;
    std::string problem;
  };
  const auto bytes = [](std::string b) { return [b](const fs::path& p) { writeBytes(p, b); }; };
  const auto storeWith = [&](const std::string& sql) {
    return [&good, sql](const fs::path& p) {
      fs::copy_file(good, p);
      RawDb(p).exec(sql);
    };
  };
  const Case cases[] = {
      {"random bytes", "random.db", bytes(random_bytes), "file is not a database"},
      {"SQLite header, random pages", "fake.db", bytes(fake_header), "file is not a database"},
      {"empty file", "empty.db", bytes(""), "empty file, not an Artisan store"},
      {"store cut to its first 100 bytes", "cut100.db", bytes(store_bytes.substr(0, 100)),
       "the store is corrupt"},
      {"store cut in half", "half.db", bytes(store_bytes.substr(0, store_bytes.size() / 2)),
       "the store is corrupt"},
      {"another program's database", "other.db",
       [](const fs::path& p) { RawDb(p).exec("CREATE TABLE notes(text TEXT)"); },
       "not an Artisan store (no artisan_meta table)"},
      {"another format", "format.db",
       storeWith("UPDATE artisan_meta SET value = 'photos' WHERE key = 'format'"),
       "not an Artisan store (format is 'photos', expected 'artisan-store')"},
      {"newer schema", "newer.db",
       storeWith("UPDATE artisan_meta SET value = '4' WHERE key = 'schema_version'"),
       "schema version 4 is newer than this artisan reads (3)"},
      {"garbled schema version", "garbled.db",
       storeWith("UPDATE artisan_meta SET value = '1.5' WHERE key = 'schema_version'"),
       "unknown schema version '1.5'"},
      {"no schema version", "noversion.db",
       storeWith("DELETE FROM artisan_meta WHERE key = 'schema_version'"),
       "no schema_version in artisan_meta"},
      {"a folder", "folder.db", [](const fs::path& p) { fs::create_directories(p); },
       "is a folder, not a store file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const fs::path file = dir / c.name;
    c.make(file);
    const std::string before = fs::is_regular_file(file) ? readBytes(file) : "";
    for (OpenMode mode : {OpenMode::kReadOnly, OpenMode::kReadWrite, OpenMode::kCreateIfMissing}) {
      SCOPED_TRACE(static_cast<int>(mode));
      // Some damage shows only when the damaged pages are read: open and read everything.
      expectStoreError(errorOf([&] {
                         Store s = Store::open(file, mode);
                         s.listWorlds();
                         s.loadWorld(1);
                       }),
                       file, c.problem);
    }
    // Never "repaired" or overwritten.
    if (fs::is_regular_file(file)) {
      EXPECT_EQ(readBytes(file), before);
    }
  }
  // A missing file is created only when asked to.
  for (OpenMode mode : {OpenMode::kReadOnly, OpenMode::kReadWrite}) {
    expectStoreError(errorOf([&] { Store::open(dir / "missing.db", mode); }), dir / "missing.db",
                     "no such store (the file does not exist)");
  }
  EXPECT_FALSE(fs::exists(dir / "missing.db"));
  expectStoreError(
      errorOf([&] { Store::open(dir / "no" / "such" / "folder.db", OpenMode::kCreateIfMissing); }),
      dir / "no" / "such" / "folder.db", "cannot open the store");
}

TEST(Store, HostileStoredValuesAreErrorsNamingTheWorld) {
  const fs::path dir = scratchDir("hostile");
  const fs::path file = storeWithSample(dir);
  struct Case {
    const char* description;
    std::string sql;
    std::string problem;
  };
  const Case cases[] = {
      {"malformed JSON", "UPDATE primitives SET json = '{\"id\":' WHERE primitive_id = 'cyl-1'",
       "world 1: primitive 'cyl-1': stored JSON is malformed"},
      {"not an object", "UPDATE primitives SET json = '[1, 2]' WHERE primitive_id = 'cyl-1'",
       "world 1: primitive 'cyl-1': stored JSON is not an object"},
      {"negative radius",
       "UPDATE primitives SET json = json_set(json, '$.radius', -1) WHERE primitive_id = 'cyl-1'",
       "world 1: primitives[0].radius: radius must be > 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const fs::path copy = dir / "copy.db";
    fs::remove(copy);
    fs::copy_file(file, copy);
    RawDb(copy).exec(c.sql);
    const Store s = Store::open(copy, OpenMode::kReadOnly);
    expectStoreError(errorOf([&] { s.loadWorld(1); }), copy, c.problem);
  }
}

TEST(Store, FailedImportRollsBackCompletely) {
  const fs::path dir = scratchDir("import_rollback");
  const fs::path file = storeWithSample(dir);
  Store s = Store::open(file, OpenMode::kReadWrite);
  const std::string before = dumpStore(file);

  twin::WorldModel duplicate = manyCylinders(4);
  duplicate.primitives[3].primitive.id = "cyl-1";  // rows 0-2 are written before it fails
  expectStoreError(errorOf([&] { s.importWorld(duplicate, "dup", "mem"); }), file,
                   "two primitives have the id 'cyl-1' (nothing was imported)");
  EXPECT_EQ(dumpStore(file), before);

  // A failure of SQLite itself half-way (here: a trigger another program put in the file).
  RawDb(file).exec(
      "CREATE TRIGGER fail_third AFTER INSERT ON primitives WHEN NEW.position = 2 "
      "BEGIN SELECT RAISE(ABORT, 'injected failure'); END");
  const std::string with_trigger = dumpStore(file);
  expectStoreError(errorOf([&] { s.importWorld(manyCylinders(4), "x", "mem"); }), file,
                   "cannot import a world: injected failure");
  EXPECT_EQ(dumpStore(file), with_trigger);
  RawDb(file).exec("DROP TRIGGER fail_third");

  // A world that could not be read back is refused before anything is written.
  twin::WorldModel nan_radius = manyCylinders(2);
  std::get<CylinderPrimitive>(nan_radius.primitives[1].primitive.shape).radius_m = std::nan("");
  expectStoreError(errorOf([&] { s.importWorld(nan_radius, "nan", "mem"); }), file,
                   "world to import: primitives[1].radius");
  EXPECT_EQ(dumpStore(file), before);

  // The store still works, and the next world gets the next id (no id lost to the failures).
  EXPECT_EQ(s.importWorld(manyCylinders(4), "ok", "mem"), 2);
}

TEST(Store, FailedDecisionRollsBackTheStatusChange) {
  const fs::path dir = scratchDir("decision_rollback");
  const fs::path file = storeWithSample(dir);
  Store s = Store::open(file, OpenMode::kReadWrite);
  // The history insert fails after the status update has been made.
  RawDb(file).exec(
      "CREATE TRIGGER fail_history BEFORE INSERT ON decisions "
      "BEGIN SELECT RAISE(ABORT, 'injected failure'); END");
  const std::string before = dumpStore(file);
  expectStoreError(errorOf([&] { s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann"); }),
                   file, "cannot record a decision: injected failure");
  EXPECT_EQ(dumpStore(file), before);
  EXPECT_EQ(s.loadWorld(1).primitives[0].status, Status::kCandidate);
  EXPECT_TRUE(s.history(1).empty());
}

TEST(Store, SizeLimitRefusesLargeWorlds) {
  const fs::path dir = scratchDir("size_limit");
  const fs::path file = storeWithSample(dir);
  StoreOptions small;
  small.max_world_json_bytes = 2000;
  Store s = Store::open(file, OpenMode::kReadWrite, small);
  const std::string before = dumpStore(file);
  const twin::WorldModel big = manyCylinders(50);
  const std::size_t size = twin::worldToJsonString(big).size();
  ASSERT_GT(size, small.max_world_json_bytes);
  expectStoreError(errorOf([&] { s.importWorld(big, "big", "mem"); }), file,
                   "cannot import a world of " + std::to_string(size) +
                       " bytes of JSON (the limit is 2000 bytes)");
  EXPECT_EQ(dumpStore(file), before);
  // What a store holds is checked against the limit before it is read.
  Store::open(file, OpenMode::kReadWrite).importWorld(big, "big", "mem");
  expectStoreError(errorOf([&] { s.loadWorld(2); }), file, "over the limit of 2000 bytes");

  StoreOptions bad;
  bad.busy_timeout_ms = -1;
  expectStoreError(errorOf([&] { Store::open(file, OpenMode::kReadOnly, bad); }), file,
                   "busy timeout must be >= 0 ms, got -1");
  bad = StoreOptions{};
  bad.max_world_json_bytes = 0;
  expectStoreError(errorOf([&] { Store::open(file, OpenMode::kReadOnly, bad); }), file,
                   "the world size limit must be > 0 bytes");
}

// A writer killed at an arbitrary moment (SIGKILL: no destructor, no ROLLBACK) leaves every
// world either complete or absent. Whatever moment the kill lands on, the assertions hold.
TEST(Store, KilledWriterLosesNothing) {
  const fs::path dir = scratchDir("killed");
  const fs::path file = storeWithSample(dir);
  const twin::WorldModel world = manyCylinders(3000);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      Store s = Store::open(file, OpenMode::kReadWrite);
      for (;;) s.importWorld(world, "loop", "mem");
    } catch (...) {
    }
    ::_exit(3);
  }
  // Kill it once it has committed at least two worlds, i.e. while it is busy writing more.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::size_t seen = 0;
  while (seen < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    try {
      seen = Store::open(file, OpenMode::kReadOnly).listWorlds().size();
    } catch (const Error&) {
      // locked by the writer, or a journal to roll back that a read-only open cannot: retry
    }
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself (status " << status << ")";
  ASSERT_GE(seen, 3u);

  Store s = Store::open(file, OpenMode::kReadWrite);  // rolls back an interrupted write
  EXPECT_EQ(RawDb(file).rows("PRAGMA integrity_check"), "ok\n");
  const auto worlds = s.listWorlds();
  ASSERT_GE(worlds.size(), 3u);
  expectSameWorld(sampleWorld(), s.loadWorld(1));
  for (std::size_t i = 1; i < worlds.size(); ++i) {
    SCOPED_TRACE(worlds[i].id);
    EXPECT_EQ(worlds[i].primitive_count, world.primitives.size());
  }
  expectSameWorld(world, s.loadWorld(worlds.back().id));
  s.recordDecision(1, "cyl-1", Status::kAccepted, "", "ann");  // and it is writable again
}

// The same, deterministic: the writer dies inside its transaction after writing rows and
// forcing them into the file. The journal it leaves is rolled back by the next read-write open;
// a read-only open cannot do that and says so.
TEST(Store, HotJournalOfAKilledWriterIsRolledBack) {
  const fs::path dir = scratchDir("hot_journal");
  const fs::path file = storeWithSample(dir);
  const std::string before = dumpStore(file);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    sqlite3* db = nullptr;
    sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
    // A tiny page cache makes SQLite write changed pages into the file before COMMIT.
    sqlite3_exec(db,
                 "PRAGMA cache_size = 1; BEGIN IMMEDIATE; "
                 "UPDATE primitives SET status = 'rejected'; "
                 "INSERT INTO worlds(label, imported_at, source, world_json) "
                 "VALUES ('half', 'now', 'mem', zeroblob(200000));",
                 nullptr, nullptr, nullptr);
    ::kill(::getpid(), SIGKILL);
    ::_exit(3);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_TRUE(fs::exists(fs::path(file.string() + "-journal")));
  try {
    Store::open(file, OpenMode::kReadOnly).listWorlds();
    ADD_FAILURE() << "a read-only open read a store with a hot journal";
  } catch (const Error& e) {
    expectStoreError(e.what(), file, "open the store read-write once");
  }
  Store s = Store::open(file, OpenMode::kReadWrite);
  EXPECT_EQ(s.listWorlds().size(), 1u);
  EXPECT_EQ(dumpStore(file), before);
  expectSameWorld(sampleWorld(), s.loadWorld(1));
}

}  // namespace
}  // namespace artisan::store
