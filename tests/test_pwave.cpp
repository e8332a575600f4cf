// Physics: a plane P-wave in pre-compressed sand travels at the V_p of the granular law.
//
// With the Gaussian cut at 3h the kernel's gradient moment is 1 to 1e-3 and the wave must
// travel at V_p within 5%. At the default 2h cut-off (docs/model.md 1) the moment is kappa = 0.849
// on the lattice: continuity and momentum (plain gradient) each scale by kappa and the shear
// stiffness (corrected strain rate) only through momentum, so the expected speed is
// sqrt((kappa^2 K + kappa 4/3 G) / (K + 4/3 G)) V_p; that is asserted too (the measured effect
// of the cut-off, see docs/validation.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "sph/integrator.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
constexpr int kRings = 40;

double measureSpeed(double support, Geometry geom, double* vp_out) {
  const double h = 0.001, P0 = 1e5;
  const int nxy = 6, nz = 400;
  const Material sand = testutil::quartz();
  const double rho = sand.granular.density(P0);
  const double vp = sand.granular.vp(P0);
  *vp_out = vp;
  Particles P;
  const double L = nxy * h;
  if (geom == Geometry::RZ) {
    // A solid column of rings from the axis out to kRings h; the wave is measured within 4 h
    // of the axis.
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < kRings; ++i) {
        const double r = (i + 0.5) * h;
        P.add(Vec3(r, 0, (k + 0.5) * h), Vec3::Zero(), rho, 2 * M_PI * r * rho * h * h, 0, false, kTarget);
      }
  } else {
    testutil::addBlock(P, nxy, nxy, nz, h, Vec3(-0.5 * L, -0.5 * L, 0.0), rho, Vec3::Zero(), 0);
  }
  const double z0 = 0.1, w = 0.008, amp = 1e-5 * vp;  // velocity pulse, uniaxial strain
  for (size_t i = 0; i < P.size(); ++i) {
    const double z = P.x[i].z();
    P.v[i].z() = amp * std::exp(-std::pow((z - z0) / w, 2));
    if (z < 3 * h || z > (nz - 3) * h) { P.fixed[i] = 1; P.v[i].setZero(); }  // end caps hold P0
  }
  SolverConfig cfg = testutil::plainConfig(h);
  cfg.support = support;
  cfg.geometry = geom;
  if (geom == Geometry::RZ) {
    // The axis mirror, and a slip wall (mirror) at the outer radius: the column is confined
    // laterally without friction, as the lateral periodicity does in 3d. (A held, no-slip outer
    // row sends a shear front inward at V_s that reaches the axis before the wave is measured.)
    cfg.ghosts = {{GhostRule::Mirror, 0, 0.0, 0.0}, {GhostRule::MirrorUpper, 0, 0.0, kRings * h}};
  } else {
    cfg.ghosts = {{GhostRule::Periodic, 0, -0.5 * L, 0.5 * L}, {GhostRule::Periodic, 1, -0.5 * L, 0.5 * L}};
  }
  RateEvaluator ev(cfg, {sand});
  Integrator integ;
  auto peak = [&]() {  // the peak of the upward-moving half of the pulse
    double best = -1, zb = 0;
    for (size_t i = 0; i < P.size(); ++i)
      if (!P.fixed[i] && P.x[i].x() < 4 * h && P.x[i].z() > z0 + 0.5 * w && P.v[i].z() > best) {
        best = P.v[i].z();
        zb = P.x[i].z();
      }
    return zb;
  };
  double t = 0.0;
  const double t1 = 0.03 / vp, t2 = 0.20 / vp;
  while (t < t1) t += integ.step(P, ev, t1 - t);
  const double za = peak();
  while (t < t2) t += integ.step(P, ev, t2 - t);
  return (peak() - za) / (t2 - t1);
}
}  // namespace

TEST(PWave, PlaneWaveTravelsAtVp3D) {
  double vp;
  const double c = measureSpeed(3.0, Geometry::ThreeD, &vp);
  std::printf("3d, support 3h: measured %.4g m/s, V_p = %.4g m/s, ratio %.4f\n", c, vp, c / vp);
  EXPECT_NEAR(c / vp, 1.0, 0.05);
}

TEST(PWave, DefaultCutoffSlowsTheWaveAsItsGradientMomentPredicts) {
  double vp;
  const double c = measureSpeed(2.0, Geometry::ThreeD, &vp);
  const double kappa = 0.849, K = 1.0, G = 0.6;
  const double predicted = std::sqrt((kappa * kappa * K + kappa * 4.0 / 3.0 * G) / (K + 4.0 / 3.0 * G));
  std::printf("3d, support 2h: measured %.4g m/s, V_p = %.4g m/s, ratio %.4f (predicted %.4f)\n", c, vp, c / vp,
              predicted);
  EXPECT_NEAR(c / vp, predicted, 0.03);
}


// r-z: a column of rings. Before the strain rate carried the r_j / r_i weights of the
// r-weighted momentum sum, a smooth shear mode of the axis rings next to the held end caps grew
// by e every ~20 h / V_p at any time step and swamped the pulse by t = 0.2 m / V_p (measured).
TEST(PWave, PlaneWaveTravelsAtVpRZ) {
  // A solid column of rings, axis mirror and outer slip wall (uniaxial strain).
  double vp;
  const double c = measureSpeed(3.0, Geometry::RZ, &vp);
  std::printf("rz, support 3h: measured %.4g m/s, V_p = %.4g m/s, ratio %.4f\n", c, vp, c / vp);
  EXPECT_NEAR(c / vp, 1.0, 0.05);
}
