// Unit: the projectile carries the scene's mass rho V (the m_p of the pi groups, docs/model.md 7),
// momentum and impact energy at every resolution and geometry, although the lattice points
// inside a cylinder of radius r_p ~ h cover between 46% and 127% of its volume.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "scene/setup.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
struct Case {
  const char* name;
  nlohmann::json set;
};

double sum(const Particles& P, const std::function<double(size_t)>& f) {
  double s = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == kProjectile) s += f(i);
  return s;
}
}  // namespace

TEST(ProjectileMass, IsTheNominalMassWhateverTheLatticeAndGeometry) {
  const double rho = testutil::polycarbonate().referenceDensity();
  const double m_p = rho * M_PI * 0.005 * 0.005 * 0.01;  // 1 cm x 1 cm cylinder
  const std::vector<Case> geometries = {
      {"3d", {{"geometry", "3d"}}},
      {"3d/2", {{"geometry", "3d"}, {"symmetry", {{"y", true}}}}},
      {"3d/4", {{"geometry", "3d"}, {"symmetry", {{"x", true}, {"y", true}}}}},
      {"rz", {{"geometry", "rz"}}}};
  // 0.773 cm: narrower than the lattice (the fallback columns); 0.5 cm: 4 columns of h^2 for
  // pi r_p^2 (+27%); 0.387 cm: one ring for r < h and two layers (rz: 46%); 0.258, 0.25 cm.
  for (double h : {0.00773, 0.005, 0.00387, 0.00258, 0.0025})
    for (const auto& g : geometries) {
      auto j = testutil::smallImpactScene(0.06, h);
      j.merge_patch(g.set);
      const Scene s = parseScene(j);
      Particles P;
      ASSERT_GT(buildProjectile(s, testutil::polycarbonate(), P), 0u);
      const double f = s.modelledFraction();
      const double m = sum(P, [&](size_t i) { return P.mass[i]; });
      const double pz = sum(P, [&](size_t i) { return P.mass[i] * P.v[i].z(); });
      const double E = sum(P, [&](size_t i) { return 0.5 * P.mass[i] * P.v[i].squaredNorm(); });
      EXPECT_NEAR(m / f, m_p, 1e-12 * m_p) << g.name << " h = " << h;
      EXPECT_NEAR(pz / f, -m_p * 100.0, 1e-10 * m_p * 100.0) << g.name << " h = " << h;
      EXPECT_NEAR(E / f, 0.5 * m_p * 1e4, 1e-10 * m_p * 1e4) << g.name << " h = " << h;
      // Rings keep their lattice mass ratios: mass per unit radius is the same for every ring.
      if (s.geometry == Geometry::RZ) {
        for (size_t i = 1; i < P.size(); ++i) {
          EXPECT_NEAR(P.mass[i] / P.x[i].x(), P.mass[0] / P.x[0].x(), 1e-12 * P.mass[0] / P.x[0].x());
        }
      }
      // The particles keep the reference density (no pressure at rest).
      for (size_t i = 0; i < P.size(); ++i) EXPECT_DOUBLE_EQ(P.rho[i], rho);
    }
}
