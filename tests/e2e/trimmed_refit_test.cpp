// The trimmed refit (artisan model --trimmed-refit, ExtractionParams::trimmed_refit) on the
// paper's testbed at the paper's noise, through the CLI. On seed 1 pipe B's lower quadric region
// also holds a strip of the post under it (about 15% of its points), and its least-squares
// cylinder goes to a radius of hundreds of metres: B is missed. Fitted again by least trimmed
// squares, without the strip, B is found.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cli_chain.h"

namespace {

using artisan::e2e::cylinderRow;

TEST(TrimmedRefit, TestbedPipeBComesBackOnSeed1) {
  artisan::e2e::ChainRun plain;
  artisan::e2e::scanModelEvalScene("testbed", "trimmed_plain", "--frames 16 --seed 1", "", "",
                                   plain);
  artisan::e2e::ChainRun trimmed;
  artisan::e2e::scanModelEvalScene("testbed", "trimmed_on", "--frames 16 --seed 1",
                                   "--trimmed-refit", "", trimmed);
  ASSERT_FALSE(plain.eval.is_null());
  ASSERT_FALSE(trimmed.eval.is_null());
  const nlohmann::json* b_plain = cylinderRow(plain.eval, "pipe-B");
  const nlohmann::json* b_on = cylinderRow(trimmed.eval, "pipe-B");
  ASSERT_NE(b_plain, nullptr);
  ASSERT_NE(b_on, nullptr);
  // The premise: the default chain misses B on this seed.
  EXPECT_FALSE(b_plain->at("found").get<bool>());
  ASSERT_TRUE(b_on->at("found").get<bool>());
  const double error_m = b_on->at("radius_error_m").get<double>();
  std::printf("pipe B with --trimmed-refit: r %.4f m (error %+.1f mm); false cylinders %zu\n",
              b_on->at("radius_m").get<double>(), 1e3 * error_m,
              trimmed.eval.at("false_cylinders").size());
  // Measured +2.1 mm (session 12); the default chain's B on other seeds is within 5.2 mm.
  EXPECT_LT(std::abs(error_m), 0.006);
  EXPECT_TRUE(cylinderRow(trimmed.eval, "pipe-C")->at("found").get<bool>());
  EXPECT_TRUE(trimmed.eval.at("false_cylinders").empty());
}

}  // namespace
