// Unit and physics: a scene's own "materials" reach the report. The engine records the pi
// groups with the densities of the run's materials (result.json "scaling"), and the report
// reads them from there; a result from before that block is reported with the densities of its
// scene's library (the built-in one with the scene's "materials" merged), never the built-in
// entry of the same name alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "report/figures.hpp"
#include "run/simulation.hpp"
#include "test_support.hpp"

using namespace crater;
using namespace crater::sweep;
using nlohmann::json;

namespace {

/// A quartz-like sand of grain density 2650 kg/m^3 (the built-in quartz has 2200), under the
/// built-in name "quartz": a report that took the library's quartz would be wrong.
json sceneWithOwnSand() {
  json s = testutil::smallImpactScene(0.03, 0.005, 2e-5);
  s["materials"] = {{"quartz", {{"kind", "granular"}, {"grain_density", 2650.0}, {"grain_shear_modulus", 31e9},
                                {"grain_poisson", 0.17}, {"friction", 0.63}}}};
  return s;
}

PointData pointOf(const json& scene, const json& result) {
  PointData p;
  p.id = "p";
  p.scene = scene;
  p.result = RunResult::fromJson(result);
  return p;
}

}  // namespace

TEST(ReportSceneMaterials, TheEngineRecordsThePiGroupsOfTheScenesOwnMaterials) {
  const Scene s = parseScene(sceneWithOwnSand());
  Simulation sim(s);
  RunOptions o;
  o.out_dir = (std::filesystem::temp_directory_path() / "craterlab_scene_materials").string();
  o.progress = false;
  const RunResult r = sim.run(o);
  std::filesystem::remove_all(o.out_dir);
  ASSERT_TRUE(r.scaling.known);
  EXPECT_DOUBLE_EQ(r.scaling.target_density, 0.6 * 2650.0);
  EXPECT_DOUBLE_EQ(r.scaling.pi_4, 0.6 * 2650.0 / 1200.0);
  EXPECT_DOUBLE_EQ(r.scaling.pi_2, 9.8 * 0.005 / (100.0 * 100.0));
  // The scene's own entry replaced the library's: no crater_scaling, so no laboratory exponent.
  EXPECT_TRUE(std::isnan(r.scaling.experiment_a));
}

TEST(ReportSceneMaterials, TheReportUsesTheScenesDensities) {
  const json scene = parseScene(sceneWithOwnSand()).resolved();
  const double m = 1200 * M_PI * 0.005 * 0.005 * 0.01, R = 0.04, rho_t = 0.6 * 2650.0;
  json result = {{"crater", {{"rim_radius_m", R}, {"rim_found", true}}},
                 {"projectile", {{"mass_kg", m}, {"modelled_fraction", 1.0}}}};
  // A result from before the engine recorded its pi groups: the scene's library.
  const json old = figureData("scaling", {pointOf(scene, result)});
  ASSERT_EQ(old["materials"].size(), 1u);
  EXPECT_NEAR(old["materials"][0]["pi_R"][0].get<double>(), R * std::cbrt(rho_t / m), 1e-12);
  // A result with them: what it holds, whatever any library says.
  result["scaling"] = {{"material", "quartz"}, {"target_density_kg_m3", rho_t}, {"pi_2", 4.9e-6}, {"pi_4", 1.325},
                       {"pi_R", 1.2345}};
  const json now = figureData("scaling", {pointOf(scene, result)});
  EXPECT_DOUBLE_EQ(now["materials"][0]["pi_R"][0].get<double>(), 1.2345);
  EXPECT_DOUBLE_EQ(now["materials"][0]["pi_2"][0].get<double>(), 4.9e-6);
}
