#include "artisan/store/store.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <system_error>

#include "artisan/common/error.h"
#include "sqlite.h"

namespace artisan::store {
namespace {

using internal::Connection;
using internal::Statement;
using internal::Transaction;
using nlohmann::json;
namespace fs = std::filesystem;

// Journal mode: SQLite's default rollback journal (DELETE), on purpose, not WAL. At rest the
// store is then exactly one file (WAL keeps -wal and -shm files beside it), which can be copied,
// mailed or put on a read-only medium; WAL also needs shared memory, which fails on network file
// systems and makes read-only opens depend on the -shm file. The store's writes are rare and
// small (an import, an operator's decision), so WAL's concurrent readers-during-a-write are not
// worth it. synchronous stays at its default FULL: a committed decision survives a power cut.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE artisan_meta(
  key TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL);
INSERT INTO artisan_meta(key, value) VALUES ('format', 'artisan-store'), ('schema_version', '3');
CREATE TABLE worlds(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  label TEXT NOT NULL,
  imported_at TEXT NOT NULL,
  source TEXT NOT NULL,
  world_json TEXT NOT NULL);
CREATE TABLE primitives(
  world_id INTEGER NOT NULL REFERENCES worlds(id),
  primitive_id TEXT NOT NULL,
  position INTEGER NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('plane', 'cylinder', 'quadric', 'sphere', 'box',
                                    'torus_segment', 'cone')),
  status TEXT NOT NULL CHECK (status IN ('candidate', 'accepted', 'rejected')),
  json TEXT NOT NULL,
  PRIMARY KEY (world_id, primitive_id),
  UNIQUE (world_id, position));
CREATE TABLE decisions(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  world_id INTEGER NOT NULL,
  primitive_id TEXT NOT NULL,
  from_status TEXT NOT NULL CHECK (from_status IN ('candidate', 'accepted', 'rejected')),
  to_status TEXT NOT NULL CHECK (to_status IN ('candidate', 'accepted', 'rejected')),
  reason TEXT NOT NULL,
  decided_by TEXT NOT NULL,
  decided_at TEXT NOT NULL,
  FOREIGN KEY (world_id, primitive_id) REFERENCES primitives(world_id, primitive_id));
CREATE INDEX decisions_by_world ON decisions(world_id, id);
)sql";

/// Now as ISO-8601 UTC with milliseconds: "2024-05-01T12:34:56.789Z".
std::string nowUtc() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[96];  // room for any int the compiler can imagine in each field
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(ms));
  return text;
}

/// A status as stored; anything else in a (hostile) store is an error naming where it was.
twin::Status parseStatus(const std::string& text, const std::string& where) {
  if (text == "candidate") return twin::Status::kCandidate;
  if (text == "accepted") return twin::Status::kAccepted;
  if (text == "rejected") return twin::Status::kRejected;
  ARTISAN_THROW(where, ": unknown status '", text.substr(0, 40), "'");
}

/// A count from SQL (never negative in a well-formed store).
std::size_t count(std::int64_t value) { return value > 0 ? static_cast<std::size_t>(value) : 0; }

}  // namespace

struct Store::Impl {
  Impl(fs::path file, const std::string& name, int flags, const StoreOptions& opts)
      : path(std::move(file)),
        options(opts),
        // A name starting with "file:" would be read as a URI where SQLite allows URIs.
        db((path.string().rfind("file:", 0) == 0 ? "./" : "") + path.string(), name, flags,
           opts.busy_timeout_ms) {}

  fs::path path;
  StoreOptions options;
  Connection db;
  bool read_only = false;
  /// The file's schema version (checkSchema). Version 1 stores cannot hold spheres and boxes
  /// (their primitives table's CHECK lists plane, cylinder and quadric only), version 2 stores
  /// torus segments and cones.
  mutable long long schema_version = kSchemaVersion;

  const std::string& name() const { return db.name(); }

  void refuseIfReadOnly(std::string_view doing) const {
    ARTISAN_THROW_UNLESS(!read_only && !db.readOnly(), name(), ": read-only store: cannot ", doing);
  }

  /// Throws unless world `id` exists (inside the caller's transaction).
  void requireWorld(std::int64_t id, std::string_view doing) const {
    Statement q(db, "SELECT 1 FROM worlds WHERE id = ?", doing);
    q.bind(1, id);
    ARTISAN_THROW_UNLESS(q.step(), name(), ": no world ", id, " in the store");
  }

  /// Creates the schema in a file that has no tables yet.
  void createSchema() {
    Transaction t(db, Transaction::Kind::kWrite, "create the store");
    Statement q(db, "SELECT count(*) FROM sqlite_master", "create the store");
    q.step();
    // Another process may have created the schema between our open and our write lock.
    if (q.int64(0) == 0) db.exec(kSchemaSql, "create the store");
    t.commit();
  }

  /// Checks that the file is an Artisan store of a schema version this build reads.
  void checkSchema() const {
    Transaction t(db, Transaction::Kind::kRead, "read the store");
    {
      Statement q(db, "SELECT count(*) FROM sqlite_master", "read the store");
      q.step();  // the first read of the file: "not a database", "locked", "corrupt" come here
      ARTISAN_THROW_UNLESS(q.int64(0) > 0, name(), ": not an Artisan store (an empty database)");
    }
    {
      Statement q(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'artisan_meta'",
                  "read the store");
      ARTISAN_THROW_UNLESS(q.step(), name(), ": not an Artisan store (no artisan_meta table)");
    }
    Statement q(db, "SELECT key, value FROM artisan_meta WHERE key IN ('format', 'schema_version')",
                "read the store");
    std::string format, version;
    bool have_format = false, have_version = false;
    while (q.step()) {
      if (q.text(0) == "format") {
        format = q.text(1);
        have_format = true;
      } else {
        version = q.text(1);
        have_version = true;
      }
    }
    ARTISAN_THROW_UNLESS(have_format, name(), ": not an Artisan store (no format in artisan_meta)");
    ARTISAN_THROW_UNLESS(format == kFormat, name(), ": not an Artisan store (format is '",
                         format.substr(0, 40), "', expected '", kFormat, "')");
    ARTISAN_THROW_UNLESS(have_version, name(), ": no schema_version in artisan_meta");
    // Strictly digits: "1.5", "-2", " 1" and "" are not versions.
    bool digits = !version.empty() && version.size() <= 18;
    for (char c : version) digits = digits && c >= '0' && c <= '9';
    ARTISAN_THROW_UNLESS(digits, name(), ": unknown schema version '", version.substr(0, 40), "'");
    const long long number = std::stoll(version);
    ARTISAN_THROW_UNLESS(number <= kSchemaVersion, name(), ": schema version ", number,
                         " is newer than this artisan reads (", kSchemaVersion, ")");
    ARTISAN_THROW_UNLESS(number >= 1, name(), ": unknown schema version '", version, "'");
    schema_version = number;
    t.commit();
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

const std::filesystem::path& Store::path() const { return impl_->path; }

bool Store::readOnly() const { return impl_->read_only || impl_->db.readOnly(); }

Store Store::open(const std::filesystem::path& path, OpenMode mode, const StoreOptions& options) {
  const std::string name = path.string();
  ARTISAN_THROW_UNLESS(options.busy_timeout_ms >= 0, name, ": busy timeout must be >= 0 ms, got ",
                       options.busy_timeout_ms);
  ARTISAN_THROW_UNLESS(options.max_world_json_bytes > 0, name,
                       ": the world size limit must be > 0 bytes");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  const bool exists = fs::exists(status);
  ARTISAN_THROW_UNLESS(exists || mode == OpenMode::kCreateIfMissing, name,
                       ": no such store (the file does not exist)");
  ARTISAN_THROW_UNLESS(!fs::is_directory(status), name, ": is a folder, not a store file");
  // SQLite takes an empty file for an empty database; for the store it is no store at all.
  ARTISAN_THROW_UNLESS(!exists || !fs::is_regular_file(status) || fs::file_size(path, error) != 0,
                       name, ": empty file, not an Artisan store");
  int flags = 0;
  switch (mode) {
    case OpenMode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case OpenMode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case OpenMode::kCreateIfMissing:
      flags |= SQLITE_OPEN_READWRITE | (exists ? 0 : SQLITE_OPEN_CREATE);
      break;
  }
  auto impl = std::make_unique<Impl>(path, name, flags, options);
  impl->read_only = mode == OpenMode::kReadOnly;
  // Per connection, and only outside a transaction: the schema's REFERENCES are enforced.
  impl->db.exec("PRAGMA foreign_keys = ON", "open the store");
  if (!exists) {
    impl->refuseIfReadOnly("create the store");
    impl->createSchema();
  }
  impl->checkSchema();
  return Store(std::move(impl));
}

std::int64_t Store::importWorld(const twin::WorldModel& world, const std::string& label,
                                const std::string& source) {
  constexpr std::string_view kDoing = "import a world";
  const Impl& s = *impl_;
  s.refuseIfReadOnly(kDoing);
  const std::string text = twin::worldToJsonString(world);
  ARTISAN_THROW_UNLESS(text.size() <= s.options.max_world_json_bytes, s.name(),
                       ": cannot import a world of ", text.size(), " bytes of JSON (the limit is ",
                       s.options.max_world_json_bytes, " bytes)");
  // What is stored must load back: the same checks as a world file (NaN, empty ids, ...).
  twin::worldFromJsonString(text, s.name() + ": world to import");
  const json document = json::parse(text);
  if (s.schema_version < Store::kSchemaVersion) {
    for (const auto& primitive : document.at("primitives")) {
      const std::string type = primitive.at("type").get<std::string>();
      // Version 2 added spheres and boxes, version 3 torus segments and cones (the CHECK on
      // primitives.type).
      const int needs = (type == "cone" || type == "torus_segment") ? 3
                        : (type == "sphere" || type == "box")       ? 2
                                                                    : 1;
      ARTISAN_THROW_UNLESS(s.schema_version >= needs, s.name(), ": a store of schema version ",
                           s.schema_version, " cannot hold ", type, " primitives (",
                           primitive.at("id").get<std::string>(),
                           "): import the world into a new store");
    }
  }

  Transaction t(s.db, Transaction::Kind::kWrite, kDoing);
  Statement insert_world(
      s.db, "INSERT INTO worlds(label, imported_at, source, world_json) VALUES (?, ?, ?, ?)",
      kDoing);
  insert_world.bind(1, label).bind(2, nowUtc()).bind(3, source).bind(4, text);
  insert_world.step();
  const std::int64_t world_id = sqlite3_last_insert_rowid(s.db.handle());
  Statement insert_primitive(s.db,
                             "INSERT INTO primitives(world_id, primitive_id, position, type, "
                             "status, json) VALUES (?, ?, ?, ?, ?, ?)",
                             kDoing);
  const json& primitives = document.at("primitives");
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    json primitive = primitives[i];
    const std::string id = primitive.at("id").get<std::string>();
    const std::string status = primitive.at("status").get<std::string>();
    primitive.erase("status");  // the status column is the one place it lives
    insert_primitive.bind(1, world_id)
        .bind(2, id)
        .bind(3, static_cast<std::int64_t>(i))
        .bind(4, primitive.at("type").get<std::string>())
        .bind(5, status)
        .bind(6, primitive.dump());
    try {
      insert_primitive.step();
    } catch (const Error&) {
      if (insert_primitive.lastResult() == SQLITE_CONSTRAINT_PRIMARYKEY) {
        ARTISAN_THROW(s.name(), ": cannot import the world: two primitives have the id '",
                      id.substr(0, 80), "' (nothing was imported)");
      }
      throw;
    }
    insert_primitive.reset();
  }
  t.commit();
  return world_id;
}

Decision Store::recordDecision(std::int64_t world_id, const std::string& primitive_id,
                               twin::Status to, const std::string& reason,
                               const std::string& decided_by) {
  constexpr std::string_view kDoing = "record a decision";
  const Impl& s = *impl_;
  s.refuseIfReadOnly(kDoing);
  ARTISAN_THROW_UNLESS(!decided_by.empty(), s.name(),
                       ": a decision needs the name of who made it (empty decided_by)");
  Transaction t(s.db, Transaction::Kind::kWrite, kDoing);
  s.requireWorld(world_id, kDoing);
  Decision decision;
  decision.world_id = world_id;
  decision.primitive_id = primitive_id;
  decision.to = to;
  decision.reason = reason;
  decision.decided_by = decided_by;
  decision.decided_at_utc = nowUtc();
  {
    Statement q(s.db, "SELECT status FROM primitives WHERE world_id = ? AND primitive_id = ?",
                kDoing);
    q.bind(1, world_id).bind(2, primitive_id);
    ARTISAN_THROW_UNLESS(q.step(), s.name(), ": world ", world_id, " has no primitive '",
                         primitive_id.substr(0, 80), "'");
    decision.from = parseStatus(q.text(0), s.name() + ": world " + std::to_string(world_id) +
                                               ": primitive '" + primitive_id + "'");
  }
  ARTISAN_THROW_UNLESS(decision.from != to, s.name(), ": world ", world_id, ": primitive '",
                       primitive_id, "' is already ", twin::toString(to));
  // The update first, then the history row: a failure in between rolls both back.
  Statement update(s.db, "UPDATE primitives SET status = ? WHERE world_id = ? AND primitive_id = ?",
                   kDoing);
  update.bind(1, twin::toString(to)).bind(2, world_id).bind(3, primitive_id);
  update.step();
  Statement insert(s.db,
                   "INSERT INTO decisions(world_id, primitive_id, from_status, to_status, reason, "
                   "decided_by, decided_at) VALUES (?, ?, ?, ?, ?, ?, ?)",
                   kDoing);
  insert.bind(1, world_id)
      .bind(2, primitive_id)
      .bind(3, twin::toString(decision.from))
      .bind(4, twin::toString(to))
      .bind(5, reason)
      .bind(6, decided_by)
      .bind(7, decision.decided_at_utc);
  insert.step();
  decision.sequence = sqlite3_last_insert_rowid(s.db.handle());
  t.commit();
  return decision;
}

twin::WorldModel Store::loadWorld(std::int64_t world_id) const {
  constexpr std::string_view kDoing = "read a world";
  const Impl& s = *impl_;
  const std::string where = s.name() + ": world " + std::to_string(world_id);
  Transaction t(s.db, Transaction::Kind::kRead, kDoing);
  s.requireWorld(world_id, kDoing);
  {
    // Checked before anything is read into memory: a (hostile) store may hold gigabytes.
    Statement q(s.db,
                "SELECT coalesce(sum(length(CAST(json AS BLOB))), 0) FROM primitives "
                "WHERE world_id = ?",
                kDoing);
    q.bind(1, world_id);
    q.step();
    ARTISAN_THROW_UNLESS(count(q.int64(0)) <= s.options.max_world_json_bytes, where, ": ",
                         q.int64(0), " bytes of primitives, over the limit of ",
                         s.options.max_world_json_bytes, " bytes");
  }
  json primitives = json::array();
  Statement q(s.db,
              "SELECT primitive_id, status, json FROM primitives WHERE world_id = ? "
              "ORDER BY position",
              kDoing);
  q.bind(1, world_id);
  while (q.step()) {
    const std::string id = q.text(0);
    const std::string at = where + ": primitive '" + id.substr(0, 80) + "'";
    json primitive;
    try {
      primitive = json::parse(q.text(2));
    } catch (const json::exception&) {
      ARTISAN_THROW(at, ": stored JSON is malformed");
    }
    ARTISAN_THROW_UNLESS(primitive.is_object(), at, ": stored JSON is not an object");
    primitive["status"] = twin::toString(parseStatus(q.text(1), at));
    primitives.push_back(std::move(primitive));
  }
  // The joints between cylinders (pipe runs) do not change with decisions: they come from the
  // world as imported.
  json joints;
  {
    Statement w(s.db,
                "SELECT world_json FROM worlds WHERE id = ? AND length(CAST(world_json AS BLOB)) "
                "<= ?",
                kDoing);
    w.bind(1, world_id);
    w.bind(2, static_cast<std::int64_t>(s.options.max_world_json_bytes));
    ARTISAN_THROW_UNLESS(w.step(), where, ": the imported world JSON is over the size limit");
    json imported;
    try {
      imported = json::parse(w.text(0));
    } catch (const json::exception&) {
      ARTISAN_THROW(where, ": the imported world JSON is malformed");
    }
    if (imported.is_object() && imported.contains("joints")) joints = imported["joints"];
  }
  t.commit();
  json document{{"format", "artisan-world"},
                {"version", twin::WorldModel::kFormatVersion},
                {"units", "m"},
                {"primitives", std::move(primitives)}};
  if (!joints.is_null()) document["joints"] = std::move(joints);
  // The world file's own reader checks every value, as for a file from disk.
  return twin::worldFromJsonString(document.dump(), where);
}

std::vector<WorldSummary> Store::listWorlds() const {
  constexpr std::string_view kDoing = "list the worlds";
  const Impl& s = *impl_;
  Transaction t(s.db, Transaction::Kind::kRead, kDoing);
  Statement q(s.db,
              "SELECT w.id, w.label, w.imported_at, w.source, count(p.primitive_id), "
              "coalesce(sum(p.status = 'candidate'), 0), coalesce(sum(p.status = 'accepted'), 0), "
              "coalesce(sum(p.status = 'rejected'), 0) "
              "FROM worlds w LEFT JOIN primitives p ON p.world_id = w.id "
              "GROUP BY w.id ORDER BY w.id",
              kDoing);
  std::vector<WorldSummary> worlds;
  while (q.step()) {
    WorldSummary w;
    w.id = q.int64(0);
    w.label = q.text(1);
    w.imported_at_utc = q.text(2);
    w.source = q.text(3);
    w.primitive_count = count(q.int64(4));
    w.candidate_count = count(q.int64(5));
    w.accepted_count = count(q.int64(6));
    w.rejected_count = count(q.int64(7));
    worlds.push_back(std::move(w));
  }
  t.commit();
  return worlds;
}

std::vector<Decision> Store::history(std::int64_t world_id) const {
  constexpr std::string_view kDoing = "read the history";
  const Impl& s = *impl_;
  Transaction t(s.db, Transaction::Kind::kRead, kDoing);
  s.requireWorld(world_id, kDoing);
  Statement q(s.db,
              "SELECT id, primitive_id, from_status, to_status, reason, decided_by, decided_at "
              "FROM decisions WHERE world_id = ? ORDER BY id",
              kDoing);
  q.bind(1, world_id);
  std::vector<Decision> decisions;
  while (q.step()) {
    Decision d;
    d.sequence = q.int64(0);
    d.world_id = world_id;
    d.primitive_id = q.text(1);
    const std::string where = s.name() + ": decision " + std::to_string(d.sequence) + " in world " +
                              std::to_string(world_id);
    d.from = parseStatus(q.text(2), where);
    d.to = parseStatus(q.text(3), where);
    d.reason = q.text(4);
    d.decided_by = q.text(5);
    d.decided_at_utc = q.text(6);
    decisions.push_back(std::move(d));
  }
  t.commit();
  return decisions;
}

}  // namespace artisan::store
