// Physics: in r-z the artificial viscosity is an isotropic pair pressure, as in 3d. Under a
// uniform isotropic compression v = -eps x it therefore exerts no net force on any ring (its
// hoop component cancels the 1/r of the r-weighted sum), while it does heat the rings.
//
// Before, the radial viscous force was r-weighted like the stress, with no hoop counterpart:
// under this compression every ring felt an inward force of order q / (2 rho r), largest on the
// axis rings, which held a one-ring projectile back (rz crater 32% below the 3d quarter's at
// h = r_p; docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>

#include "sph/rates.hpp"
#include "test_support.hpp"

using namespace crater;

TEST(RZViscosity, UniformCompressionExertsNoForceOnAnyRing) {
  const Material sand = testutil::quartz();
  const double h = 0.002, P0 = 1e5, eps = 50.0;  // compression rate [1/s]
  const double rho = sand.granular.density(P0), c = sand.granular.vp(P0);
  const int nr = 20, nz = 20;
  const double zc = 0.5 * nz * h;
  Particles P;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nr; ++i) {
      const double r = (i + 0.5) * h, z = (k + 0.5) * h;
      P.add(Vec3(r, 0, z), -eps * Vec3(r, 0, z - zc), rho, 2 * M_PI * r * rho * h * h, 0, false, kTarget);
    }
  SolverConfig cfg = testutil::plainConfig(h);
  cfg.geometry = Geometry::RZ;
  cfg.ghosts = {{GhostRule::Mirror, 0, 0.0, 0.0}};
  RateEvaluator ev(cfg, {sand});
  Rates out;
  ev.evaluate(P, out);

  // One neighbour's viscous acceleration is about alpha eps c (m_j ~ rho h^2, Pi ~ alpha eps h c
  // / rho, grad W ~ 1 / h^3): the scale of the round-off test.
  const double scale = cfg.alpha * eps * c;
  const double margin = 2.0 * h * (1.0 + 1e-9);  // kernel reach: rings this close to the lattice edge lack neighbours
  int checked = 0;
  double worst = 0.0, worst_r = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    const Vec3& x = P.x[i];
    if (x.x() > nr * h - margin || x.z() < margin || x.z() > nz * h - margin) continue;
    ++checked;
    if (out.dv[i].norm() > worst) { worst = out.dv[i].norm(); worst_r = x.x(); }
    EXPECT_GT(out.du[i], 0.0) << "the compression heats ring " << i;
  }
  std::printf("rz, uniform compression: largest |dv/dt| %.3g m/s^2 (at r = %.2g h) against alpha eps c = %.3g "
              "m/s^2, %d rings\n", worst, worst_r / h, scale, checked);
  EXPECT_GT(checked, 150);
  EXPECT_LT(worst, 1e-9 * scale);
}
