// The merge back-off (artisan model --merge-backoff, modeling/region_split.h) on the paper's
// testbed at the paper's noise, through the CLI. On seed 2 the planar stage cuts pipe B
// (8 cm, 7 pixels across) lengthwise into a top and a bottom strip, and the quadric stage joins
// the top strip to pipe A's front and the bottom one to post-2 before the strips meet: neither
// region's cylinder converges and B is missed. Undoing those merges and trying the strips
// together gives B back.
#include <gtest/gtest.h>

#include "cli_chain.h"

namespace {

TEST(MergeBackoff, TestbedPipeBComesBackOnSeed2) {
  artisan::e2e::OptionRun run;
  artisan::e2e::scanModelEvalWithOption("testbed", "backoff", "--frames 16 --seed 2",
                                        "--merge-backoff", run);
  // Measured +0.4 mm; B's reported radius sigma is about 1 mm. Pipe C, found either way, stays.
  artisan::e2e::expectOptionFindsWhatTheDefaultMisses(run, "--merge-backoff", "pipe-B", 0.004,
                                                      "pipe-C");
}

}  // namespace
