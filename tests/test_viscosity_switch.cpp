// Unit: the Morris & Monaghan (1997) viscosity switch (docs/model.md 1b). Its factor f = alpha_i /
// alpha rises under compression and decays at rest at the stated rates; its Balsara limiter
// leaves uniform compression's source and cuts it in a rotating flow; the pair viscosity
// scales with the pair's mean factor and nothing else; a collision with the switch on still
// conserves momentum to round-off; the published scheme leaves the factor at 1; a run with the
// switch is bit-identical for 1 and 2 threads and on resume, the factor included.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "run/simulation.hpp"
#include "sph/integrator.hpp"
#include "run_test_support.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
const double kH = 0.002, kP0 = 1e5, kEps = 50.0;  // spacing [m], pressure [Pa], compression rate [1/s]

/// A 3d block of quartz under the uniform compression v = -eps (x - centre), factor f everywhere.
Particles compressedBlock(const Material& sand, double eps, double f) {
  Particles P;
  const int n = 12;
  testutil::addBlock(P, n, n, n, kH, Vec3::Zero(), sand.granular.density(kP0), Vec3::Zero(), 0);
  const Vec3 centre = Vec3::Constant(0.5 * n * kH);
  for (size_t i = 0; i < P.size(); ++i) {
    P.v[i] = -eps * (P.x[i] - centre);
    P.visc_factor[i] = f;
  }
  return P;
}
/// The particles at least two smoothing lengths inside the block's faces (a full neighbourhood).
bool interior(const Vec3& x) {
  const double lo = 2.0 * kH, hi = 12 * kH - 2.0 * kH;
  return (x.array() > lo).all() && (x.array() < hi).all();
}
SolverConfig switchConfig() {
  SolverConfig c = testutil::plainConfig(kH);
  c.viscosity_switch = true;
  c.visc_factor_min = 0.1;
  c.switch_decay = 0.2;
  return c;
}
}  // namespace

TEST(ViscositySwitch, CompressionRaisesTheFactorAndRestLetsItDecay) {
  const Material sand = testutil::quartz();
  const SolverConfig cfg = switchConfig();
  // Compression at the floor: df/dt = -div v (1 - f_min), no decay term; div v is the
  // continuity equation's (drho/dt = -rho div v), about -3 eps (the plain gradient of the 2h
  // kernel at spacing h gives 85% of it).
  {
    RateEvaluator ev(cfg, {sand});
    Particles P = compressedBlock(sand, kEps, cfg.visc_factor_min);
    Rates out;
    ev.evaluate(P, out);
    int n = 0;
    for (size_t i = 0; i < P.size(); ++i) {
      const double div = -out.drho[i] / P.rho[i];
      const double expected = -div * (1.0 - cfg.visc_factor_min);
      EXPECT_NEAR(out.dvisc_factor[i], expected, 1e-12 * std::abs(expected)) << "particle " << i;
      if (!interior(P.x[i])) continue;
      ++n;
      EXPECT_NEAR(div, -3.0 * kEps, 0.2 * 3.0 * kEps) << "particle " << i;
    }
    EXPECT_GT(n, 300);
  }
  // At rest at f = 1: df/dt = -(1 - f_min) decay c / h, with c the floored bulk sound speed.
  {
    RateEvaluator ev(cfg, {sand});
    Particles P = compressedBlock(sand, 0.0, 1.0);
    Rates out;
    ev.evaluate(P, out);
    const double c = sand.granular.bulk_sound_speed(kP0, sand.granular.density(kP0));
    const double expected = -(1.0 - cfg.visc_factor_min) * cfg.switch_decay * c / kH;
    for (size_t i = 0; i < P.size(); ++i) EXPECT_NEAR(out.dvisc_factor[i], expected, 1e-9 * std::abs(expected));
  }
}

TEST(ViscositySwitch, BalsaraLimiterLeavesCompressionAndCutsTheSourceInShear) {
  // "morris_monaghan_balsara": the source max(-div v, 0) (1 - f) times xi = |div| / (|div| +
  // |curl| + 1e-4 c / h). Uniform compression has no curl: xi is |div| / (|div| + 1e-4 c / h).
  // Add a rigid rotation of rate Omega = 10 eps about z: div v is unchanged, |curl| = 2 Omega
  // (times the plain gradient's scale, the measured div over -3 eps), and xi falls to ~0.13.
  const Material sand = testutil::quartz();
  SolverConfig plain = switchConfig(), limited = switchConfig();
  limited.balsara_limiter = true;
  const double c = sand.granular.bulk_sound_speed(kP0, sand.granular.density(kP0));
  const double floor_rate = 1e-4 * c / kH;
  for (const double omega : {0.0, 10.0 * kEps}) {
    Particles P = compressedBlock(sand, kEps, 0.1);
    const Vec3 centre = Vec3::Constant(0.5 * 12 * kH);
    for (size_t i = 0; i < P.size(); ++i) {
      const Vec3 d = P.x[i] - centre;
      P.v[i] += omega * Vec3(-d.y(), d.x(), 0.0);  // Omega z x d
    }
    RateEvaluator ev_plain(plain, {sand}), ev_lim(limited, {sand});
    Rates a, b;
    ev_plain.evaluate(P, a);
    ev_lim.evaluate(P, b);
    int n = 0;
    for (size_t i = 0; i < P.size(); ++i) {
      if (!interior(P.x[i])) continue;
      ++n;
      const double div = -a.drho[i] / P.rho[i];
      const double curl = 2.0 * omega * div / (-3.0 * kEps);
      const double xi = std::abs(div) / (std::abs(div) + curl + floor_rate);
      ASSERT_GT(a.dvisc_factor[i], 0.0);
      EXPECT_NEAR(b.dvisc_factor[i] / a.dvisc_factor[i], xi, (omega == 0.0 ? 1e-9 : 0.03) * xi) << "particle " << i;
      if (omega > 0.0) {
        EXPECT_LT(b.dvisc_factor[i], 0.2 * a.dvisc_factor[i]);
      }
    }
    EXPECT_GT(n, 300);
  }
}

TEST(ViscositySwitch, PairViscosityScalesWithTheMeanFactorOnly) {
  // Under compression every pair approaches: the viscous heat with f = 0.3 everywhere is 0.3 of
  // the published scheme's, particle by particle, and the published scheme ignores the field.
  const Material sand = testutil::quartz();
  SolverConfig pub = testutil::plainConfig(kH), sw = switchConfig();
  RateEvaluator ev_pub(pub, {sand}), ev_sw(sw, {sand});
  Particles P = compressedBlock(sand, kEps, 0.3);
  Rates a, b;
  ev_pub.evaluate(P, a);
  ev_sw.evaluate(P, b);
  int heated = 0;
  for (size_t i = 0; i < P.size(); ++i) {
    EXPECT_EQ(a.dvisc_factor[i], 0.0);
    if (a.du_viscous[i] <= 0.0) continue;
    ++heated;
    EXPECT_NEAR(b.du_viscous[i], 0.3 * a.du_viscous[i], 1e-12 * a.du_viscous[i]) << "particle " << i;
  }
  EXPECT_GT(heated, 1000);
}

TEST(ViscositySwitch, MomentumToRoundOffInAFreeCollisionWithTheSwitchOn) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  for (size_t i = 0; i < P.size(); ++i) P.visc_factor[i] = 0.1 + 0.9 * double(i % 7) / 6.0;  // unequal pairs
  RateEvaluator ev(switchConfig(), {sand, testutil::polycarbonate()});
  Integrator integ;
  double scale = 0.0;
  const Vec3 p0 = testutil::momentum(P, &scale);
  double f_max = 0.0;
  for (int s = 0; s < 300; ++s) {
    integ.step(P, ev, 1.0);
    for (size_t i = 0; i < P.size(); ++i)
      if (P.body[i] == kTarget) f_max = std::max(f_max, P.visc_factor[i]);
  }
  EXPECT_LT((testutil::momentum(P) - p0).norm(), 1e-13 * scale);
  EXPECT_GT(f_max, 0.9) << "the shock raised the sand's factor";
}

namespace {
Scene switchScene() {
  // h = r_p / 2 (two rings across the projectile, as the reference scene), 4 cm target.
  auto j = testutil::smallImpactScene(0.04, 0.0025, 0.002);
  j["geometry"] = "rz";
  j["viscosity"] = {{"scheme", "morris_monaghan"}};
  j["run"]["settle_time"] = 0.0005;
  j["run"]["checkpoint_steps"] = 20;
  return parseScene(j);
}
Particles runTo(const Scene& s, double t) { return testutil::runScene(s, t).particles(); }
}  // namespace

TEST(ViscositySwitch, RunIsThreadIndependentAndResumesBitIdentically) {
  const Scene s = switchScene();
  omp_set_num_threads(1);
  const Particles one = runTo(s, 0.002);
  omp_set_num_threads(2);
  const Simulation whole = testutil::runScene(s, 0.002);
  const Particles& two = whole.particles();
  testutil::expectSameState(one, two);
  // The factor moved: 0.1 ms after the strike the shocked sand's is above the floor (0.1), the
  // projectile's stays at 1; by 2 ms, long after the shock, the sand's has decayed towards it.
  auto extremes = [](const Particles& P, double& sand_max, double& proj_min) {
    sand_max = 0.0;
    proj_min = 1.0;
    for (size_t i = 0; i < P.size(); ++i) {
      if (P.body[i] == kProjectile) proj_min = std::min(proj_min, P.visc_factor[i]);
      else if (!P.fixed[i]) sand_max = std::max(sand_max, P.visc_factor[i]);
    }
  };
  double sand_max = 0.0, proj_min = 0.0;
  extremes(runTo(s, 0.0001), sand_max, proj_min);
  std::printf("0.1 ms: largest sand factor %.3f, smallest projectile factor %.3f\n", sand_max, proj_min);
  EXPECT_GT(sand_max, 0.15);
  EXPECT_EQ(proj_min, 1.0);
  extremes(two, sand_max, proj_min);
  std::printf("2 ms: largest sand factor %.3f\n", sand_max);
  EXPECT_LT(sand_max, 0.15);

  testutil::expectResumeIsBitIdentical(s, 0.00113, 0.002, whole, "craterlab_switch");
}
