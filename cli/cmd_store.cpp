/// `artisan store import|list|accept|reject|history|export`: world models in the SQLite store,
/// the operator's accept/reject decisions on their primitives, and the history of those
/// decisions (store/include/artisan/store/store.h).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "artisan/common/error.h"
#include "artisan/store/store.h"
#include "artisan/twin/world_model.h"
#include "command.h"

namespace artisan::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Options every `store` subcommand takes. Commands that only read open the store read-write
/// all the same (OpenMode::kReadWrite): SQLite then rolls back a write that a killed process
/// left unfinished, and a write-protected file still opens, read-only.
struct StoreAccess {
  std::string db;
  double lock_timeout_s = 2.0;
  bool json_output = false;

  store::Store open(store::OpenMode mode) const {
    // Checked before the cast: 1e300 seconds must not become a negative int.
    ARTISAN_THROW_UNLESS(
        std::isfinite(lock_timeout_s) && lock_timeout_s >= 0 && lock_timeout_s <= 3600,
        "--lock-timeout must be in [0, 3600] s, got ", lock_timeout_s);
    store::StoreOptions options;
    options.busy_timeout_ms = static_cast<int>(std::lround(lock_timeout_s * 1000.0));
    return store::Store::open(db, mode, options);
  }
};

void addAccessOptions(CLI::App* cmd, StoreAccess& access, bool json_flag) {
  cmd->add_option("--db", access.db, "The store file (SQLite)")->required();
  cmd->add_option("--lock-timeout", access.lock_timeout_s,
                  "How long to wait for another process's lock on the store, seconds")
      ->capture_default_str();
  if (json_flag) cmd->add_flag("--json", access.json_output, "Print the result as JSON");
}

// --- import ---------------------------------------------------------------------------------

struct ImportOptions {
  StoreAccess access;
  std::string world;
  std::string label;
};

void runImport(const ImportOptions& o) {
  // The file's size is checked first: a world larger than the store takes is refused before
  // it is read into memory.
  const std::size_t limit = store::StoreOptions{}.max_world_json_bytes;
  std::error_code error;
  const std::uintmax_t size = fs::file_size(o.world, error);
  ARTISAN_THROW_UNLESS(error || size <= limit, o.world, ": world file of ", size,
                       " bytes, over the store's limit of ", limit, " bytes");
  const twin::WorldModel world = twin::loadWorld(o.world);
  store::Store s = o.access.open(store::OpenMode::kCreateIfMissing);
  const std::string label = o.label.empty() ? fs::path(o.world).filename().string() : o.label;
  const std::int64_t id = s.importWorld(world, label, fs::absolute(o.world).string());
  if (o.access.json_output) {
    const json out{{"store", o.access.db},
                   {"world", id},
                   {"label", label},
                   {"primitives", world.primitives.size()}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%lld\n", static_cast<long long>(id));
  }
}

// --- list -----------------------------------------------------------------------------------

void runList(const StoreAccess& o) {
  const store::Store s = o.open(store::OpenMode::kReadWrite);
  const auto worlds = s.listWorlds();
  if (o.json_output) {
    json out = json::array();
    for (const auto& w : worlds) {
      out.push_back({{"world", w.id},
                     {"label", w.label},
                     {"imported_at", w.imported_at_utc},
                     {"source", w.source},
                     {"primitives", w.primitive_count},
                     {"candidate", w.candidate_count},
                     {"accepted", w.accepted_count},
                     {"rejected", w.rejected_count}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  if (worlds.empty()) {
    std::printf("%s: no worlds (add one with `artisan store import`)\n", o.db.c_str());
    return;
  }
  std::printf("%5s  %-24s  %-24s  %10s  %9s  %8s  %8s\n", "world", "imported (UTC)", "label",
              "primitives", "candidate", "accepted", "rejected");
  for (const auto& w : worlds) {
    std::printf("%5lld  %-24s  %-24s  %10zu  %9zu  %8zu  %8zu\n", static_cast<long long>(w.id),
                w.imported_at_utc.c_str(), w.label.c_str(), w.primitive_count, w.candidate_count,
                w.accepted_count, w.rejected_count);
  }
}

// --- accept / reject ------------------------------------------------------------------------

struct DecideOptions {
  StoreAccess access;
  std::string primitive;
  std::int64_t world = 0;
  std::string reason;
  std::string by;
};

/// The operator's name when --by is not given: $USER, else "unknown".
std::string defaultOperator() {
  const char* user = std::getenv("USER");
  return user != nullptr && *user != '\0' ? user : "unknown";
}

void runDecide(const DecideOptions& o, twin::Status to) {
  store::Store s = o.access.open(store::OpenMode::kReadWrite);
  const store::Decision d =
      s.recordDecision(o.world, o.primitive, to, o.reason, o.by.empty() ? defaultOperator() : o.by);
  if (o.access.json_output) {
    const json out{{"store", o.access.db},        {"world", d.world_id},
                   {"primitive", d.primitive_id}, {"from", twin::toString(d.from)},
                   {"to", twin::toString(d.to)},  {"reason", d.reason},
                   {"by", d.decided_by},          {"at", d.decided_at_utc},
                   {"sequence", d.sequence}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("world %lld: %s %s -> %s\n", static_cast<long long>(d.world_id),
                d.primitive_id.c_str(), twin::toString(d.from).c_str(),
                twin::toString(d.to).c_str());
  }
}

// --- history --------------------------------------------------------------------------------

struct WorldOptions {
  StoreAccess access;
  std::int64_t world = 0;
  std::string output;
};

void runHistory(const WorldOptions& o) {
  const store::Store s = o.access.open(store::OpenMode::kReadWrite);
  const auto decisions = s.history(o.world);
  if (o.access.json_output) {
    json out = json::array();
    for (const auto& d : decisions) {
      out.push_back({{"sequence", d.sequence},
                     {"primitive", d.primitive_id},
                     {"from", twin::toString(d.from)},
                     {"to", twin::toString(d.to)},
                     {"reason", d.reason},
                     {"by", d.decided_by},
                     {"at", d.decided_at_utc}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  if (decisions.empty()) {
    std::printf("world %lld: no decisions yet\n", static_cast<long long>(o.world));
    return;
  }
  for (const auto& d : decisions) {
    std::printf("%s  %-12s %-10s %s -> %s%s%s\n", d.decided_at_utc.c_str(), d.decided_by.c_str(),
                d.primitive_id.c_str(), twin::toString(d.from).c_str(),
                twin::toString(d.to).c_str(), d.reason.empty() ? "" : "  ", d.reason.c_str());
  }
}

// --- export ---------------------------------------------------------------------------------

void runExportWorld(const WorldOptions& o) {
  const store::Store s = o.access.open(store::OpenMode::kReadWrite);
  const twin::WorldModel world = s.loadWorld(o.world);
  twin::saveWorld(world, o.output);  // atomic: temporary file, then rename
  std::size_t accepted = 0, rejected = 0;
  for (const auto& p : world.primitives) {
    accepted += p.status == twin::Status::kAccepted;
    rejected += p.status == twin::Status::kRejected;
  }
  const std::size_t candidates = world.primitives.size() - accepted - rejected;
  if (o.access.json_output) {
    const json out{
        {"file", o.output},     {"world", o.world},     {"primitives", world.primitives.size()},
        {"accepted", accepted}, {"rejected", rejected}, {"candidate", candidates}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("wrote %s (%zu primitives: %zu accepted, %zu rejected, %zu candidates)\n",
                o.output.c_str(), world.primitives.size(), accepted, rejected, candidates);
  }
}

void addWorldOption(CLI::App* cmd, std::int64_t& world) {
  cmd->add_option("--world", world, "World id in the store (see `artisan store list`)")
      ->required()
      ->check(CLI::PositiveNumber);
}

void addStoreCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "store",
      "The SQLite store: import world models, accept or reject primitives, history, export");
  cmd->require_subcommand(1);

  auto import = std::make_shared<ImportOptions>();
  CLI::App* import_cmd = cmd->add_subcommand(
      "import", "Add a world model to the store (created if missing); prints the new world id");
  import_cmd->add_option("world", import->world, "World model JSON (from `artisan model`)")
      ->required()
      ->check(CLI::ExistingFile);
  addAccessOptions(import_cmd, import->access, true);
  import_cmd->add_option("--label", import->label,
                         "Name shown by `store list` (default: file name)");
  import_cmd->callback([import] { runImport(*import); });

  auto list = std::make_shared<StoreAccess>();
  CLI::App* list_cmd = cmd->add_subcommand("list", "List the worlds in the store");
  addAccessOptions(list_cmd, *list, true);
  list_cmd->callback([list] { runList(*list); });

  for (const auto& [name, to] : {std::pair{"accept", twin::Status::kAccepted},
                                 std::pair{"reject", twin::Status::kRejected}}) {
    auto decide = std::make_shared<DecideOptions>();
    CLI::App* decide_cmd =
        cmd->add_subcommand(name, std::string(name == std::string("accept") ? "Accept" : "Reject") +
                                      " a primitive of a stored world (recorded in its history)");
    decide_cmd->add_option("id", decide->primitive, "Primitive id, e.g. cyl-3")->required();
    addWorldOption(decide_cmd, decide->world);
    decide_cmd->add_option("--reason", decide->reason, "Why (kept in the history)");
    decide_cmd->add_option("--by", decide->by, "Who decides (default: $USER)");
    addAccessOptions(decide_cmd, decide->access, true);
    const twin::Status status = to;
    decide_cmd->callback([decide, status] { runDecide(*decide, status); });
  }

  auto history = std::make_shared<WorldOptions>();
  CLI::App* history_cmd =
      cmd->add_subcommand("history", "The accept/reject decisions on a world, oldest first");
  addWorldOption(history_cmd, history->world);
  addAccessOptions(history_cmd, history->access, true);
  history_cmd->callback([history] { runHistory(*history); });

  auto exported = std::make_shared<WorldOptions>();
  CLI::App* export_cmd = cmd->add_subcommand(
      "export", "Write a stored world, with its current statuses, as a world model JSON file");
  addWorldOption(export_cmd, exported->world);
  export_cmd->add_option("-o,--output", exported->output, "World model JSON to write")->required();
  addAccessOptions(export_cmd, exported->access, true);
  export_cmd->callback([exported] { runExportWorld(*exported); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(45, addStoreCommand);

}  // namespace artisan::cli
