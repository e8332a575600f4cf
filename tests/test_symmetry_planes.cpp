// Physics: a vertical impact run as a quarter (mirror planes x = 0 and y = 0) gives the same
// crater and the same energies (times four) as the full 3d target; an oblique one run as a
// half (the plane of incidence y = 0) gives the same energies and the same downrange and
// lateral momentum (times two) as the full target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "run/simulation.hpp"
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

struct ObliqueOutcome {
  EnergyBudget energy;
  double downrange_momentum = 0.0;  ///< sum m v_x of every particle
  double lateral_momentum = 0.0;    ///< sum m |v_y|
  size_t particles = 0;
};
ObliqueOutcome runOblique(bool half) {
  auto j = testutil::smallImpactScene(0.06, 0.005, 0.002);
  j["projectile"]["angle_deg"] = 45;
  if (half) j["symmetry"] = {{"y", true}};
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(0.002, false);
  ObliqueOutcome o;
  const Particles& P = sim.particles();
  for (size_t i = 0; i < P.size(); ++i) {  // fixed order: the same sum on every run
    o.downrange_momentum += P.mass[i] * P.v[i].x();
    o.lateral_momentum += P.mass[i] * std::abs(P.v[i].y());
  }
  o.energy = sim.energyLog().back();
  o.particles = P.size();
  return o;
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

TEST(SymmetryPlanes, ObliqueHalfTargetReproducesTheFullTarget) {
  const ObliqueOutcome full = runOblique(false), half = runOblique(true);
  std::printf("oblique 45 deg, full: %zu particles, KE %.6g J, U %.6g J, p_x %.6g kg m/s; half: %zu particles, "
              "2 KE %.6g J, 2 U %.6g J, 2 p_x %.6g kg m/s\n", full.particles, full.energy.kinetic,
              full.energy.internal, full.downrange_momentum, half.particles, 2 * half.energy.kinetic,
              2 * half.energy.internal, 2 * half.downrange_momentum);
  EXPECT_EQ(full.particles, 2 * half.particles);
  EXPECT_NEAR(2 * half.energy.kinetic / full.energy.kinetic, 1.0, 1e-6);
  EXPECT_NEAR(2 * half.energy.internal / full.energy.internal, 1.0, 1e-6);
  EXPECT_NEAR(2 * half.downrange_momentum / full.downrange_momentum, 1.0, 1e-6);
  EXPECT_NEAR(2 * half.lateral_momentum / full.lateral_momentum, 1.0, 1e-6);
}
