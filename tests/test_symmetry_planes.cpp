// Physics: a vertical impact run as a quarter (mirror planes x = 0 and y = 0) gives the same
// crater and the same energies (times four) as the full 3d target.
#include <gtest/gtest.h>

#include <cstdio>

#include "simulation.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
struct Outcome {
  CraterMetrics crater;
  EnergyBudget energy;
  size_t particles;
};
Outcome runScene(bool quarter) {
  auto j = testutil::smallImpactScene(0.06, 0.005, 0.002);
  if (quarter) j["symmetry"] = {{"x", true}, {"y", true}};
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(0.002, false);
  return {sim.crater(), sim.energyLog().back(), sim.particles().size()};
}
}  // namespace

TEST(SymmetryPlanes, QuarterTargetReproducesTheFullTarget) {
  const Outcome full = runScene(false), quarter = runScene(true);
  std::printf("full: %zu particles, R_rim %.6g m, d_c %.6g m, KE %.6g J; quarter: %zu particles, R_rim %.6g m, "
              "d_c %.6g m, 4 KE %.6g J\n", full.particles, full.crater.rim_radius, full.crater.depth,
              full.energy.kinetic, quarter.particles, quarter.crater.rim_radius, quarter.crater.depth,
              4 * quarter.energy.kinetic);
  EXPECT_EQ(full.particles, 4 * quarter.particles);
  EXPECT_NEAR(quarter.crater.rim_radius / full.crater.rim_radius, 1.0, 1e-6);
  EXPECT_NEAR(quarter.crater.depth / full.crater.depth, 1.0, 1e-6);
  EXPECT_NEAR(4 * quarter.energy.kinetic / full.energy.kinetic, 1.0, 1e-6);
  EXPECT_NEAR(4 * quarter.energy.internal / full.energy.internal, 1.0, 1e-6);
}
