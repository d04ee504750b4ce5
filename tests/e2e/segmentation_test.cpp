// The model's segmentation (artisan model --segmentation) scored by Hoover et al.'s metrics
// against the scan's label image (artisan eval --segmentation), on the paper's testbed at the
// paper's noise, through the CLI as a user runs it.
#include <gtest/gtest.h>

#include <cstdio>

#include "cli_chain.h"

namespace {

// The testbed has 9 labelled regions of 50 pixels or more (wall, floor, pipes A-D, the two
// posts, region F). Measured (session 9) with T = 0.8: seed 7 6 correct, seed 8 6 (each 3
// before the planes of one surface were merged, regions that a trimmed plane explains were
// called planes, and the pipes' segments became the pixels their cylinders explain, carried
// on behind the posts). The floor, the wall (cut in pieces by the pipes and posts in front) and
// pipe C (cut in three by the posts) among them. Asserted: at least 5 of 9 on each.
TEST(Segmentation, TestbedHooverCorrectDetections) {
  for (const char* seed : {"7", "8"}) {
    artisan::e2e::ChainRun chain;
    artisan::e2e::scanModelEvalScene(
        "testbed", std::string("hoover") + seed, std::string("--frames 16 --seed ") + seed,
        "--segmentation {dir}/seg.pgm", "--segmentation {dir}/seg.pgm", chain);
    ASSERT_FALSE(chain.eval.is_null());
    const auto& h = chain.eval.at("hoover");
    std::printf(
        "seed %s: %d truth regions, %d machine regions: %d correct, %d over, %d under, "
        "%d missed, %d noise\n",
        seed, h.at("truth_regions").get<int>(), h.at("machine_regions").get<int>(),
        h.at("correct").get<int>(), h.at("over_segmented").get<int>(),
        h.at("under_segmented").get<int>(), h.at("missed").get<int>(), h.at("noise").get<int>());
    EXPECT_EQ(h.at("truth_regions").get<int>(), 9);
    EXPECT_GE(h.at("correct").get<int>(), 5) << "seed " << seed;
  }
}

}  // namespace
