// Unit: the pi groups of a report use the whole projectile's mass (docs/model.md 7), for results of
// this engine (projectile.modelled_fraction recorded) and for older results of symmetric runs,
// which held the modelled part's mass only (a quarter for "3d/4": pi_R 4^(1/3) too large).
#include <gtest/gtest.h>

#include <cmath>

#include "report/figures.hpp"
#include "report/report_tables.hpp"

using namespace crater::sweep;

namespace {
PointData point(bool quarter, bool old_result, double speed, double R) {
  const double m = 1200 * M_PI * 0.005 * 0.005 * 0.01;
  PointData p;
  p.id = "p";
  p.scene = {{"geometry", "3d"},
             {"symmetry", {{"x", quarter}, {"y", quarter}}},
             {"gravity", 9.8},
             {"resolution", {{"h", 0.005}}},
             {"target", {{"material", "quartz"}, {"porosity", 0.4}, {"poisson", 0.25}}},
             {"projectile", {{"material", "polycarbonate"}, {"radius", 0.005}, {"speed", speed}}}};
  const double fraction = quarter ? 0.25 : 1.0;
  nlohmann::json r = {{"crater", {{"rim_radius_m", R}, {"rim_found", true}}}};
  if (old_result)
    r["projectile"] = {{"mass_kg", m * fraction}};
  else
    r["projectile"] = {{"mass_kg", m}, {"modelled_fraction", fraction}};
  p.result = crater::RunResult::fromJson(r);
  return p;
}
}  // namespace

TEST(ReportProjectileMass, IsTheWholeBodyForNewAndOldResults) {
  const double m = 1200 * M_PI * 0.005 * 0.005 * 0.01;
  for (bool quarter : {false, true})
    for (bool old_result : {false, true})
      EXPECT_NEAR(projectileMass(point(quarter, old_result, 100, 0.04)), m, 1e-15) << quarter << old_result;
}

TEST(ReportProjectileMass, QuarterAndFullRunsGiveTheSamePiR) {
  const double m = 1200 * M_PI * 0.005 * 0.005 * 0.01;
  std::vector<PointData> full = {point(false, false, 100, 0.04), point(false, false, 200, 0.05)};
  std::vector<PointData> old_quarter = {point(true, true, 100, 0.04), point(true, true, 200, 0.05)};
  const auto a = figureData("scaling", full), b = figureData("scaling", old_quarter);
  ASSERT_EQ(a["materials"].size(), 1u);
  ASSERT_EQ(b["materials"].size(), 1u);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(a["materials"][0]["pi_R"][i].get<double>(), b["materials"][0]["pi_R"][i].get<double>(), 1e-12);
  // pi_R = R (rho_t / m_p)^(1/3), rho_t = 2200 (1 - 0.4)
  EXPECT_NEAR(a["materials"][0]["pi_R"][0].get<double>(), 0.04 * std::cbrt(1320 / m), 1e-9);
}
