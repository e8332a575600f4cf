// Behaviour: r-z rings stay in their half-plane. Every ring of an r-z run lies at y = 0 with no
// theta velocity, and its r-theta and theta-z shear stresses stay 0, exactly, through an impact
// with gravity, walls, settling, the graded lattice and either time-step scheme. The r-z pair
// loop relies on it: it leaves every y (theta) component out of its sums (pair_terms.hpp, dot3),
// which is the full sum to the bit only while those components are 0.
#include <gtest/gtest.h>

#include <cstdio>

#include "run/simulation.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

/// The largest |y|, |v_y|, |S_xy|, |S_yz| over the rings of scene j after t.
double largestThetaPart(nlohmann::json j, double t, size_t& rings) {
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(t, false);
  const Particles& P = sim.particles();
  rings = P.size();
  double worst = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    for (double q : {P.x[i].y(), P.v[i].y(), P.S[i](0, 1), P.S[i](1, 0), P.S[i](1, 2), P.S[i](2, 1)})
      worst = std::max(worst, std::abs(q));
  return worst;
}

}  // namespace

TEST(RZHalfPlane, RingsKeepNoThetaComponentThroughAnImpact) {
  auto uniform = testutil::smallImpactScene(0.05, 0.005, 0.002);
  uniform["geometry"] = "rz";
  uniform["run"]["settle_time"] = 0.0005;
  auto graded = testutil::gradedRzScene();
  graded["run"]["end_time"] = 0.002;
  graded["run"]["settle_time"] = 0.0005;
  for (const char* steps : {"individual", "global"})
    for (auto* j : {&uniform, &graded}) {
      (*j)["numerics"]["time_steps"] = steps;
      size_t rings = 0;
      const double worst = largestThetaPart(*j, 0.002, rings);
      std::printf("rz, %s steps, %s: %zu rings, largest theta component after 2 ms %.3g\n", steps,
                  j == &uniform ? "uniform" : "graded", rings, worst);
      EXPECT_GT(rings, 50u);
      EXPECT_EQ(worst, 0.0) << steps << (j == &uniform ? " uniform" : " graded");
    }
}
