// Physics: individual time steps (numerics.time_steps = "individual", sph/block_integrator.hpp)
// keep what the global step keeps: a plane P-wave at V_p, a quiet unstruck target, the energy
// budget, bit-identical states for any thread count and a bit-identical resume; and the crater
// of the quick scenes is the global step's. Momentum is not kept to round-off (a pair's forces
// act over its two particles' own steps): the free collision keeps it to the bound measured.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "run/simulation.hpp"
#include "sph/block_integrator.hpp"
#include "run_test_support.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

nlohmann::json individual(nlohmann::json j) {
  j["numerics"]["time_steps"] = "individual";
  return j;
}
nlohmann::json globalSteps(nlohmann::json j) {
  j["numerics"]["time_steps"] = "global";
  return j;
}

/// Settle each, strike, and run to t.
void strikeAndRun(std::initializer_list<Simulation*> sims, double t) {
  for (Simulation* s : sims) {
    s->prepareTarget();
    s->strike();
    s->runUntil(t, false);
  }
}

Vec3 momentum(const Particles& P) {
  Vec3 m = Vec3::Zero();
  for (size_t i = 0; i < P.size(); ++i) m += P.mass[i] * P.v[i];
  return m;
}

void expectSameState(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.rho.data(), b.rho.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.u.data(), b.u.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.S.data(), b.S.data(), a.size() * sizeof(Mat3)), 0);
}

/// The first 0.3 ms of a small impact scene with walls, gravity and settling.
Particles shortImpact(const char* geometry) {
  auto j = individual(testutil::smallImpactScene(0.05, 0.005, 0.0005));
  j["geometry"] = geometry;
  j["run"]["settle_time"] = 0.0005;
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(0.0003, false);
  return sim.particles();
}

}  // namespace

TEST(IndividualSteps, OneAndTwoThreadsGiveBitIdenticalStates) {
  for (const char* g : {"3d", "rz"}) {
    omp_set_num_threads(1);
    const Particles a = shortImpact(g);
    omp_set_num_threads(2);
    const Particles b = shortImpact(g);
    expectSameState(a, b);
  }
}

TEST(IndividualSteps, ResumeFromACheckpointIsBitIdentical) {
  auto j = individual(testutil::smallImpactScene(0.05, 0.005, 0.002));
  j["geometry"] = "rz";
  j["run"]["checkpoint_steps"] = 20;
  const Scene s = parseScene(j);
  const std::string file = (std::filesystem::temp_directory_path() / "craterlab_individual_ckpt.bin").string();
  Simulation whole(s);
  whole.prepareTarget();
  whole.strike();
  whole.runUntil(0.002, false);
  Simulation first(s);  // runs part of the way, saving checkpoints, then "dies"
  first.prepareTarget();
  first.strike();
  first.setCheckpointFile(file);
  first.runUntil(0.00113, false);
  // The last checkpoint must be of a step the uninterrupted run took too (not the one cut to
  // land on 1.13 ms).
  ASSERT_NE(first.steps() % 20, 0) << "choose another stopping time";
  Simulation second(s);
  ASSERT_TRUE(second.loadCheckpoint(file));
  EXPECT_LT(second.time(), 0.00113);
  second.runUntil(0.002, false);
  std::filesystem::remove(file);
  EXPECT_EQ(second.steps(), whole.steps());
  expectSameState(second.particles(), whole.particles());
  EXPECT_EQ(second.stepsPerBin(), whole.stepsPerBin());
}

TEST(IndividualSteps, UnstruckTargetStaysQuiet) {
  for (const char* g : {"3d", "rz"}) {
    auto j = individual(testutil::smallImpactScene());
    j["geometry"] = g;
    testutil::expectQuiet(j, std::string(g) + ", individual steps");
  }
}

TEST(IndividualSteps, PlaneWaveTravelsAtVp) {
  // The P-wave test's column (test_pwave.cpp) at 3h, stepped individually.
  const double h = 0.001, P0 = 1e5;
  const int nxy = 6, nz = 400;
  const Material sand = testutil::quartz();
  const double rho = sand.granular.density(P0), vp = sand.granular.vp(P0);
  Particles P;
  const double L = nxy * h;
  testutil::addBlock(P, nxy, nxy, nz, h, Vec3(-0.5 * L, -0.5 * L, 0.0), rho, Vec3::Zero(), 0);
  const double z0 = 0.1, w = 0.008, amp = 1e-5 * vp;
  for (size_t i = 0; i < P.size(); ++i) {
    const double z = P.x[i].z();
    P.v[i].z() = amp * std::exp(-std::pow((z - z0) / w, 2));
    if (z < 3 * h || z > (nz - 3) * h) { P.fixed[i] = 1; P.v[i].setZero(); }
  }
  SolverConfig cfg = testutil::plainConfig(h);
  cfg.support = 3.0;
  cfg.neighbour_signal = true;
  cfg.ghosts = {{GhostRule::Periodic, 0, -0.5 * L, 0.5 * L}, {GhostRule::Periodic, 1, -0.5 * L, 0.5 * L}};
  RateEvaluator ev(cfg, {sand});
  BlockIntegrator integ;
  auto peak = [&]() {
    double best = -1, zb = 0;
    for (size_t i = 0; i < P.size(); ++i)
      if (!P.fixed[i] && P.x[i].z() > z0 + 0.5 * w && P.v[i].z() > best) { best = P.v[i].z(); zb = P.x[i].z(); }
    return zb;
  };
  double t = 0.0;
  const double t1 = 0.03 / vp, t2 = 0.20 / vp;
  while (t < t1) t += integ.cycle(P, ev, t1 - t);
  const double za = peak();
  while (t < t2) t += integ.cycle(P, ev, t2 - t);
  const double c = (peak() - za) / (t2 - t1);
  std::printf("individual steps, support 3h: %.4g m/s against V_p %.4g m/s (%.4f)\n", c, vp, c / vp);
  EXPECT_NEAR(c / vp, 1.0, 0.05);
}

TEST(IndividualSteps, FreeCollisionKeepsMomentumToTheMeasuredBound) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  SolverConfig cfg = testutil::plainConfig(0.002);
  cfg.neighbour_signal = true;
  RateEvaluator ev(cfg, {sand, testutil::polycarbonate()});
  BlockIntegrator integ;
  const Vec3 p0 = momentum(P);
  double scale = 0.0;
  for (size_t i = 0; i < P.size(); ++i) scale += P.mass[i] * P.v[i].norm();
  double t = 0.0;
  while (t < 2e-4) t += integ.cycle(P, ev, 2e-4 - t);
  const double drift = (momentum(P) - p0).norm() / scale;
  long steps = 0;
  for (long k : integ.steps_per_bin) steps += k;
  std::printf("free collision, individual steps: momentum drift %.3g of sum m|v|, %ld particle steps\n", drift, steps);
  EXPECT_GT(steps, 50L * long(P.size()));
  EXPECT_LT(drift, 2e-3);
}

TEST(IndividualSteps, QuickScenesKeepTheGlobalCraterAndTheEnergyBudget) {
  for (const char* g : {"rz", "3d"}) {
    auto j = testutil::smallImpactScene(0.06, 0.005, 0.005);
    j["geometry"] = g;
    if (std::string(g) == "3d") j["symmetry"] = {{"x", true}, {"y", true}};
    Simulation global(parseScene(globalSteps(j))), ind(parseScene(individual(j)));
    strikeAndRun({&global, &ind}, 0.005);
    const CraterMetrics a = global.crater(), b = ind.crater();
    std::printf("[%s] 5 ms: R_rim %.4f / %.4f cm, d_c %.4f / %.4f cm, energy error %.3g%% / %.3g%%, %ld / %ld steps\n",
                g, 100 * a.rim_radius, 100 * b.rim_radius, 100 * a.depth, 100 * b.depth, 100 * global.energyError(),
                100 * ind.energyError(), global.steps(), ind.steps());
    EXPECT_NEAR(b.rim_radius, a.rim_radius, 0.5 * 0.005);  // within half a profile bin
    EXPECT_NEAR(b.depth, a.depth, 0.5 * 0.005);
    EXPECT_LT(ind.energyError(), global.energyError() + 0.005);  // within 0.5 percentage points
    EXPECT_EQ(ind.energyDeficit(), 0.0);
    EXPECT_LT(ind.steps(), global.steps() / 5);
  }
}

// The peaks (core pressure, pressure envelope, accelerations) see each particle at the end of
// each of its own steps, not only where a cycle ends: the contact's peak lasts a few
// microseconds, about one cycle. Sampled at the cycles' ends alone, the 100 m/s reference
// scene's core read 31 MPa at 7.3 us against the global scheme's 68.6 MPa at 3.7 us.
TEST(IndividualSteps, TheCorePeakIsTheGlobalSchemes) {
  auto j = testutil::smallImpactScene(0.04, 0.0025, 4e-5);
  j["geometry"] = "rz";
  j["run"]["settle_time"] = 0.0005;
  Simulation global(parseScene(globalSteps(j))), ind(parseScene(individual(j)));
  strikeAndRun({&global, &ind}, 4e-5);
  const CorePressureResult a = global.diagnostics().finish(global.crater()).core;
  const CorePressureResult b = ind.diagnostics().finish(ind.crater()).core;
  std::printf("core peak: global %.2f MPa at %.2f us (%ld steps), individual %.2f MPa at %.2f us (%ld cycles)\n",
              a.peak / 1e6, a.t_peak * 1e6, global.steps(), b.peak / 1e6, b.t_peak * 1e6, ind.steps());
  ASSERT_TRUE(a.resolved && b.resolved);
  EXPECT_NEAR(b.peak, a.peak, 0.05 * a.peak);
  EXPECT_NEAR(b.t_peak, a.t_peak, 1e-6);
  EXPECT_LT(ind.steps(), global.steps() / 3);  // several particle steps per cycle: the case in point
}
