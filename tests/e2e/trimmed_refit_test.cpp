// The trimmed refit (ExtractionParams::trimmed_refit, on by default since session 13; off with
// artisan model --no-trimmed-refit) on the paper's testbed at the paper's noise, through the
// CLI. On seed 1 pipe B's lower quadric region also holds a strip of the post under it (about
// 15% of its points), and its least-squares cylinder goes to a radius of hundreds of metres:
// without the refit B is missed. Fitted again by least trimmed squares, without the strip, B is
// found.
#include <gtest/gtest.h>

#include "cli_chain.h"

namespace {

TEST(TrimmedRefit, TestbedPipeBComesBackOnSeed1) {
  artisan::e2e::OptionRun run;
  // "plain" is the chain without the refit, the "option" the default chain.
  artisan::e2e::scanModelEvalWithOption("testbed", "trimmed", "--frames 16 --seed 1", "", run,
                                        "--no-trimmed-refit");
  // Measured +2.1 mm (session 12); the default chain's B on other seeds is within 5.2 mm.
  artisan::e2e::expectOptionFindsWhatTheDefaultMisses(run, "the trimmed refit", "pipe-B", 0.006,
                                                      "pipe-C");
}

}  // namespace
