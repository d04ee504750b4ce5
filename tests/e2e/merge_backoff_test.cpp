// The merge back-off (artisan model --merge-backoff, modeling/region_split.h) on the paper's
// testbed at the paper's noise, through the CLI. On seed 2 the planar stage cuts pipe B
// (8 cm, 7 pixels across) lengthwise into a top and a bottom strip, and the quadric stage joins
// the top strip to pipe A's front and the bottom one to post-2 before the strips meet: neither
// region's cylinder converges and B is missed. Undoing those merges and trying the strips
// together gives B back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cli_chain.h"

namespace {

using artisan::e2e::cylinderRow;

TEST(MergeBackoff, TestbedPipeBComesBackOnSeed2) {
  artisan::e2e::ChainRun plain;
  artisan::e2e::scanModelEvalScene("testbed", "backoff_plain", "--frames 16 --seed 2", "", "",
                                   plain);
  artisan::e2e::ChainRun backoff;
  artisan::e2e::scanModelEvalScene("testbed", "backoff_on", "--frames 16 --seed 2",
                                   "--merge-backoff", "", backoff);
  ASSERT_FALSE(plain.eval.is_null());
  ASSERT_FALSE(backoff.eval.is_null());
  const nlohmann::json* b_plain = cylinderRow(plain.eval, "pipe-B");
  const nlohmann::json* b_on = cylinderRow(backoff.eval, "pipe-B");
  ASSERT_NE(b_plain, nullptr);
  ASSERT_NE(b_on, nullptr);
  // The premise: the default chain misses B on this seed.
  EXPECT_FALSE(b_plain->at("found").get<bool>());
  ASSERT_TRUE(b_on->at("found").get<bool>());
  const double error_m = b_on->at("radius_error_m").get<double>();
  std::printf("pipe B with --merge-backoff: r %.4f m (error %+.1f mm); false cylinders %zu\n",
              b_on->at("radius_m").get<double>(), 1e3 * error_m,
              backoff.eval.at("false_cylinders").size());
  // Measured +0.4 mm; B's reported radius sigma is about 1 mm.
  EXPECT_LT(std::abs(error_m), 0.004);
  // Pipe C, found either way, stays.
  EXPECT_TRUE(cylinderRow(backoff.eval, "pipe-C")->at("found").get<bool>());
  EXPECT_TRUE(backoff.eval.at("false_cylinders").empty());
}

}  // namespace
