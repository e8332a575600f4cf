// Physics: the stored elastic energy is the integral of p / rho^2 (MODEL.md 3 and 4), and a run
// whose motion draws on energy it never had is flagged (run.internal_energy_deficit and a
// warning from `crater run`), while a sound impact is not.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "energy.hpp"
#include "materials/material.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

/// p / rho^2 integrated by a fine trapezoid rule, the reference for the quadrature under test.
double integral(const Material& m, double r0, double r1) {
  const int n = 200000;
  double s = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double r = r0 + (r1 - r0) * k / n;
    s += (k == 0 || k == n ? 0.5 : 1.0) * m.pressure(r) / (r * r);
  }
  return s * (r1 - r0) / n;
}

struct CliRun {
  nlohmann::json result;
  std::string output;
};

CliRun runCrater(const nlohmann::json& scene, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("crater_deficit_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.json") << scene.dump();
  const std::string cmd = std::string(CRATER_BIN) + " run " + (dir / "scene.json").string() + " --out " +
                          (dir / "out").string() + " --quiet 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 1024> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  EXPECT_EQ(pclose(p), 0) << r.output;
  std::ifstream in(dir / "out" / "result.json");
  r.result = nlohmann::json::parse(in);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

TEST(EnergyDeficit, StoredElasticEnergyIsTheIntegralOfPressureOverDensitySquared) {
  const MaterialLibrary lib = MaterialLibrary::builtin();
  const Material sand = lib.resolve("quartz", 0.4, 0.25, "target.material");
  const Material pc = lib.resolve("polycarbonate", "projectile.material");
  const double r0 = sand.granular.rho0();
  for (double f : {1.0001, 1.01, 1.1}) {  // lithostatic to shocked
    const double e = storedElasticEnergyPerMass(sand, f * r0, Mat3::Zero());
    EXPECT_NEAR(e / integral(sand, r0, f * r0), 1.0, 1e-5) << f;
  }
  EXPECT_EQ(storedElasticEnergyPerMass(sand, 0.9 * r0, Mat3::Zero()), 0.0);  // no tension in sand
  const double rr = pc.elastic.rho_ref;
  for (double f : {0.99, 1.02}) {  // the projectile: tension is allowed and stores energy too
    const double e = storedElasticEnergyPerMass(pc, f * rr, Mat3::Zero());
    EXPECT_GT(e, 0.0);
    EXPECT_NEAR(e / integral(pc, rr, f * rr), 1.0, 1e-6) << f;
  }
  // Shear: S : S / (4 G rho), the elastic energy of a pure shear stress s = S_xy = S_yx.
  Mat3 S = Mat3::Zero();
  S(0, 1) = S(1, 0) = 1e6;
  EXPECT_NEAR(storedElasticEnergyPerMass(pc, rr, S), 2e12 / (4.0 * pc.elastic.G * rr), 1e-9);
}

TEST(EnergyDeficit, AnImpactThatCreatesEnergyIsFlaggedAndASoundOneIsNot) {
  // The 45-degree impact at h = r_p (a projectile of 8 particles) gains kinetic energy from the
  // deviatoric work going negative (docs/validation.md, oblique impact); the vertical one does not.
  auto oblique = testutil::smallImpactScene(0.06, 0.005, 0.002);
  oblique["projectile"]["angle_deg"] = 45;
  oblique["symmetry"] = {{"y", true}};
  auto vertical = testutil::smallImpactScene(0.06, 0.005, 0.002);
  vertical["symmetry"] = {{"x", true}, {"y", true}};
  const CliRun bad = runCrater(oblique, "oblique"), good = runCrater(vertical, "vertical");
  const auto& b = bad.result["run"];
  const auto& g = good.result["run"];
  std::printf("oblique: deficit %.4g, energy error %.4g; vertical: deficit %.4g, energy error %.4g; stored %.3g\n",
              b["internal_energy_deficit"].get<double>(), b["energy_error"].get<double>(),
              g["internal_energy_deficit"].get<double>(), g["energy_error"].get<double>(),
              g["stored_elastic_energy_fraction"].get<double>());
  // The lithostatic start of a 6 cm target stores a negligible part of the impact energy.
  EXPECT_LT(g["stored_elastic_energy_fraction"].get<double>(), 1e-4);
  EXPECT_GT(b["internal_energy_deficit"].get<double>(), 0.1);
  EXPECT_GT(b["internal_energy_deficit"].get<double>(), 10 * b["energy_error"].get<double>());
  EXPECT_NE(bad.output.find("run.internal_energy_deficit"), std::string::npos) << bad.output;
  EXPECT_EQ(g["internal_energy_deficit"].get<double>(), 0.0);
  EXPECT_EQ(good.output.find("run.internal_energy_deficit"), std::string::npos) << good.output;
}
