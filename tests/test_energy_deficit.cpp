// Physics: the stored elastic energy is the integral of p / rho^2 (docs/model.md 3 and 4), and a run
// whose motion draws on energy it never had is flagged (run.internal_energy_deficit, a warning
// from `crater run` and one from the sweep driver), while a sound impact is not.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "measure/energy.hpp"
#include "run/simulation.hpp"
#include "materials/material_library.hpp"
#include "sweep_test_support.hpp"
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

TEST(EnergyDeficit, ProjectilesFreeToMoveSidewaysDefaultToThePlainGradient) {
  // A vertical r-z scene keeps its canonical text (and study point ids); an oblique one, and a
  // vertical 3d one (quarter or full: docs/validation.md, the full hemisphere), say "target";
  // an explicit true stays true.
  auto vertical = testutil::smallImpactScene(0.06, 0.005, 0.002);
  vertical["geometry"] = "3d";
  auto vertical_rz = vertical, quarter = vertical;
  vertical_rz["geometry"] = "rz";
  quarter["symmetry"] = {{"x", true}, {"y", true}};
  auto oblique = vertical;
  oblique["projectile"]["angle_deg"] = 45;
  auto oblique_all = oblique;
  oblique_all["numerics"] = {{"kernel_correction", true}};
  EXPECT_EQ(parseScene(vertical_rz).resolved()["numerics"]["kernel_correction"], true);
  EXPECT_TRUE(parseScene(vertical_rz).correct_projectile);
  EXPECT_EQ(parseScene(vertical).resolved()["numerics"]["kernel_correction"], "target");
  EXPECT_EQ(parseScene(quarter).resolved()["numerics"]["kernel_correction"], "target");
  EXPECT_EQ(parseScene(oblique).resolved()["numerics"]["kernel_correction"], "target");
  EXPECT_EQ(parseScene(oblique_all).resolved()["numerics"]["kernel_correction"], true);
  EXPECT_FALSE(parseScene(oblique).correct_projectile);
  EXPECT_TRUE(parseScene(oblique_all).correct_projectile);
}

TEST(EnergyDeficit, AnImpactThatCreatesEnergyIsFlaggedAndASoundOneIsNot) {
  // The 45-degree impact at h = r_p (a projectile of 8 particles) with the corrected gradient
  // in the projectile's stress rate gains kinetic energy from the deviatoric work going negative
  // (docs/validation.md, oblique impact); the vertical one does not, nor the oblique one as it
  // runs by default. Run as one study: each point's result.json records its deficit, `crater run` warns in
  // the oblique point's engine.log only, `sweep results` shows the deficits, and the driver's
  // summary names the oblique point only, in a log too (no terminal here).
  const auto dir = std::filesystem::temp_directory_path() / ("crater_deficit_sweep_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto base = testutil::smallImpactScene(0.06, 0.005, 0.002);
  std::ofstream(dir / "base.json") << base.dump();
  std::ofstream(dir / "study.json") << R"({ "name": "deficit", "base": "base.json",
    "blocks": [ { "set": { "projectile.angle_deg": 45, "symmetry.y": true, "numerics.kernel_correction": true } },
                { "set": { "symmetry.x": true, "symmetry.y": true } },
                { "set": { "projectile.angle_deg": 45, "symmetry.y": true } } ] })";
  auto run = [](const std::string& cmd) {
    const testutil::CommandResult r = testutil::runCommand(cmd);
    EXPECT_EQ(r.status, 0) << cmd << "\n" << r.output;
    return r.output;
  };
  const std::string study = (dir / "study.json").string();
  const std::string log = run(std::string(SWEEP_BIN) + " run " + study + " --jobs 1");
  const auto rows = nlohmann::json::parse(run(std::string(SWEEP_BIN) + " results " + study + " --format json"));
  ASSERT_EQ(rows.size(), 3u);
  // In the study's order: the oblique half (1806 particles) with the corrected gradient in the
  // projectile too, the vertical quarter (903), and the oblique half as it runs by default (the
  // projectile's stress rate on the plain gradient, Scene::correct_projectile).
  const std::string oblique_id = rows[0]["point"], vertical_id = rows[1]["point"];
  EXPECT_EQ(rows[0]["particles"].get<double>(), 2 * rows[1]["particles"].get<double>());
  EXPECT_GT(rows[0]["energy_deficit"].get<double>(), 0.1);
  EXPECT_EQ(rows[1]["energy_deficit"].get<double>(), 0.0);
  EXPECT_EQ(rows[2]["energy_deficit"].get<double>(), 0.0);
  EXPECT_LT(rows[2]["energy_error"].get<double>(), 0.01);
  const auto point = [&](const std::string& id) { return dir / "deficit" / "points" / id; };
  const auto result = [&](const std::string& id) {
    std::ifstream in(point(id) / "result.json");
    return nlohmann::json::parse(in)["run"];
  };
  const auto bad = result(oblique_id), good = result(vertical_id);
  std::printf("oblique: deficit %.4g, energy error %.4g; vertical: deficit %.4g, energy error %.4g; stored %.3g\n",
              bad["internal_energy_deficit"].get<double>(), bad["energy_error"].get<double>(),
              good["internal_energy_deficit"].get<double>(), good["energy_error"].get<double>(),
              good["stored_elastic_energy_fraction"].get<double>());
  // The lithostatic start of a 6 cm target stores a negligible part of the impact energy.
  EXPECT_LT(good["stored_elastic_energy_fraction"].get<double>(), 1e-4);
  EXPECT_GT(bad["internal_energy_deficit"].get<double>(), 10 * bad["energy_error"].get<double>());
  EXPECT_NE(testutil::readText(point(oblique_id) / "engine.log").find("run.internal_energy_deficit"), std::string::npos);
  EXPECT_EQ(testutil::readText(point(vertical_id) / "engine.log").find("run.internal_energy_deficit"), std::string::npos);
  const auto warning = log.find("warning: 1 done point drew on energy");
  ASSERT_NE(warning, std::string::npos) << log;
  const std::string line = log.substr(warning, log.find('\n', warning) - warning);
  EXPECT_NE(line.find(oblique_id), std::string::npos) << line;
  EXPECT_EQ(line.find(vertical_id), std::string::npos) << line;
  std::filesystem::remove_all(dir);
}

// A vertical impact into a full 3d target (no mirror plane to hold the projectile on the axis)
// with the default numerics: the projectile's sideways motion, seeded by round-off and the
// lattice, dies away. With the corrected gradient in the projectile it persisted here (h = r_p:
// 0.14 of its 1.5 ms value at 10 ms) and at h = 0.387 cm grew by e every 0.3-0.7 ms to more
// than the impact's energy by 10 ms (docs/validation.md, the full hemisphere).
TEST(EnergyDeficit, AVerticalProjectileInAFull3dTargetDoesNotDriftSideways) {
  auto j = testutil::smallImpactScene(0.06, 0.005, 0.01);
  j["geometry"] = "3d";
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  auto sideways = [&] {
    const Particles& P = sim.particles();
    double e = 0.0;
    for (size_t i = 0; i < P.size(); ++i)
      if (P.body[i] == kProjectile) e += 0.5 * P.mass[i] * (P.v[i].x() * P.v[i].x() + P.v[i].y() * P.v[i].y());
    return e;
  };
  sim.runUntil(0.0015, false);
  const double early = sideways();
  sim.runUntil(0.01, false);
  const double late = sideways();
  std::printf("the projectile's sideways kinetic energy: %.3g J at 1.5 ms, %.3g J at 10 ms\n", early, late);
  EXPECT_LT(late, 0.02 * early);
}
