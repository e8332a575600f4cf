// Physics: the tensionless contact (`numerics.contact = "tensionless"`, docs/model.md 1d). A
// projectile in tension leaving loose sand drags the sand after it with the paper's bonded
// pairs, and never lifts it with the tensionless contact; a collision with it keeps momentum
// to round-off; the scene field is canonical only where chosen.
#include <gtest/gtest.h>

#include "scene/scene.hpp"
#include "sph/integrator.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
/// Loose sand at rho_0 (no pressure, no strength) at rest below z = 0 and a polycarbonate block
/// on it, stretched (density 0.01% below its own: in tension), leaving at 1 m/s; 20 steps, no
/// gravity. Returns the sand's fastest upward speed (towards the projectile).
double sandRiseAfterTheProjectileLeaves(bool tensionless) {
  const Material sand = testutil::quartz(), pc = testutil::polycarbonate();
  const double h = 0.002;
  Particles P;
  testutil::addBlock(P, 6, 6, 4, h, Vec3(0, 0, -4 * h), sand.granular.rho0(), Vec3::Zero(), 0, kTarget);
  const size_t n_sand = P.size();
  testutil::addBlock(P, 4, 4, 3, h, Vec3(h, h, 0.0), 0.9999 * pc.elastic.rho_ref, Vec3(0, 0, 1.0), 1, kProjectile);
  SolverConfig cfg = testutil::plainConfig(h);
  cfg.tensionless_contact = tensionless;
  RateEvaluator ev(cfg, {sand, pc});
  Integrator integ;
  for (int s = 0; s < 20; ++s) integ.step(P, ev, 1.0);
  double rise = 0.0;
  for (size_t i = 0; i < n_sand; ++i) rise = std::max(rise, P.v[i].z());
  return rise;
}
}  // namespace

TEST(TensionlessContact, AProjectileInTensionPullsLooseSandOnlyWhenBonded) {
  const double bonded = sandRiseAfterTheProjectileLeaves(false), open = sandRiseAfterTheProjectileLeaves(true);
  std::printf("sand's fastest rise after 20 steps: bonded %.3g m/s, tensionless %.3g m/s\n", bonded, open);
  // Bonded: the projectile's tension acts across its face and drags the sand after it
  // (measured 1.1 m/s, the projectile's own speed).
  EXPECT_GT(bonded, 0.5);
  // Tensionless: no pair across the face pulls. The block's bottom layer, relaxing, pushes the
  // sand down (0.17 m/s); what rises is the sand's own viscous reaction to that (1.1e-4 m/s).
  EXPECT_LT(open, 1e-3);
}

TEST(TensionlessContact, ACollisionKeepsMomentumToRoundOff) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  SolverConfig cfg = testutil::plainConfig(0.002);
  cfg.tensionless_contact = true;
  const double drift = testutil::momentumDrift(P, cfg, {sand, testutil::polycarbonate()}, 300);
  double moved = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == kTarget) moved = std::max(moved, P.v[i].norm());
  EXPECT_GT(moved, 1.0) << "the projectile struck the sand";
  EXPECT_LT(drift, 1e-13);
}

TEST(TensionlessContact, TheSceneFieldIsCanonicalOnlyWhereChosen) {
  EXPECT_TRUE(testutil::expectNumericsChoice("contact", "tensionless", "sticky").tensionless_contact);
}
