#include "artisan/modeling/moments.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <random>

#include "artisan/modeling/extraction.h"

namespace artisan::modeling {
namespace {

constexpr double kExact = 1e-9;  // exact data, double arithmetic

TEST(PlaneMoments, ExactPlaneHasZeroErrorAndItsNormal) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 0.9).normalized();
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  PlaneMoments m;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 7; ++j) m.add(2.0 * n + 0.1 * i * e1 + 0.13 * j * e2);
  }
  const PlaneFit fit = m.fit();
  EXPECT_NEAR(std::abs(fit.normal_F.dot(n)), 1.0, kExact);
  EXPECT_NEAR(std::abs(fit.offset_m), 2.0, kExact);
  EXPECT_NEAR(m.fitError(), 0.0, kExact);
}

TEST(PlaneMoments, MergingMomentsEqualsMomentsOfTheUnion) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  PlaneMoments a, b, all;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(g(rng), g(rng), 0.1 * g(rng));
    (i % 2 ? a : b).add(p);
    all.add(p);
  }
  EXPECT_NEAR((a + b).fitError(), all.fitError(), kExact);
}

TEST(SmallestEigenvalue, MatchesEigenSolver) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix3d x;
    for (int k = 0; k < 9; ++k) x(k / 3, k % 3) = g(rng);
    const Eigen::Matrix3d a = x * x.transpose();
    const double expected = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues()(0);
    EXPECT_NEAR(smallestEigenvalueSymmetric3(a), expected, 1e-9 * a.norm()) << "trial " << trial;
  }
}

TEST(SmallestEigenvalue, UpperTriangleFormMatchesEigenSolverOnScatterMatrices) {
  std::mt19937 rng(13);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-12.0, 0.0);
  for (int trial = 0; trial < 2000; ++trial) {
    // Planar patches (one tiny eigenvalue), strips, lines (a near double smallest root),
    // isotropic blobs, rank-deficient and indefinite matrices.
    const Eigen::Vector3d scale(std::pow(10.0, u(rng) / 3), std::pow(10.0, u(rng) / 3),
                                std::pow(10.0, u(rng)));
    Eigen::Matrix3d x;
    for (int k = 0; k < 9; ++k) x(k / 3, k % 3) = g(rng);
    const Eigen::Matrix3d rotation = Eigen::HouseholderQR<Eigen::Matrix3d>(x).householderQ();
    Eigen::Vector3d lambda = scale;
    if (trial % 7 == 0) lambda(1) = lambda(2);     // double smallest root
    if (trial % 11 == 0) lambda(2) = 0.0;          // singular
    if (trial % 13 == 0) lambda(2) = -lambda(2);   // indefinite
    if (trial % 17 == 0) lambda.setConstant(2.0);  // a multiple of the identity
    const Eigen::Matrix3d a = rotation * lambda.asDiagonal() * rotation.transpose();
    const double expected = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues()(0);
    const double fast =
        smallestEigenvalueSymmetric3(a(0, 0), a(0, 1), a(0, 2), a(1, 1), a(1, 2), a(2, 2));
    // Both closed forms go through the characteristic polynomial, which loses half the digits
    // at a double root.
    const double tolerance = (trial % 7 == 0 ? 1e-7 : 1e-12) * a.norm();
    EXPECT_NEAR(fast, expected, tolerance) << "trial " << trial;
    // Against the acos/cos closed form the planar merge used before: where that form is itself
    // within the tolerance of the eigen solver, the two agree within twice it (both are that
    // close to the truth); elsewhere the solver above decides. (Trial 819, a double root at 0,
    // caught the fast form returning 0.036 in clang's build: moments.cpp now falls back there.)
    const double old_form = smallestEigenvalueSymmetric3(a);
    if (std::abs(old_form - expected) <= tolerance) {
      EXPECT_NEAR(fast, old_form, 2.0 * tolerance) << "trial " << trial;
    }
  }
}

TEST(QuadricMoments, ExactCylinderGivesItsRadiusBothNormalizations) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const Eigen::Vector3d c(1.0, 2.0, 5.0);
  // The visible side faces the sensor at the origin.
  const Eigen::Vector3d e1 = (-c + c.dot(axis) * axis).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const double radius = 0.08;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 15; ++j) {
      const double th = -1.2 + 2.4 * j / 14.0;  // a partial view, 137 deg of arc
      pts.push_back(c + 0.03 * i * axis + radius * (std::cos(th) * e1 + std::sin(th) * e2));
    }
  }
  for (QuadricNormalization norm :
       {QuadricNormalization::kTaubin, QuadricNormalization::kQuadraticNorm}) {
    ExtractionParams params;
    params.normalization = norm;
    params.refinement = CylinderRefinement::kNone;
    const CylinderFitResult fit = fitCylinder(pts, Eigen::Vector3d::Zero(), 1e-4, params);
    ASSERT_TRUE(fit.ok) << fit.reason;
    EXPECT_NEAR(fit.cylinder.radius_quadric_m, radius, 1e-6);
    EXPECT_NEAR(std::abs(fit.cylinder.axis_direction_F.dot(axis)), 1.0, 1e-9);
  }
}

TEST(QuadricMoments, TooFewPointsIsNotOk) {
  QuadricMoments m;
  for (int i = 0; i < 5; ++i) m.add(Eigen::Vector3d(i, i * i, 1));
  EXPECT_FALSE(m.fit(MomentFrame{}, QuadricNormalization::kTaubin).ok);
}

}  // namespace
}  // namespace artisan::modeling
