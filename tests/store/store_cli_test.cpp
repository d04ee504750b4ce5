// `artisan store ...` end to end through the binary: import, decisions, history, export, and the
// export flowing into the rest of the tool; bad input is one line "artisan: error: ...", exit
// code 1, and the store unchanged.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "store_helpers.h"

namespace artisan::store {
namespace {

using namespace artisan::store::testing;

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `artisan ARGS` with stdout and stderr captured in files of `scratch`.
CliResult runCli(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / ".stdout.txt";
  const fs::path err = scratch / ".stderr.txt";
  const std::string cmd =
      std::string(ARTISAN_CLI) + " " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readBytes(out);
  r.err = readBytes(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// Exit 1 and exactly one line on stderr, "artisan: error: ..." containing `message`.
void expectBadInput(const CliResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("artisan: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

std::size_t fileCount(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.is_regular_file();
  return n;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(StoreCli, ImportDecideExportFlowsIntoTheTool) {
  const fs::path dir = scratchDir("cli_flow");
  const fs::path world = dir / "world.json";
  twin::saveWorld(sampleWorld(), world);
  const std::string db = " --db " + q(dir / "cell.db");

  const CliResult imported = runCli("store import " + q(world) + db + " --label cell-A", dir);
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_EQ(imported.out, "1\n");  // the new world id, alone: W=$(artisan store import ...)
  const CliResult second = runCli("store import " + q(world) + db + " --json", dir);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(nlohmann::json::parse(second.out)["world"], 2);

  const CliResult accepted =
      runCli("store accept cyl-1 --world 1" + db + " --reason 'matches drawing' --by ann", dir);
  ASSERT_EQ(accepted.exit_code, 0) << accepted.err;
  EXPECT_EQ(accepted.out, "world 1: cyl-1 candidate -> accepted\n");
  ASSERT_EQ(runCli("store reject pl-1 --world 1" + db + " --by bob", dir).exit_code, 0);

  const CliResult history = runCli("store history --world 1 --json" + db, dir);
  ASSERT_EQ(history.exit_code, 0) << history.err;
  const auto h = nlohmann::json::parse(history.out);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0]["primitive"], "cyl-1");
  EXPECT_EQ(h[0]["to"], "accepted");
  EXPECT_EQ(h[0]["reason"], "matches drawing");
  EXPECT_EQ(h[0]["by"], "ann");
  EXPECT_EQ(h[1]["primitive"], "pl-1");
  EXPECT_EQ(h[1]["from"], "accepted");
  EXPECT_EQ(h[1]["to"], "rejected");

  const CliResult list = runCli("store list --json" + db, dir);
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto l = nlohmann::json::parse(list.out);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["label"], "cell-A");
  EXPECT_EQ(l[0]["accepted"], 1);
  EXPECT_EQ(l[0]["rejected"], 2);
  EXPECT_EQ(l[1]["label"], "world.json");  // default label: the file name

  const fs::path exported = dir / "out" / "world.json";
  fs::create_directories(exported.parent_path());
  const CliResult e = runCli("store export --world 1" + db + " -o " + q(exported), dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const twin::WorldModel back = twin::loadWorld(exported);
  ASSERT_EQ(back.primitives.size(), 3u);
  EXPECT_EQ(back.primitives[0].status, twin::Status::kAccepted);
  EXPECT_EQ(back.primitives[1].status, twin::Status::kRejected);
  EXPECT_EQ(back.primitives[2].status, twin::Status::kRejected);
  EXPECT_EQ(fileCount(exported.parent_path()), 1u);  // no temporary file left

  // The statuses flow into the rest of the tool: only the accepted cylinder is exported.
  const fs::path urdf = dir / "out" / "world.urdf";
  const CliResult u = runCli("export " + q(exported) + " --accepted-only --urdf " + q(urdf), dir);
  ASSERT_EQ(u.exit_code, 0) << u.err;
  const std::string text = readBytes(urdf);
  EXPECT_NE(text.find("cyl-1"), std::string::npos);
  EXPECT_EQ(text.find("pl-1"), std::string::npos);
}

TEST(StoreCli, BadInputIsOneLineExitOneAndChangesNothing) {
  const fs::path dir = scratchDir("cli_bad");
  const fs::path world = dir / "world.json";
  twin::saveWorld(sampleWorld(), world);
  const fs::path file = dir / "cell.db";
  const std::string db = " --db " + q(file);
  ASSERT_EQ(runCli("store import " + q(world) + db, dir).exit_code, 0);
  ASSERT_EQ(runCli("store accept cyl-1 --world 1" + db, dir).exit_code, 0);
  writeBytes(dir / "broken.json",
             "{\"format\": \"artisan-world\", \"version\": 1, \"primitives\": [");
  writeBytes(dir / "notes.txt",
             "not a database, just some notes that are long enough to look "
             "like a file with a header and pages in it..................");
  const std::string before = dumpStore(file);
  struct Case {
    const char* description;
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"unknown primitive", "store accept cyl-9 --world 1" + db,
       file.string() + ": world 1 has no primitive 'cyl-9'"},
      {"unknown world", "store reject cyl-1 --world 5" + db, file.string() + ": no world 5"},
      {"already accepted", "store accept cyl-1 --world 1" + db,
       "primitive 'cyl-1' is already accepted"},
      {"history of an unknown world", "store history --world 9" + db, "no world 9 in the store"},
      {"export of an unknown world", "store export --world 9 -o " + q(dir / "x.json") + db,
       "no world 9 in the store"},
      {"export into a missing folder",
       "store export --world 1 -o " + q(dir / "no" / "such" / "w.json") + db, "w.json"},
      {"a broken world file", "store import " + q(dir / "broken.json") + db,
       "broken.json: not valid JSON"},
      {"a world id that is not a number", "store history --world one" + db, "--world"},
      {"a negative lock timeout", "store list --lock-timeout -1" + db, "--lock-timeout"},
      {"no store", "store list --db " + q(dir / "missing.db"),
       "missing.db: no such store (the file does not exist)"},
      {"not a database", "store list --db " + q(dir / "notes.txt"),
       "notes.txt: file is not a database"},
      {"importing into something else",
       "store import " + q(world) + " --db " + q(dir / "notes.txt"),
       "notes.txt: file is not a database"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    expectBadInput(runCli(c.args, dir), c.message);
  }
  EXPECT_EQ(dumpStore(file), before);
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  EXPECT_FALSE(fs::exists(dir / "missing.db"));
}

TEST(StoreCli, LockedStoreIsAClearErrorNotAHang) {
  const fs::path dir = scratchDir("cli_locked");
  const fs::path world = dir / "world.json";
  twin::saveWorld(sampleWorld(), world);
  const fs::path file = dir / "cell.db";
  const std::string db = " --db " + q(file);
  ASSERT_EQ(runCli("store import " + q(world) + db, dir).exit_code, 0);
  const std::string before = dumpStore(file);
  {
    RawDb other(file);
    other.exec("BEGIN EXCLUSIVE");
    for (const std::string& args : {"store accept cyl-1 --world 1 --lock-timeout 0.3" + db,
                                    "store list --lock-timeout 0" + db,
                                    "store import " + q(world) + " --lock-timeout 0.3" + db}) {
      SCOPED_TRACE(args);
      expectBadInput(runCli(args, dir),
                     file.string() + ": the store is locked by another process (timed out after");
    }
    other.exec("ROLLBACK");
  }
  EXPECT_EQ(dumpStore(file), before);
  EXPECT_EQ(runCli("store accept cyl-1 --world 1" + db, dir).exit_code, 0);
}

TEST(StoreCli, WriteProtectedStoreRefusesDecisionsButLists) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: chmod 0444 does not stop root writing";
  const fs::path dir = scratchDir("cli_chmod");
  const fs::path world = dir / "world.json";
  twin::saveWorld(sampleWorld(), world);
  const fs::path file = dir / "cell.db";
  const std::string db = " --db " + q(file);
  ASSERT_EQ(runCli("store import " + q(world) + db, dir).exit_code, 0);
  const std::string bytes = readBytes(file);
  ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
  expectBadInput(runCli("store accept cyl-1 --world 1" + db, dir),
                 file.string() + ": read-only store: cannot record a decision");
  EXPECT_EQ(runCli("store list" + db, dir).exit_code, 0);
  ::chmod(file.c_str(), 0644);
  EXPECT_EQ(readBytes(file), bytes);
}

}  // namespace
}  // namespace artisan::store
