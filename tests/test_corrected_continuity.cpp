// Numerics: the corrected continuity (`numerics.continuity = "corrected"`, docs/model.md 1e).
// Its density rate is -rho tr(grad v) with the kernel-corrected gradient of the stress rate, so
// a linear velocity field gives the exact rate -rho tr(G) at every particle, also at a free
// surface, where the truncated kernel makes the paper's plain sum miss part of the velocity's
// change across it. Inside, away from the faces, the two forms agree to the lattice's
// discretisation. The scene field is canonical only where chosen. The density floor
// (numerics.density_floor) stops a diluted grain's dilation under either form.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene.hpp"
#include "sph/rates.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
constexpr double kH = 0.002;

/// A 7^3 block of quartz at rho_0 with free faces on every side, in the linear field v = G x.
Particles slab(const Mat3& G) {
  Particles P;
  testutil::addBlock(P, 7, 7, 7, kH, Vec3::Zero(), testutil::quartz().granular.rho0(), Vec3::Zero(), 0, kTarget);
  for (size_t i = 0; i < P.size(); ++i) P.v[i] = G * P.x[i];
  return P;
}

/// floor: numerics.density_floor (the scene's default is 0.5 with the corrected continuity).
std::vector<double> densityRates(const Particles& P, bool corrected, double floor = 0.0) {
  SolverConfig cfg = testutil::plainConfig(kH);
  cfg.corrected_continuity = corrected;
  cfg.density_floor = floor;
  return testutil::quartzDensityRates(P, cfg);
}
}  // namespace

TEST(CorrectedContinuity, ALinearFieldGivesTheExactRateAtTheFreeSurfaceToo) {
  // A sheet thinning as it spreads, incompressible: d_x v_x = d_y v_y = 10 /s, d_z v_z = -20 /s,
  // plus a shear; tr G = 0, so the exact density rate is 0 everywhere.
  Mat3 G;
  G << 10.0, 3.0, 0.0, 0.0, 10.0, 0.0, 5.0, 0.0, -20.0;
  const Particles P = slab(G);
  const std::vector<double> corrected = densityRates(P, true), plain = densityRates(P, false);
  const double scale = P.rho[0] * 20.0;  // rho |d_z v_z|
  double worst_corrected = 0.0, worst_plain = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    worst_corrected = std::max(worst_corrected, std::abs(corrected[i]));
    worst_plain = std::max(worst_plain, std::abs(plain[i]));
  }
  std::printf("largest |drho/dt| / (rho |d_z v_z|): corrected %.3g, plain %.3g\n", worst_corrected / scale,
              worst_plain / scale);
  EXPECT_LT(worst_corrected, 1e-9 * scale);
  // The plain sum at the faces: a large share of the rate it should not have (the top face's
  // particle counts the vertical compression from one side only, and dilates).
  EXPECT_GT(worst_plain, 0.1 * scale);
  // The same field's divergence, non-zero: the corrected rate is -rho tr G at every particle.
  Mat3 D = G;
  D(2, 2) = -5.0;  // tr = 15 /s
  const Particles Q = slab(D);
  const std::vector<double> c2 = densityRates(Q, true);
  double worst = 0.0;
  for (size_t i = 0; i < Q.size(); ++i) worst = std::max(worst, std::abs(c2[i] + Q.rho[i] * 15.0));
  EXPECT_LT(worst, 1e-9 * Q.rho[0] * 15.0);
}

TEST(CorrectedContinuity, TheSceneFieldIsCanonicalOnlyWhereChosen) {
  EXPECT_TRUE(testutil::expectNumericsChoice("continuity", "corrected", "summation").corrected_continuity);
}

TEST(CorrectedContinuity, ADilutedGrainStopsAtTheDensityFloorAndStillCompresses) {
  // The same block dilating (tr G = 30 /s), its lower half already at 0.4 rho_0: those particles
  // are below the floor (0.5 rho_0) and no longer dilate, with the corrected continuity and with
  // the paper's; the upper half, at rho_0, dilates at the exact -rho tr G. In compression the
  // diluted ones follow the rate again. With no floor (the paper's continuity as written) they
  // dilate on.
  const double rho0 = testutil::quartz().granular.rho0();
  for (const double sign : {1.0, -1.0}) {
    const Mat3 G = sign * 10.0 * Mat3::Identity();
    Particles P = slab(G);
    for (size_t i = 0; i < P.size(); ++i)
      if (P.x[i].z() < 3.0 * kH) P.rho[i] = 0.4 * rho0;
    const std::vector<double> corrected = densityRates(P, true, 0.5), plain = densityRates(P, false),
                              plain_floored = densityRates(P, false, 0.5), low = densityRates(P, true, 0.3);
    int diluted = 0;
    for (size_t i = 0; i < P.size(); ++i) {
      const double exact = -P.rho[i] * 30.0 * sign;
      if (P.rho[i] < rho0 && sign > 0.0) {
        ++diluted;
        EXPECT_EQ(corrected[i], 0.0) << i;
        EXPECT_EQ(plain_floored[i], 0.0) << i;
        EXPECT_LT(plain[i], 0.0) << i;
        EXPECT_NEAR(low[i], exact, 1e-9 * std::abs(exact)) << i;  // 0.4 rho_0 is above a floor of 0.3
      } else {
        EXPECT_NEAR(corrected[i], exact, 1e-9 * std::abs(exact)) << i;
        EXPECT_EQ(plain_floored[i], plain[i]) << i;
      }
    }
    if (sign > 0.0) {
      EXPECT_EQ(diluted, 7 * 7 * 3);
    }
  }
}

TEST(CorrectedContinuity, TheDensityFloorDefaultsToHalfRho0WithTheCorrectedContinuityOnly) {
  // Absent, 0 with the paper's continuity (the scene's text, and so its id, unchanged); 0.5 with
  // "corrected" (not written: its default since it came); given, its own value and written.
  auto j = testutil::smallImpactScene();
  Scene s = parseScene(j);
  EXPECT_EQ(s.density_floor, 0.0);
  EXPECT_FALSE(s.resolved()["numerics"].contains("density_floor"));
  EXPECT_EQ(s.resolved()["numerics"].value("continuity", "published"), "published");
  j["numerics"] = {{"continuity", "corrected"}};
  s = parseScene(j);
  EXPECT_EQ(s.density_floor, 0.5);
  EXPECT_FALSE(s.resolved()["numerics"].contains("density_floor"));
  j["numerics"] = {{"density_floor", 0.25}};
  s = parseScene(j);
  EXPECT_EQ(s.density_floor, 0.25);
  EXPECT_EQ(s.resolved()["numerics"]["density_floor"], 0.25);
  EXPECT_EQ(parseScene(s.resolved()).density_floor, 0.25);  // a point's scene.json reads back
}
