#pragma once
/// Helpers for the store tests: per-process scratch folders, sample worlds, a raw SQLite
/// connection (the "other process" that locks or tampers with a store), and a logical dump of a
/// store to prove that a failed call changed nothing.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "../test_files.h"
#include "artisan/twin/world_model.h"

namespace artisan::store::testing {

namespace fs = std::filesystem;

/// A fresh, empty folder for one test, unique per process.
inline fs::path scratchDir(const std::string& name) {
  return test_files::scratchDir("store", name);
}
using test_files::readBytes;
using test_files::writeBytes;

/// Three primitives, one of each type, with known and unknown (NaN) sigmas and a non-default
/// status, so that every field of the world format goes through the store.
inline twin::WorldModel sampleWorld() {
  twin::WorldModel world;
  twin::WorldPrimitive cyl;
  cyl.primitive.id = "cyl-1";
  modeling::CylinderPrimitive c;
  c.axis_point_F = {1.0, 2.0, 3.0};
  c.axis_direction_F = Eigen::Vector3d(0.0, 0.6, 0.8);
  c.radius_m = 0.051;
  c.radius_quadric_m = std::numeric_limits<double>::quiet_NaN();
  c.extent_min_m = -0.5;
  c.extent_max_m = 1.25;
  cyl.primitive.shape = c;
  cyl.primitive.fit_rms_m = 0.004;
  cyl.primitive.point_count = 812;
  cyl.primitive.region = 17;
  cyl.primitive.sigma_radius_m = 0.002;
  cyl.primitive.sigma_axis_rad = 0.007;
  cyl.source_scans = {"a.pcd", "b.pcd"};
  world.primitives.push_back(cyl);

  twin::WorldPrimitive plane;
  plane.primitive.id = "pl-1";
  modeling::PlanePrimitive p;
  p.normal_F = {0, 0, 1};
  p.offset_m = 0.25;
  p.boundary_F = {{0, 0, 0.25}, {1, 0, 0.25}, {1, 1, 0.25}};
  plane.primitive.shape = p;
  plane.primitive.fit_rms_m = 0.003;
  plane.primitive.point_count = 20311;
  plane.status = twin::Status::kAccepted;
  world.primitives.push_back(plane);

  twin::WorldPrimitive quadric;
  quadric.primitive.id = "quad-1";
  modeling::QuadricPrimitive q;
  for (int i = 0; i < 10; ++i) q.coefficients[i] = 0.1 * (i + 1) - 0.35;
  quadric.primitive.shape = q;
  quadric.status = twin::Status::kRejected;
  world.primitives.push_back(quadric);
  return world;
}

/// `n` cylinders with ids cyl-0 ... cyl-(n-1): a world large enough that writing it takes a
/// while (for the kill test) and that exceeds small size limits.
inline twin::WorldModel manyCylinders(int n) {
  twin::WorldModel world;
  for (int i = 0; i < n; ++i) {
    twin::WorldPrimitive wp;
    wp.primitive.id = "cyl-" + std::to_string(i);
    modeling::CylinderPrimitive c;
    c.axis_point_F = {0.01 * i, 1.0, 2.0};
    c.radius_m = 0.05 + 1e-5 * i;
    c.extent_max_m = 1.0;
    wp.primitive.shape = c;
    wp.primitive.point_count = static_cast<std::size_t>(100 + i);
    wp.source_scans = {"frame-" + std::to_string(i % 16) + ".pcd"};
    world.primitives.push_back(wp);
  }
  return world;
}

/// A raw sqlite3 connection: what another process (or a hostile editor) does to a store file.
class RawDb {
 public:
  explicit RawDb(const fs::path& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      ADD_FAILURE() << "cannot open " << path << ": " << sqlite3_errmsg(db_);
    }
  }
  ~RawDb() { sqlite3_close_v2(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  /// Runs SQL; a failure is a test failure (the message names the SQL).
  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << (error != nullptr ? error : "?");
    }
    sqlite3_free(error);
  }

  /// Every row of `sql`, one line per row, values separated by '|' (NULL as "NULL").
  std::string rows(const std::string& sql) {
    std::string out;
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
      return out;
    }
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      for (int i = 0; i < sqlite3_column_count(stmt); ++i) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, i));
        out += (i > 0 ? "|" : "") + std::string(text != nullptr ? text : "NULL");
      }
      out += "\n";
    }
    sqlite3_finalize(stmt);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

/// Everything an Artisan store holds, as text: equal dumps mean nothing was lost or added.
inline std::string dumpStore(const fs::path& path) {
  RawDb db(path);
  std::string out;
  for (const char* sql :
       {"SELECT * FROM artisan_meta ORDER BY key", "SELECT * FROM worlds ORDER BY id",
        "SELECT * FROM primitives ORDER BY world_id, position",
        "SELECT * FROM decisions ORDER BY id", "SELECT * FROM sqlite_sequence ORDER BY name"}) {
    out += std::string(sql) + ":\n" + db.rows(sql);
  }
  return out;
}

}  // namespace artisan::store::testing
