// Physics: an unstruck lithostatic target stays quiet (issue 2: 3d, h = 0.5 cm, 50 ms).
#include <gtest/gtest.h>

#include <cstdio>

#include "run/simulation.hpp"
#include "scene/setup.hpp"
#include "run_test_support.hpp"
#include "test_support.hpp"

using namespace crater;

using testutil::expectQuiet;

TEST(QuietTarget, ThreeDLithostaticTargetStaysQuiet) { expectQuiet(testutil::smallImpactScene(), "3d"); }

// Before the r-z strain rate carried the weights of the r-weighted momentum sum this reached
// 7.8 g (measured); the same threshold as in 3d applies.
TEST(QuietTarget, RZLithostaticTargetStaysQuiet) {
  auto j = testutil::smallImpactScene();
  j["geometry"] = "rz";
  expectQuiet(j, "rz");
}

// The jitter of replicates (resolution.jitter, study.hpp): the settling takes it up, so a
// jittered target is as quiet as the lattice. The largest allowed amplitude, in rz.
TEST(QuietTarget, AJitteredTargetStaysQuiet) {
  auto j = testutil::smallImpactScene();
  j["geometry"] = "rz";
  j["resolution"]["jitter"] = 0.25;
  j["resolution"]["seed"] = 3;
  expectQuiet(j, "rz, jitter 0.25 h");
}

TEST(QuietTarget, TheJitterMovesEachMovingParticleWithinItsAmplitudeAndDependsOnlyOnTheSeed) {
  auto j = testutil::smallImpactScene();
  j["projectile"] = nullptr;
  const Scene plain = parseScene(j);
  auto built = [&](double jitter, long seed) {
    auto k = j;
    k["resolution"]["jitter"] = jitter;
    k["resolution"]["seed"] = seed;
    const Scene s = parseScene(k);
    Particles P;
    buildTarget(s, s.targetMaterial(), P);
    return P;
  };
  Particles lattice;
  buildTarget(plain, plain.targetMaterial(), lattice);
  const Particles a = built(0.1, 1), b = built(0.1, 1), c = built(0.1, 2);
  ASSERT_EQ(a.size(), lattice.size());
  double largest = 0.0;
  size_t moved = 0, differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec3 d = a.x[i] - lattice.x[i];
    if (lattice.fixed[i]) {
      EXPECT_EQ(d.norm(), 0.0) << "the wall stays on the lattice";
    }
    largest = std::max(largest, d.cwiseAbs().maxCoeff());
    moved += d.norm() > 0.0;
    differ += (a.x[i] - c.x[i]).norm() > 0.0;
    EXPECT_EQ(a.x[i], b.x[i]) << "the same seed, the same lattice";
  }
  EXPECT_LE(largest, 0.1 * plain.h);
  EXPECT_GT(largest, 0.09 * plain.h);
  EXPECT_GT(moved, a.size() / 2);
  EXPECT_GT(differ, a.size() / 2);
}
