// Unit: the Walton granular law of docs/model.md section 3.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "materials/material_library.hpp"

using namespace crater;

namespace {
Material sand(const char* name, double phi = 0.4, double nu = 0.25) {
  return MaterialLibrary::builtin().resolve(name, phi, nu, "test");
}
}  // namespace

TEST(GranularLaw, DensityInvertsPressure) {
  for (const char* name : {"glass", "quartz"}) {
    const auto g = sand(name).granular;
    for (double P : {1e-3, 1.0, 100.0, 1e4, 1e6, 1e8}) {
      const double rho = g.density(P);
      // Bound: the representable precision of rho, relative to rho - rho_0, times dlnP/dln(delta).
      const double tol = 1e-12 + 3.0 * std::numeric_limits<double>::epsilon() * rho / (rho - g.rho0());
      EXPECT_NEAR(g.pressure(rho) / P, 1.0, tol) << name << " P=" << P;
    }
    EXPECT_EQ(g.pressure(g.rho0()), 0.0);
    EXPECT_EQ(g.pressure(0.99 * g.rho0()), 0.0);  // no tension
  }
}

TEST(GranularLaw, RhoDPdRhoEqualsBulkModulus) {
  for (const char* name : {"glass", "quartz"}) {
    const auto g = sand(name, 0.35).granular;
    for (double P : {10.0, 1e3, 1e5, 1e7}) {
      const double rho = g.density(P), d = (rho - g.rho0()) * 1e-3;
      const double dPdrho = (g.pressure(rho + d) - g.pressure(rho - d)) / (2 * d);
      EXPECT_NEAR(rho * dPdrho / g.bulk_modulus(P, rho), 1.0, 1e-6) << name << " P=" << P;
    }
  }
}

TEST(GranularLaw, ShearStiffnessFromTargetPoisson) {
  const auto g = sand("glass").granular;
  EXPECT_NEAR(g.s_t(), 0.0, 1e-15);             // nu_t = 0.25 gives s_t = 0
  EXPECT_NEAR(g.shear_to_bulk(), 0.6, 1e-15);   // and G_eff = 0.6 K_eff
  for (double nu : {0.027, 0.1, 0.4}) {
    const auto gn = sand("glass", 0.4, nu).granular;
    const double K = 1.0, G = gn.shear_to_bulk();
    EXPECT_NEAR((3 * K - 2 * G) / (6 * K + 2 * G), nu, 1e-12);  // the bulk Poisson ratio is nu_t
  }
}

TEST(GranularLaw, WaveSpeedsGrowAsCubeRootOfPressureToTheOneSixth) {
  const auto g = sand("quartz").granular;
  // K ~ P^(1/3) and rho nearly constant, so V_p ~ P^(1/6).
  const double ratio = g.vp(1e6) / g.vp(1e3);
  EXPECT_NEAR(ratio, std::pow(1e3, 1.0 / 6.0), 0.01 * ratio);
  EXPECT_NEAR(g.vp(1e4) / g.vs(1e4), std::sqrt((1 + 4.0 / 3.0 * 0.6) / 0.6), 1e-12);
}

TEST(GranularLaw, LibraryHoldsTheModelTables) {
  const auto glass = sand("soda_lime_glass");
  EXPECT_DOUBLE_EQ(glass.granular.rho_s, 2500.0);
  EXPECT_DOUBLE_EQ(glass.dp.f, 0.42);
  const auto quartz = sand("quartz_sand");
  EXPECT_DOUBLE_EQ(quartz.granular.G_s, 31e9);
  EXPECT_DOUBLE_EQ(quartz.dp.f, 0.63);
  const auto pc = MaterialLibrary::builtin().resolve("polycarbonate", "test");
  EXPECT_EQ(pc.kind, MaterialKind::Elastic);
  EXPECT_DOUBLE_EQ(pc.vm.Y, 66e6);
  EXPECT_NEAR(pc.pressure(1200.0 * 1.001), 0.95e9 * 0.001, 1e-3);
}
