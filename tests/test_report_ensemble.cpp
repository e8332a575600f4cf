// Unit and behaviour: `sweep report --table ensemble` pools each point's replicate members
// (study "replicates") into one row: their number, mean, spread and standard error; the runs
// table shows the apparent crater where a result has it, and the scaling table fits it too.
#include <gtest/gtest.h>

#include <cmath>

#include "report/figures.hpp"
#include "report/report_tables.hpp"
#include "sweep_test_support.hpp"

using namespace crater::sweep;
using namespace crater::testutil;
using nlohmann::json;

namespace {

PointData member(const std::string& id, const std::string& of, int k, const std::string& geometry, double R_cm,
                 double wall_s) {
  PointData p;
  p.id = id;
  p.coords = json::object();
  if (!of.empty()) p.coords = {{"replicate", k}, {"replicate_of", of}};
  p.scene = {{"geometry", geometry},
             {"resolution", {{"h", 0.005}}},
             {"target", {{"material", "quartz"}}},
             {"projectile", {{"speed", 100.0}}}};
  p.result = crater::RunResult::fromJson(
      {{"crater", {{"rim_radius_m", R_cm / 100}, {"depth_m", 0.03}, {"rim_found", true}}},
       {"run", {{"t_end_s", 0.1}, {"wall_s", wall_s}, {"energy_error", 0.01 * k}}}});
  return p;
}

std::vector<std::vector<std::string>> rows(const std::vector<PointData>& pts) { return reportTable("ensemble", pts).rows; }

size_t column(const std::string& name) {
  const auto h = reportTable("ensemble", {}).header;
  return size_t(std::find(h.begin(), h.end(), name) - h.begin());
}

}  // namespace

TEST(ReportEnsemble, PoolsTheMembersOfEachPoint) {
  // rz: 4.0, 5.0, 6.0 cm (mean 5, sd 1, se 1/sqrt 3); 3d: 5.0, 5.5; one point without replicates.
  const std::vector<PointData> pts = {member("a0", "a0", 0, "rz", 4.0, 10), member("a1", "a0", 1, "rz", 5.0, 20),
                                      member("b0", "b0", 0, "3d", 5.0, 100), member("a2", "a0", 2, "rz", 6.0, 30),
                                      member("b1", "b0", 1, "3d", 5.5, 300), member("c", "", 0, "rz", 7.0, 1)};
  const auto r = rows(pts);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0][column("geometry")], "rz");
  EXPECT_EQ(r[0][column("members")], "3");
  EXPECT_EQ(r[0][column("rim_found")], "3");
  EXPECT_EQ(r[0][column("R_rim_mean_cm")], "5.000");
  EXPECT_EQ(r[0][column("R_rim_sd_cm")], "1.000");
  EXPECT_EQ(r[0][column("R_rim_se_cm")], "0.577");
  EXPECT_EQ(r[0][column("R_rim_min_cm")], "4.000");
  EXPECT_EQ(r[0][column("R_rim_max_cm")], "6.000");
  EXPECT_EQ(r[0][column("energy_error_max")], "0.02");
  EXPECT_EQ(r[0][column("wall_s_mean")], "20.0");
  EXPECT_EQ(r[1][column("geometry")], "3d");
  EXPECT_EQ(r[1][column("members")], "2");
  EXPECT_EQ(r[1][column("R_rim_mean_cm")], "5.250");
  EXPECT_EQ(r[1][column("R_rim_sd_cm")], "0.354");
  // A single run: its value, no spread.
  EXPECT_EQ(r[2][column("members")], "1");
  EXPECT_EQ(r[2][column("R_rim_mean_cm")], "7.000");
  EXPECT_EQ(r[2][column("R_rim_sd_cm")], "");
  // A member without a rim (a crater filling the target) is counted but not averaged.
  std::vector<PointData> with_miss = pts;
  with_miss[3].result.crater.found = false;  // a2, the 6 cm rim
  const auto m = rows(with_miss);
  EXPECT_EQ(m[0][column("members")], "3");
  EXPECT_EQ(m[0][column("rim_found")], "2");
  EXPECT_EQ(m[0][column("R_rim_mean_cm")], "4.500");
  // The apparent crater, over the members that have one: none here, so the columns are empty.
  EXPECT_EQ(r[0][column("V_app_mean_cm3")], "");
  std::vector<PointData> with_app = pts;
  for (size_t i : {0, 1}) {  // a0, a1: 30 and 40 cm^3 at 3.0 and 3.2 cm; a2 has none
    with_app[i].result.crater.apparent_found = true;
    with_app[i].result.crater.apparent_radius = 0.030 + 0.002 * double(i);
    with_app[i].result.crater.apparent_volume = (30.0 + 10.0 * double(i)) * 1e-6;
  }
  const auto a = rows(with_app);
  EXPECT_EQ(a[0][column("R_app_mean_cm")], "3.100");
  EXPECT_EQ(a[0][column("R_app_se_cm")], "0.100");
  EXPECT_EQ(a[0][column("V_app_mean_cm3")], "35.00");
  EXPECT_EQ(a[0][column("V_app_se_cm3")], "5.00");
  EXPECT_EQ(a[0][column("R_rim_mean_cm")], "5.000");  // the rim still over all three
  // Points whose fields are all in their block's set are labelled by the run.
  EXPECT_NE(r[0][column("point")].find("rz"), std::string::npos) << r[0][column("point")];
}

TEST(ReportEnsemble, TwoSchemesAtOneResolutionAreLabelledApart) {
  // A convergence study's blocks: the published scheme and the switch at one h. Each row names
  // the schemes beyond the paper's that its scene chose; the published one names none.
  std::vector<PointData> pts = {member("a0", "a0", 0, "rz", 5.0, 10), member("b0", "b0", 0, "rz", 6.0, 10)};
  pts[1].scene["viscosity"] = {{"scheme", "morris_monaghan"}};
  pts[1].scene["numerics"] = {{"continuity", "mass"}, {"contact", "tensionless"}};
  const auto r = rows(pts);
  ASSERT_EQ(r.size(), 2u);
  const std::string a = r[0][column("point")], b = r[1][column("point")];
  EXPECT_EQ(a.find("morris"), std::string::npos) << a;
  EXPECT_NE(b.find(", morris_monaghan"), std::string::npos) << b;
  EXPECT_NE(b.find(", mass continuity"), std::string::npos) << b;
  EXPECT_NE(b.find(", tensionless"), std::string::npos) << b;
  pts[1].scene["numerics"] = {{"continuity", "corrected"}};
  const std::string c = rows(pts)[1][column("point")];
  EXPECT_NE(c.find(", corrected continuity"), std::string::npos) << c;
}

TEST(ReportEnsemble, FigureDataHoldsEveryMember) {
  const std::vector<PointData> pts = {member("a0", "a0", 0, "rz", 4.0, 10), member("b0", "b0", 0, "3d", 5.0, 100),
                                      member("a1", "a0", 1, "rz", 6.0, 20)};
  const json d = figureData("ensemble", pts);
  ASSERT_EQ(d["groups"].size(), 2u);
  EXPECT_EQ(d["groups"][0]["R_rim_cm"], json({4.0, 6.0}));
  EXPECT_DOUBLE_EQ(d["groups"][0]["mean"].get<double>(), 5.0);
  EXPECT_EQ(d["groups"][1]["geometry"], "3d");
  EXPECT_FALSE(d["groups"][1].contains("sd"));  // one run
}

TEST(ReportEnsemble, ReplicatesOfOneSpeedAreNotAVelocitySeries) {
  // Members of one point differ in speed by k x 1e-12 m/s: no pi-scaling fit over them.
  std::vector<PointData> pts;
  for (int k = 0; k < 3; ++k) {
    PointData p = member("m" + std::to_string(k), "m0", k, "rz", 4.0 + k, 10);
    p.scene["gravity"] = 9.8;
    p.scene["target"] = {{"material", "quartz"}, {"porosity", 0.4}, {"poisson", 0.25}};
    p.scene["projectile"] = {{"material", "polycarbonate"}, {"radius", 0.005}, {"speed", 100.0 + k * 1e-12}};
    p.result.projectile.mass_kg = 9.4e-4;
    p.result.projectile.modelled_fraction = 1.0;
    pts.push_back(p);
  }
  const Table t = reportTable("scaling", pts);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][2], "(needs 2+ speeds)");
  EXPECT_FALSE(figureData("scaling", pts)["materials"][0].contains("fit"));
}

TEST(ReportEnsemble, ConvergencePoolsTheMembersOfEachResolution) {
  // h = 0.5 cm: 4 and 6 cm (mean 5); h = 0.25 cm: 5.5 and 6.5 cm (mean 6, the reference).
  std::vector<PointData> pts = {member("c0", "c0", 0, "rz", 4.0, 10), member("c1", "c0", 1, "rz", 6.0, 30),
                                member("f0", "f0", 0, "rz", 5.5, 100), member("f1", "f0", 1, "rz", 6.5, 300)};
  for (size_t i = 2; i < 4; ++i) pts[i].scene["resolution"]["h"] = 0.0025;
  const Table t = reportTable("convergence", pts, "resolution.h");
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][0], "0.0025");
  EXPECT_EQ(t.rows[0][col("members")], "2");
  EXPECT_EQ(t.rows[0][col("R_rim_cm")], "6.000");
  EXPECT_EQ(t.rows[0][col("R_rim_se_cm")], "0.500");
  EXPECT_EQ(t.rows[0][col("reference")], "yes");
  EXPECT_EQ(t.rows[1][col("R_rim_cm")], "5.000");
  EXPECT_EQ(t.rows[1][col("change_vs_reference_pct")], "-16.7");
  EXPECT_EQ(t.rows[1][col("wall_s")], "20.0");  // the cost of one run
  // Without replicates: one row per run, as before.
  const Table plain = reportTable("convergence", {pts[0], pts[2]}, "resolution.h");
  EXPECT_EQ(plain.header.size(), 8u);
  EXPECT_EQ(plain.rows.size(), 2u);
}

TEST(ReportEnsemble, ASweptStudyWithReplicatesReportsOneRowPerPoint) {
  // Unstruck 3 cm targets without gravity, 1e-5 s: milliseconds per run. The replicates
  // perturb the porosity; two porosities x 3 members.
  const fs::path d = scratchDir("report_ensemble");
  writeFile(d / "s.json", R"({ "name": "ens", "base": { "geometry": "3d", "projectile": null, "gravity": 0.0,
      "target": { "shape": "hemisphere", "radius": 0.03, "shell": 0.005, "material": "quartz",
                  "porosity": 0.4, "poisson": 0.25 },
      "resolution": { "h": 0.005 }, "run": { "end_time": 1e-5 } },
    "grid": { "target.porosity": [0.35, 0.4] },
    "replicates": { "count": 3, "field": "target.porosity", "step": 1e-9 } })");
  const std::string sweep = std::string(SWEEP_BIN), study = (d / "s.json").string(), work = " --workdir " + (d / "w").string();
  const auto run = runCommand(sweep + " run " + study + work + " --quiet --jobs 2 --threads 1");
  ASSERT_EQ(run.status, 0) << run.output;
  const auto rep = runCommand(sweep + " report " + study + work + " --table ensemble --format csv");
  ASSERT_EQ(rep.status, 0) << rep.output;
  EXPECT_NE(rep.output.find("\ntarget.porosity=0.35,3d,3,"), std::string::npos) << rep.output;
  EXPECT_NE(rep.output.find("\ntarget.porosity=0.4,3d,3,"), std::string::npos) << rep.output;
  EXPECT_EQ(std::count(rep.output.begin(), rep.output.end(), '\n'), 3) << rep.output;
  // sweep results lists every member with its replicate number.
  const auto res = runCommand(sweep + " results " + study + work + " --format csv");
  ASSERT_EQ(res.status, 0) << res.output;
  EXPECT_NE(res.output.find("target.porosity,replicate,status"), std::string::npos) << res.output;
  EXPECT_EQ(std::count(res.output.begin(), res.output.end(), '\n'), 7) << res.output;
  fs::remove_all(d);
}

TEST(ReportRuns, ShowsTheApparentCraterWhereTheResultHasIt) {
  std::vector<PointData> pts = {member("a0", "", 0, "rz", 4.0, 10), member("b0", "", 0, "3d", 5.0, 100)};
  pts[0].result.crater.apparent_found = true;
  pts[0].result.crater.apparent_radius = 0.0385;
  pts[0].result.crater.apparent_volume = 34.9e-6;
  const Table t = reportTable("runs", pts);
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][col("R_rim_cm")], "4.000");
  EXPECT_EQ(t.rows[0][col("R_app_cm")], "3.850");
  EXPECT_EQ(t.rows[0][col("V_app_cm3")], "34.90");
  // A result written before the engine recorded it (or a target without a cavity): empty.
  EXPECT_EQ(t.rows[1][col("R_app_cm")], "");
  EXPECT_EQ(t.rows[1][col("V_app_cm3")], "");
}

TEST(ReportScaling, FitsTheApparentRadiusToo) {
  // Three speeds whose apparent radius grows as v^0.4, i.e. pi_R ~ pi_2^-0.2 (pi_2 = g r_p / v^2),
  // while the rim scatters: a_apparent is -0.200 exactly. A point without an apparent crater is
  // left out of that fit (4 points in the rim fit, 3 in the apparent one).
  std::vector<PointData> pts;
  const double speeds[] = {100.0, 200.0, 300.0, 300.0};
  const double rims[] = {4.0, 6.5, 6.9, 7.4};
  for (int k = 0; k < 4; ++k) {
    PointData p = member("s" + std::to_string(k), "", 0, "rz", rims[k], 10);
    p.scene["gravity"] = 9.8;
    p.scene["target"] = {{"material", "quartz"}, {"porosity", 0.4}, {"poisson", 0.25}};
    p.scene["projectile"] = {{"material", "polycarbonate"}, {"radius", 0.005}, {"speed", speeds[k]}};
    p.result.projectile.mass_kg = 9.4e-4;
    p.result.projectile.modelled_fraction = 1.0;
    p.result.diagnostics.peak_acceleration.fitted = k != 3;  // one run without a seismic fit
    p.result.diagnostics.peak_acceleration.fit.exponent = -3.0 - 0.1 * k;
    p.result.diagnostics.peak_acceleration.fit.log10_coefficient = 3.0 + k;  // 1e3, 1e4, 1e5 m/s^2
    if (k < 3) {
      p.result.crater.apparent_found = true;
      p.result.crater.apparent_radius = 0.03 * std::pow(speeds[k] / 100.0, 0.4);
    }
    pts.push_back(p);
  }
  const Table t = reportTable("scaling", pts);
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][col("points")], "4");
  EXPECT_EQ(t.rows[0][col("a_apparent")].substr(0, 6), "-0.200") << t.rows[0][col("a_apparent")];
  EXPECT_NE(t.rows[0][col("a_apparent")].find("(3)"), std::string::npos) << t.rows[0][col("a_apparent")];
  EXPECT_NE(t.rows[0][col("a")].substr(0, 6), "-0.200");  // the rims do not follow that law
  // The seismic decay per material: mean +- se of the fitted runs' k, geometric mean at the rim.
  EXPECT_EQ(t.rows[0][col("k_seismic")].substr(0, 6), "-3.100") << t.rows[0][col("k_seismic")];
  EXPECT_NE(t.rows[0][col("k_seismic")].find("0.058"), std::string::npos) << t.rows[0][col("k_seismic")];
  EXPECT_NE(t.rows[0][col("k_seismic")].find("(3)"), std::string::npos);
  EXPECT_EQ(t.rows[0][col("a_z_rim_m_s2")], "1e+04");
}

TEST(ReportPorosityPoisson, PoolsEachCellAndMarksTheNeighboursThatDifferAt2Sigma) {
  // Three cells of one Poisson ratio, three members each: porosity 0.3 and 0.4 differ by 10
  // standard errors, 0.4 and 0.5 by less than one.
  auto cell = [](double porosity, const std::vector<double>& R_cm) {
    std::vector<PointData> out;
    const std::string of = "cell" + std::to_string(porosity);
    for (size_t k = 0; k < R_cm.size(); ++k) {
      PointData p = member(of + std::to_string(k), of, int(k), "rz", R_cm[k], 1.0);
      p.coords["target.porosity"] = porosity;
      p.scene["target"]["porosity"] = porosity;
      p.scene["target"]["poisson"] = 0.25;
      out.push_back(p);
    }
    return out;
  };
  std::vector<PointData> pts;
  for (auto&& c : {cell(0.3, {5.0, 5.1, 4.9}), cell(0.4, {6.0, 6.1, 5.9}), cell(0.5, {6.05, 6.15, 5.95})})
    pts.insert(pts.end(), c.begin(), c.end());
  const Table t = reportTable("porosity-poisson", pts);
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][col("members")], "3");
  EXPECT_EQ(t.rows[0][col("R_rim_cm")], "5.000 ± 0.058");
  EXPECT_EQ(t.rows[0][col("R_rim_vs_previous")], "");
  // (6.0 - 5.0) / hypot(0.0577, 0.0577) = 12.2 sigma: resolved.
  EXPECT_EQ(t.rows[1][col("R_rim_vs_previous")], "+20.0% (12.2 sigma) *");
  // 0.05 / 0.0816 = 0.6 sigma: not resolved, no mark.
  EXPECT_EQ(t.rows[2][col("R_rim_vs_previous")], "+0.8% (0.6 sigma)");
}

TEST(ReportEnsemble, ASuspectMemberIsLeftOutOfTheCratersMeanAndCounted) {
  // Three members, one of which blew up (its energy budget does not close: suspect): the
  // crater's mean is the other two's.
  std::vector<PointData> pts = {member("a0", "a0", 0, "rz", 5.0, 1.0), member("a1", "a0", 1, "rz", 6.0, 1.0),
                                member("a2", "a0", 2, "rz", 2.0, 1.0)};
  pts[2].result.run.suspect = true;
  const auto r = rows(pts);
  EXPECT_EQ(r[0][column("members")], "3");
  EXPECT_EQ(r[0][column("R_rim_mean_cm")], "5.500");
  EXPECT_EQ(r[0][column("suspect")], "1");
}
