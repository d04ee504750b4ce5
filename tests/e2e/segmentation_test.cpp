// The model's segmentation (artisan model --segmentation) scored by Hoover et al.'s metrics
// against the scan's label image (artisan eval --segmentation), on the paper's testbed at the
// paper's noise, through the CLI as a user runs it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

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

// Hoover et al.'s ground truth is surfaces: `artisan scan` also writes frame-NNN-surface.pgm
// (each face of a box, a cylinder's side and caps), and `artisan eval --surface-labels` scores
// the segmentation against it as well. On the testbed the posts' and region F's side faces are
// under 50 pixels, so the scored regions are the same 9 (measured on seed 7: 6 correct against
// either). Bad surface labels are one-line errors.
TEST(Segmentation, TestbedHooverAgainstSurfaces) {
  artisan::e2e::ChainRun chain;
  artisan::e2e::scanModelEvalScene(
      "testbed", "hoover_surfaces", "--frames 16 --seed 7", "--segmentation {dir}/seg.pgm",
      "--segmentation {dir}/seg.pgm --surface-labels {dir}/frame-000-surface.pgm", chain);
  ASSERT_FALSE(chain.eval.is_null());
  const auto& objects = chain.eval.at("hoover");
  const auto& surfaces = chain.eval.at("hoover_surfaces");
  std::printf("seed 7: objects %d of %d correct, surfaces %d of %d\n",
              objects.at("correct").get<int>(), objects.at("truth_regions").get<int>(),
              surfaces.at("correct").get<int>(), surfaces.at("truth_regions").get<int>());
  EXPECT_EQ(surfaces.at("truth_regions").get<int>(), 9);
  EXPECT_GE(surfaces.at("correct").get<int>(), 5);

  const std::string d = chain.dir.string();
  const std::string eval = "eval " + d + "/world.json --truth testbed --labels " + d +
                           "/frame-000-label.pgm --segmentation " + d + "/seg.pgm";
  const auto message = [&](const std::string& args) {
    const std::string err = d + "/err.txt";
    EXPECT_EQ(artisan::e2e::runCli(eval + " " + args + " > /dev/null 2> " + err), 1) << args;
    std::ifstream in(err);
    std::string line;
    std::getline(in, line);
    return line;
  };
  // The object label image given as surfaces: its values are objects, not surfaces of them.
  const std::string swapped = message("--surface-labels " + d + "/frame-000-label.pgm");
  EXPECT_NE(swapped.find("frame-000-label.pgm: pixel"), std::string::npos) << swapped;
  {
    std::ofstream small(d + "/small.pgm", std::ios::binary);
    small << "P5\n2 2\n65535\n" << std::string(8, '\0');
  }
  const std::string size = message("--surface-labels " + d + "/small.pgm");
  EXPECT_NE(size.find("2x2 does not match"), std::string::npos) << size;
}

}  // namespace
