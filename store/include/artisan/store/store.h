#pragma once
/// @file
/// The SQLite store (DESIGN.md "World model file"): one file holding imported world models, the
/// current accept/reject status of every primitive, and the history of those decisions.
///
/// A store is a single SQLite 3 database file. Its schema (version Store::kSchemaVersion):
///
///  - `artisan_meta(key, value)`: `format` = "artisan-store", `schema_version` = "3" (version 2
///    adds the sphere and box primitive types, version 3 the torus_segment and cone types; older
///    stores are read and take decisions, but refuse to import worlds with types their
///    primitives table's CHECK does not list: spheres and boxes into version 1, torus segments
///    and cones into 1-2).
///  - `worlds(id, label, imported_at, source, world_json)`: one row per imported world model.
///    `id` is never reused; `imported_at` is UTC ISO-8601 with milliseconds
///    ("2024-05-01T12:34:56.789Z"); `source` is where the world came from (a file path, or any
///    text the caller gives); `world_json` is the world exactly as imported, the text of
///    twin::worldToJsonString (statuses as they were at import time).
///  - `primitives(world_id, primitive_id, position, type, status, json)`: one row per primitive
///    of each world; `position` is its index in the world; `json` is the primitive's object in
///    the world file format *without* its "status" key: the current status lives in the
///    `status` column only, so the two can never disagree.
///  - `decisions(id, world_id, primitive_id, from_status, to_status, reason, decided_by,
///    decided_at)`: the append-only history of accept/reject decisions, in `id` order.
///
/// Every write is one transaction (BEGIN IMMEDIATE ... COMMIT, rolled back on any exception), so
/// a failure, or the process being killed half-way, leaves the store exactly as it was before
/// the call. Every multi-statement read is one read transaction, so it sees one consistent state.
///
/// Errors are artisan::Error with one line "STORE_FILE: problem", e.g.
/// "cell.db: the store is locked by another process (timed out after 2 s)",
/// "cell.db: read-only store: cannot record a decision", "cell.db: file is not a database".
///
/// A Store is one SQLite connection: use it from one thread at a time (one Store per thread).
/// Several processes may open the same file; writers take turns (SQLite's file locks), and a
/// caller that cannot get the lock within StoreOptions::busy_timeout_ms gets the "locked" error
/// instead of waiting forever.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "artisan/twin/world_model.h"

namespace artisan::store {

/// How Store::open treats the file.
enum class OpenMode {
  /// Creates a new store when `path` does not exist (its folder must); opens an existing store
  /// read-write otherwise. An existing file that is not an Artisan store (including an empty
  /// file) is an error, never overwritten.
  kCreateIfMissing,
  /// Opens an existing store for reading and writing; a missing file is an error. If the
  /// operating system denies writing (e.g. mode 0444), the store opens read-only and every
  /// write throws the "read-only store" error.
  kReadWrite,
  /// Opens an existing store for reading only (SQLite's read-only open: guaranteed never to
  /// write the file, even for root). Every write throws the "read-only store" error.
  kReadOnly,
};

/// Limits and waits for one open store.
struct StoreOptions {
  /// How long any call waits for another connection's lock before it throws "the store is
  /// locked by another process", milliseconds. >= 0 (0: fail at once).
  int busy_timeout_ms = 2000;
  /// Largest world accepted by importWorld (and read back by loadWorld), measured as the length
  /// of its JSON text (twin::worldToJsonString), bytes. > 0.
  std::size_t max_world_json_bytes = std::size_t{256} << 20;
};

/// One imported world, as listed by Store::listWorlds.
struct WorldSummary {
  std::int64_t id = 0;          ///< the world id (>= 1), used by every other call
  std::string label;            ///< the name given at import
  std::string imported_at_utc;  ///< ISO-8601 UTC, e.g. "2024-05-01T12:34:56.789Z"
  std::string source;           ///< where it came from (the source given at import)
  std::size_t primitive_count = 0;
  std::size_t candidate_count = 0;  ///< primitives whose current status is candidate
  std::size_t accepted_count = 0;   ///< ... accepted
  std::size_t rejected_count = 0;   ///< ... rejected
};

/// One accept/reject decision in a world's history.
struct Decision {
  std::int64_t sequence = 0;  ///< increases with every decision in the store (history order)
  std::int64_t world_id = 0;
  std::string primitive_id;
  twin::Status from = twin::Status::kCandidate;  ///< status before the decision
  twin::Status to = twin::Status::kCandidate;    ///< status after it
  std::string reason;                            ///< free text, may be empty
  std::string decided_by;                        ///< the operator (user name or any text)
  std::string decided_at_utc;                    ///< ISO-8601 UTC with milliseconds
};

/// An open store file. Movable, not copyable (a moved-from Store may only be destroyed or
/// assigned to); closing (destruction) never throws.
class Store {
 public:
  /// The schema version this build writes and the newest it reads.
  static constexpr int kSchemaVersion = 3;
  /// The value of `format` in `artisan_meta`.
  static constexpr const char* kFormat = "artisan-store";

  /// Opens (or creates, see OpenMode) the store at `path` and checks that it is an Artisan store
  /// this build can read. Throws artisan::Error naming `path` when the file is missing (modes
  /// kReadWrite, kReadOnly), cannot be opened or created, is empty, is not a SQLite database,
  /// is a SQLite database without the Artisan schema ("not an Artisan store (no artisan_meta
  /// table)"), has another `format`, has a schema version newer than kSchemaVersion, is corrupt,
  /// or is locked by another process for longer than options.busy_timeout_ms; and when
  /// `options` are out of range.
  static Store open(const std::filesystem::path& path, OpenMode mode,
                    const StoreOptions& options = {});

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();

  /// The file this store was opened from.
  const std::filesystem::path& path() const;
  /// True when writes are refused: opened with OpenMode::kReadOnly, or the operating system
  /// denied write access.
  bool readOnly() const;

  /// Adds `world` (with each primitive's status as given) as a new world and returns its id
  /// (>= 1). `label` names it in listings; `source` records where it came from (both free text).
  /// All or nothing: one transaction. Throws artisan::Error naming the store when the store is
  /// read-only or locked, when the world's JSON text is longer than
  /// StoreOptions::max_world_json_bytes, when the world could not be read back (e.g. a NaN
  /// radius or an empty primitive id), when two primitives share an id, or on any SQLite
  /// failure; the store is then unchanged.
  std::int64_t importWorld(const twin::WorldModel& world, const std::string& label,
                           const std::string& source);

  /// Sets primitive `primitive_id` of world `world_id` to status `to` and appends the decision
  /// to the history, in one transaction, and returns the decision recorded. `reason` may be
  /// empty; `decided_by` names the operator and must not be empty. Throws artisan::Error naming
  /// the store (which is then unchanged) when the store is read-only or locked, when there is
  /// no such world or no such primitive in it (the message names the id), when the primitive
  /// already has status `to` (a decision must change something), or on any SQLite failure.
  Decision recordDecision(std::int64_t world_id, const std::string& primitive_id, twin::Status to,
                          const std::string& reason, const std::string& decided_by);

  /// The world `world_id` with every primitive's current status, primitives in import order.
  /// Its geometry equals the imported world's after one JSON round trip (twin::worldToJsonString
  /// then twin::worldFromJsonString: doubles exactly, directions renormalised, sigma_axis_rad
  /// through degrees). Throws artisan::Error naming the store and the world when there is no
  /// such world, when its stored primitives are malformed or larger than
  /// StoreOptions::max_world_json_bytes, or when the store is locked or corrupt.
  twin::WorldModel loadWorld(std::int64_t world_id) const;

  /// Every world in the store, by increasing id. Throws artisan::Error when the store is locked
  /// or corrupt.
  std::vector<WorldSummary> listWorlds() const;

  /// The decisions on world `world_id`, oldest first. Throws artisan::Error naming the store
  /// when there is no such world, or when the store is locked or corrupt.
  std::vector<Decision> history(std::int64_t world_id) const;

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace artisan::store
