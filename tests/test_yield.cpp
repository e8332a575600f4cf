// Unit: radial return of Drucker-Prager and von Mises (docs/model.md section 2).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "materials/yield.hpp"

using namespace crater;

namespace {
Eigen::Matrix3d randomDeviator(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::Matrix3d S;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) S(a, b) = S(b, a) = n(rng);
  S -= S.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return S;
}
}  // namespace

TEST(Yield, DruckerPragerKeepsSqrtJ2BelowFrictionTimesPressure) {
  std::mt19937 rng(7);
  const DruckerPrager dp{0.63};
  for (int k = 0; k < 1000; ++k) {
    const double p = std::pow(10.0, 1 + 6 * (k % 10) / 10.0);
    Eigen::Matrix3d S = randomDeviator(rng, p);
    const Eigen::Matrix3d before = S;
    radialReturn(S, dp.strength(p));
    EXPECT_LE(std::sqrt(secondInvariant(S)), 0.63 * p * (1 + 1e-12));
    if (std::sqrt(secondInvariant(before)) <= 0.63 * p) EXPECT_EQ(S, before);  // inside: untouched
    else EXPECT_NEAR(std::sqrt(secondInvariant(S)), 0.63 * p, 1e-9 * p);       // outside: onto the surface
    // Radial: direction kept.
    EXPECT_NEAR((S.normalized() - before.normalized()).norm(), 0.0, 1e-12);
  }
  Eigen::Matrix3d S = randomDeviator(rng, 1.0);
  radialReturn(S, dp.strength(0.0));  // cohesionless at zero pressure: no shear strength
  EXPECT_EQ(S.norm(), 0.0);
  EXPECT_NEAR(DruckerPrager::frictionFromRepose(M_PI / 6), 2 * std::sqrt(2.0) * 0.5 / 2.5, 1e-15);
}

TEST(Yield, VonMisesKeepsSqrtJ2BelowY) {
  std::mt19937 rng(11);
  const VonMises vm{66e6};
  for (int k = 0; k < 500; ++k) {
    Eigen::Matrix3d S = randomDeviator(rng, 1e8);
    radialReturn(S, vm.strength(123.0));
    EXPECT_LE(std::sqrt(secondInvariant(S)), 66e6 * (1 + 1e-12));
  }
}
