// Unit: momentum conservation in a gravity-free, boundary-free collision (3d; axial momentum in
// rz), and bit-identical particle states for 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "sph/integrator.hpp"
#include "run/simulation.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
Vec3 momentum(const Particles& P) {
  Vec3 m = Vec3::Zero();
  for (size_t i = 0; i < P.size(); ++i) m += P.mass[i] * P.v[i];
  return m;
}
}  // namespace

TEST(Conservation, MomentumToRoundOffInAFreeCollision) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  RateEvaluator ev(testutil::plainConfig(0.002), {sand, testutil::polycarbonate()});
  Integrator integ;
  const Vec3 p0 = momentum(P);
  double scale = 0.0;  // sum of |m v|: the round-off scale
  for (size_t i = 0; i < P.size(); ++i) scale += P.mass[i] * P.v[i].norm();
  double t = 0.0;
  for (int s = 0; s < 300; ++s) t += integ.step(P, ev, 1.0);
  const Vec3 p1 = momentum(P);
  double moved = 0.0;
  for (size_t i = 0; i < P.size(); ++i) if (P.body[i] == kTarget) moved = std::max(moved, P.v[i].norm());
  EXPECT_GT(moved, 1.0);  // the collision really happened
  EXPECT_LT((p1 - p0).norm(), 1e-13 * scale) << "after " << t << " s";
}

namespace {
/// r-z: a polycarbonate disc of rings striking a pre-compressed quartz disc on the axis.
Particles ringCollisionSetup(const Material& sand) {
  Particles P;
  const double h = 0.002, rho_s = sand.granular.density(1e5);
  auto rings = [&](int nr, int nz, double z0, double rho, double vz, uint8_t mat, Body b) {
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nr; ++i) {
        const double r = (i + 0.5) * h;
        P.add(Vec3(r, 0, z0 + (k + 0.5) * h), Vec3(0, 0, vz), rho, 2 * M_PI * r * rho * h * h, mat, false, b);
      }
  };
  rings(12, 6, -6 * h, rho_s, 0.0, 0, kTarget);
  rings(4, 4, 0.0, 1200.0, -150.0, 1, kProjectile);
  return P;
}
}  // namespace

TEST(Conservation, AxialMomentumToRoundOffInAnRZCollision) {
  // The r-weighted pair forces between two rings are equal and opposite in ring mass, the
  // viscous term included, so the axial momentum sum of the ring masses is kept to round-off.
  const Material sand = testutil::quartz();
  Particles P = ringCollisionSetup(sand);
  SolverConfig cfg = testutil::plainConfig(0.002);
  cfg.geometry = Geometry::RZ;
  cfg.ghosts = {{GhostRule::Mirror, 0, 0.0, 0.0}};
  RateEvaluator ev(cfg, {sand, testutil::polycarbonate()});
  Integrator integ;
  const double p0 = momentum(P).z();
  double scale = 0.0;
  for (size_t i = 0; i < P.size(); ++i) scale += P.mass[i] * P.v[i].norm();
  for (int s = 0; s < 300; ++s) integ.step(P, ev, 1.0);
  double moved = 0.0;
  for (size_t i = 0; i < P.size(); ++i) if (P.body[i] == kTarget) moved = std::max(moved, P.v[i].norm());
  EXPECT_GT(moved, 1.0);
  EXPECT_LT(std::abs(momentum(P).z() - p0), 1e-13 * scale);
}

namespace {
template <class Run>
void expectThreadIndependent(Run run) {
  omp_set_num_threads(1);
  const Particles a = run();
  omp_set_num_threads(2);
  const Particles b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.rho.data(), b.rho.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.u.data(), b.u.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.u_viscous.data(), b.u_viscous.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.u_deviatoric.data(), b.u_deviatoric.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.S.data(), b.S.data(), a.size() * sizeof(Mat3)), 0);
}
}  // namespace

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalStates) {
  expectThreadIndependent([] {
    const Material sand = testutil::quartz();
    Particles P = testutil::polycarbonateStrikingSand(sand);
    RateEvaluator ev(testutil::plainConfig(0.002), {sand, testutil::polycarbonate()});
    Integrator integ;
    for (int s = 0; s < 100; ++s) integ.step(P, ev, 1.0);
    return P;
  });
}

namespace {
/// The first 0.3 ms of a small impact scene with walls, gravity and settling.
Particles shortImpact(const char* geometry) {
  auto j = testutil::smallImpactScene(0.05, 0.005, 0.0005);
  j["geometry"] = geometry;
  j["run"]["settle_time"] = 0.0005;
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(0.0003, false);
  return sim.particles();
}
}  // namespace

TEST(Determinism, ImpactSceneWithWallsGravityAndSettlingIsThreadIndependent) {
  expectThreadIndependent([] { return shortImpact("3d"); });
}

TEST(Determinism, RZImpactSceneIsThreadIndependent) {
  expectThreadIndependent([] { return shortImpact("rz"); });
}
