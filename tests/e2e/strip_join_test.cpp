// Strip joins (artisan model --strip-joins, modeling/region_split.h) through the CLI. Generated
// cell 14 (`scenes generate --seed 14`, 2 cm, 8 frames): its 2" line-6-pipe-2 (r 5.7 cm, about
// four pixels across) is cut by the planar stage into strips that the quadric stage cannot
// join (their one-sided normals are undefined), so the default chain has it as planes; joined,
// it is one cylinder. Cell 14 was one of the 19 scans held out while the stage was designed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "cli_chain.h"

namespace {

TEST(StripJoins, GeneratedCell14PipeCutIntoStripsIsFound) {
  const auto scene = std::filesystem::temp_directory_path() /
                     ("artisan_e2e_cell14_" + std::to_string(::getpid()) + ".yaml");
  ASSERT_EQ(artisan::e2e::runCli("scenes generate --seed 14 -o " + scene.string() + " >/dev/null"),
            0);
  artisan::e2e::OptionRun run;
  artisan::e2e::scanModelEvalWithOption(scene.string(), "strips_cell14",
                                        "--frames 8 --noise 0.02 --seed 14", "--strip-joins", run);
  std::filesystem::remove(scene);
  // Measured -0.1 mm (the pipe's radius sigma about 1 mm); tank-1, found either way, stays.
  artisan::e2e::expectOptionFindsWhatTheDefaultMisses(run, "--strip-joins", "line-6-pipe-2", 0.004,
                                                      "tank-1");
}

}  // namespace
