// Unit: the energy partition (energy.csv's viscous_heat_J and deviatoric_work_J). The viscous and
// deviatoric parts of u are integrated beside it (docs/model.md 1's Pi and S terms of du/dt); they
// must be those terms, sign-definite where the physics says so, and zero where the term is off.
#include <gtest/gtest.h>

#include "measure/energy.hpp"
#include "sph/integrator.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

double kinetic(const Particles& P) {
  double k = 0.0;
  for (size_t i = 0; i < P.size(); ++i) k += 0.5 * P.mass[i] * P.v[i].squaredNorm();
  return k;
}

/// Two blocks of dilated sand (rho below rho_0: no pressure, hence no strength, Y = f p = 0)
/// meeting head-on: only the artificial viscosity acts, so all the kinetic energy lost is
/// viscous heat.
Particles dustCollision(const Material& sand, bool rz, double h) {
  Particles P;
  const double rho = 0.6 * sand.granular.rho0();
  if (!rz) {
    testutil::addBlock(P, 6, 6, 4, h, Vec3(0, 0, -4 * h), rho, Vec3(0, 0, 20.0), 0);
    testutil::addBlock(P, 6, 6, 4, h, Vec3(0, 0, 0), rho, Vec3(0, 0, -20.0), 0);
    return P;
  }
  for (int k = -4; k < 4; ++k)
    for (int i = 0; i < 6; ++i) {
      const double r = (i + 0.5) * h;
      P.add(Vec3(r, 0, (k + 0.5) * h), Vec3(0, 0, k < 0 ? 20.0 : -20.0), rho, 2 * M_PI * r * rho * h * h, 0, false,
            kTarget);
    }
  return P;
}

void expectAllHeatViscous(bool rz) {
  const Material sand = testutil::quartz();
  const double h = 0.002;
  Particles P = dustCollision(sand, rz, h);
  SolverConfig cfg = testutil::plainConfig(h);
  if (rz) {
    cfg.geometry = Geometry::RZ;
    cfg.ghosts = {{GhostRule::Mirror, 0, 0.0, 0.0}};
  }
  RateEvaluator ev(cfg, {sand});
  Integrator integ;
  const double k0 = kinetic(P);
  for (int s = 0; s < 400; ++s) integ.step(P, ev, 1e-7);  // 40 us
  double rho_max = 0.0;
  for (double r : P.rho) rho_max = std::max(rho_max, r);
  ASSERT_LT(rho_max, sand.granular.rho0()) << "the dust was compressed into pressure: the premise is gone";
  const EnergyBudget e = energyBudget(P, 0.0, 0.0, 0.0);
  EXPECT_GT(e.viscous_heat, 0.1 * k0);  // the collision has really dissipated
  EXPECT_NEAR(k0 - e.kinetic, e.viscous_heat, 1e-6 * k0);  // the step's energy error: 6e-8 (3d), 2.5e-7 (rz)
  for (size_t i = 0; i < P.size(); ++i) {
    EXPECT_EQ(P.u_viscous[i], P.u[i]) << "particle " << i;  // the same sum, term for term
    EXPECT_EQ(P.u_deviatoric[i], 0.0) << "particle " << i;
  }
}

/// The polycarbonate block striking sand (test_support.hpp) after `steps` steps under `cfg`.
Particles strikeFor(const SolverConfig& cfg, int steps) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  RateEvaluator ev(cfg, {sand, testutil::polycarbonate()});
  Integrator integ;
  for (int s = 0; s < steps; ++s) integ.step(P, ev, 1.0);
  return P;
}

}  // namespace

TEST(EnergyPartition, AllHeatIsViscousWhenNothingCarriesStress3D) { expectAllHeatViscous(false); }
TEST(EnergyPartition, AllHeatIsViscousWhenNothingCarriesStressRZ) { expectAllHeatViscous(true); }

TEST(EnergyPartition, ViscousHeatIsNonNegativeOnEveryParticle) {
  // In 3d each pair's viscous heating, -(m_j / 2) Pi (v_j - v_i) . grad_i W, is >= 0: Pi > 0 only
  // for approaching pairs, and then (v_j - v_i) . grad_i W < 0 (docs/model.md 1).
  const Particles P = strikeFor(testutil::plainConfig(0.002), 300);
  const EnergyBudget e = energyBudget(P, 0.0, 0.0, 0.0);
  EXPECT_GT(e.viscous_heat, 0.0);
  EXPECT_NE(e.deviatoric_work, 0.0);
  for (size_t i = 0; i < P.size(); ++i) EXPECT_GE(P.u_viscous[i], 0.0) << "particle " << i;
}

TEST(EnergyPartition, NoViscousHeatWithoutViscosity) {
  SolverConfig cfg = testutil::plainConfig(0.002);
  cfg.alpha = cfg.beta = 0.0;
  const Particles P = strikeFor(cfg, 100);
  const EnergyBudget e = energyBudget(P, 0.0, 0.0, 0.0);
  EXPECT_NE(e.internal, 0.0);
  EXPECT_NE(e.deviatoric_work, 0.0);
  for (size_t i = 0; i < P.size(); ++i) EXPECT_EQ(P.u_viscous[i], 0.0) << "particle " << i;
}
