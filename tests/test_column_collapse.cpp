// Physics: a granular column released on a wide rigid floor (docs/validation.md, column
// collapse). The floor reaches target.floor_radius; the column spreads into a heap on it, lower
// than it stood, comes to rest and stays there; no grain leaves the floor; the energy budget
// closes against the potential energy released. The deposit's radius and height are read from
// the surface profile, a thin front's empty bins allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "run/simulation.hpp"
#include "scene/lattice.hpp"
#include "scene/setup.hpp"
#include "util/config_reader.hpp"

using namespace crater;

namespace {
/// A quartz column R0 = 3 cm, H0 = 3 cm on a 5 mm floor of radius 12 cm, rz at h = 0.5 cm, 0.6 s
/// (at this resolution the column creeps for 0.14 s before it falls; at 0.258 cm it falls at once).
nlohmann::json columnScene() {
  return nlohmann::json::parse(R"({
    "geometry": "rz",
    "target": { "shape": "cylinder", "radius": 0.03, "depth": 0.035, "walls": "floor", "floor_radius": 0.12,
                "shell": 0.005, "material": "quartz" },
    "projectile": null,
    "resolution": { "h": 0.005 },
    "run": { "end_time": 0.6 } })");
}
}  // namespace

TEST(ColumnCollapse, TheFloorReachesItsRadiusAndOnlyTheFloor) {
  const Scene s = parseScene(columnScene());
  Particles P;
  buildTarget(s, s.targetMaterial(), P);
  double floor_edge = 0.0, column_edge = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    if (P.fixed[i]) floor_edge = std::max(floor_edge, P.x[i].x());
    else column_edge = std::max(column_edge, P.x[i].x());
    if (P.x[i].x() > 0.03) {
      EXPECT_TRUE(P.fixed[i]) << "a moving particle outside the column at r = " << P.x[i].x();
    }
    if (P.fixed[i]) {
      EXPECT_LT(P.x[i].z(), -0.03) << "a floor particle above the floor";
    }
  }
  EXPECT_NEAR(floor_edge, 0.1175, 1e-9);   // the last ring (k + 1/2) h within 12 cm
  EXPECT_NEAR(column_edge, 0.0275, 1e-9);  // within 3 cm
}

TEST(ColumnCollapse, AFloorRadiusOnlyForACylinderOnAFloorAndNotInsideIt) {
  auto expectRefused = [](nlohmann::json j, const char* what) {
    try {
      parseScene(j);
      ADD_FAILURE() << what << ": accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("target.floor_radius"), std::string::npos) << e.what();
    }
  };
  auto j = columnScene();
  j["target"]["floor_radius"] = 0.02;
  expectRefused(j, "inside the column");
  j = columnScene();
  j["target"]["walls"] = "shell";
  expectRefused(j, "a walled cylinder");
  j = columnScene();
  j["target"]["shape"] = "hemisphere";
  expectRefused(j, "a hemisphere");
  // A scene without one keeps its canonical text (and its study point id).
  j = columnScene();
  j["target"].erase("floor_radius");
  EXPECT_FALSE(parseScene(j).resolved()["target"].contains("floor_radius"));
}

TEST(ColumnCollapse, AColumnSpreadsIntoAHeapThatComesToRest) {
  const std::string out = (std::filesystem::temp_directory_path() / "craterlab_test_column_collapse").string();
  std::filesystem::remove_all(out);
  Simulation sim(parseScene(columnScene()));
  RunOptions o;
  o.out_dir = out;
  o.progress = false;
  const RunResult r = sim.run(o);
  ASSERT_TRUE(r.has_collapse);
  const ColumnCollapseResult& c = r.collapse;
  std::printf("H0/R0 %.3f: runout %.3f, H_final/R0 %.3f, at rest from %.3f s, KE end/peak %.2e, energy error %.3g%% of "
              "the released, %ld escaped\n", c.aspect_ratio, c.runout, c.final_height, c.rest_time_s,
              c.kinetic_end_over_peak, 100 * c.energy_error, r.run.escaped_particles);
  // The edge is the outermost ring plus half a spacing: R0, up to how far the settling moved
  // that ring (measured 3.8e-7 m, 1e-4 h).
  EXPECT_NEAR(c.initial.radius, 0.03, 1e-3 * 0.005);
  EXPECT_NEAR(c.aspect_ratio, 1.0, 0.01);
  // A cohesionless column as tall as wide cannot stand (Drucker-Prager, Y0 = 0): it spreads and
  // sinks. Measured 0.5 and 0.93 here (docs/validation.md has the study at h = 0.258 cm).
  EXPECT_GT(c.runout, 0.25);
  EXPECT_LT(c.final_height, 0.97);
  // It comes to rest and stays there: the kinetic energy at the end far below its peak.
  EXPECT_TRUE(c.at_rest);
  EXPECT_LT(c.kinetic_end_over_peak, ColumnCollapseResult::kRestFraction);
  EXPECT_EQ(r.run.escaped_particles, 0);
  EXPECT_LT(c.energy_error, 0.02);
  // Its energy budget is given as shares of the potential energy released (there is no impact
  // energy): at rest, that energy is heat in the sand and work taken up by the floor, and the
  // shares close to within the energy error. (As fractions of 1 J they once read as 0.6%.)
  const EnergyFractions& e = r.energy;
  std::printf("of the released: viscous heat %.3f, deviatoric work %.3f, internal %.3f, floor %.3f, kinetic %.2e\n",
              e.viscous_heat, e.deviatoric_work, e.internal, e.boundary_work, e.kinetic);
  EXPECT_EQ(e.of, "released potential energy");
  EXPECT_NEAR(e.kinetic + e.internal + e.boundary_work, 1.0, c.energy_error + 1e-9);
  EXPECT_GT(e.viscous_heat, 0.0);
  EXPECT_GT(e.deviatoric_work, 0.0);
  EXPECT_LT(e.viscous_heat + e.deviatoric_work, 1.0);
  std::filesystem::remove_all(out);
}

TEST(ColumnCollapse, TheHeapsEdgeAllowsOneEmptyBinNotTwo) {
  SurfaceProfile p;
  p.bin = 0.01;
  const double nan = std::nan("");
  p.z = {0.02, 0.015, 0.01, nan, 0.005, nan, nan, 0.005};
  p.r.resize(p.z.size());
  const DepositShape d = depositShape(p, -0.01);
  EXPECT_TRUE(d.found);
  EXPECT_NEAR(d.radius, 0.05, 1e-12);                // through the single gap, not past the double one
  EXPECT_NEAR(d.height, 0.02 + 0.005 + 0.01, 1e-12);  // the top centre + h/2 above the floor
}

TEST(ColumnCollapse, TheEdgeIsTheFarthestGrainPlusHalfASpacingNotTheBinsEdge) {
  // The runout moves continuously: a grain 0.3 bin into the last bin puts the edge at 0.8 bin.
  SurfaceProfile p;
  p.bin = 0.01;
  p.z = {0.02, 0.015, 0.01, 0.005};
  p.r.resize(p.z.size());
  p.reach = {0.005, 0.015, 0.025, 0.033};
  EXPECT_NEAR(depositShape(p, -0.01).radius, 0.033 + 0.005, 1e-12);
  p.reach[3] = 0.0362;
  EXPECT_NEAR(depositShape(p, -0.01).radius, 0.0362 + 0.005, 1e-12);
}
