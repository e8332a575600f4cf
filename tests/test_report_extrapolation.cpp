// Unit and behaviour: `sweep report --table extrapolation` (Richardson with the observed order
// and the grid convergence index, Celik et al. 2008). A measure f = f0 + C h^p sampled at three
// unequally spaced h gives back p and f0; a step that changes sign, or one within 2 se of the
// replicates, gives no order and says so; the table groups the points by scheme (all but h).
#include <gtest/gtest.h>

#include <cmath>

#include "report/report_tables.hpp"

using namespace crater::sweep;
using nlohmann::json;

TEST(ReportExtrapolation, RecoversTheOrderAndTheLimitOfASmoothSequence) {
  // The study's h: 0.258 / 0.194 / 0.129 cm (ratios 1.33 and 1.5).
  const double h1 = 0.129, h2 = 0.194, h3 = 0.258;
  for (const double p : {0.7, 1.0, 2.0}) {
    auto f = [&](double h) { return 4.5 - 3.0 * std::pow(h, p); };
    const RichardsonEstimate e = richardson(h1, f(h1), 0.0, h2, f(h2), 0.0, h3, f(h3), 0.0);
    EXPECT_EQ(e.status, "monotone");
    EXPECT_NEAR(e.order, p, 1e-9) << p;
    EXPECT_NEAR(e.extrapolated, 4.5, 1e-9) << p;
    // GCI: 1.25 |f2 - f1| / |f1| / (r21^p - 1), here 1.25 |f1 - f0| / |f1|.
    EXPECT_NEAR(e.gci_fine, 1.25 * std::abs(f(h1) - 4.5) / f(h1), 1e-9) << p;
  }
}

TEST(ReportExtrapolation, GivesNoOrderWhereTheStepsChangeSignOrAreNotResolved) {
  EXPECT_EQ(richardson(0.129, 4.0, 0.01, 0.194, 3.8, 0.01, 0.258, 3.9, 0.01).status, "oscillating: no order");
  const RichardsonEstimate noisy = richardson(0.129, 4.0, 0.05, 0.194, 3.9, 0.05, 0.258, 3.5, 0.05);
  EXPECT_EQ(noisy.status, "a step within 2 se: no order");  // 0.1 against 2 x 0.071
  EXPECT_TRUE(std::isnan(noisy.extrapolated));
  // The switch's d_c, fitted projectile, at 0.0968 / 0.129 / 0.194 cm: 4.526 / 4.154 / 3.886 cm.
  // The finer step is the larger: it diverges (Celik's absolute values would call it order 3.1).
  const RichardsonEstimate grows = richardson(0.0968, 4.526, 0.0, 0.129, 4.154, 0.0, 0.194, 3.886, 0.0);
  EXPECT_EQ(grows.status, "diverging: the steps do not shrink with h");
  EXPECT_TRUE(std::isnan(grows.extrapolated));
}

namespace {
PointData run(const std::string& id, double h, const std::string& scheme, double R_cm, double d_cm) {
  PointData p;
  p.id = id;
  p.coords = json::object();
  p.scene = {{"geometry", "rz"},
             {"resolution", {{"h", h}}},
             {"target", {{"material", "quartz"}}},
             {"projectile", {{"speed", 100.0}, {"radius", 0.005}}},
             {"viscosity", {{"scheme", scheme}}}};
  p.result = crater::RunResult::fromJson(
      {{"crater", {{"rim_radius_m", R_cm / 100}, {"depth_m", d_cm / 100}, {"rim_found", true}}},
       {"run", {{"t_end_s", 0.1}, {"wall_s", 1.0}}}});
  return p;
}
}  // namespace

TEST(ReportExtrapolation, OneRowPerMeasureForEachSchemeSweptOverThreeResolutions) {
  // Single runs (no se): d_c = 4.5 - 3 h (cm), R_rim constant then oscillating; a scheme at two h
  // only has no row.
  std::vector<PointData> pts;
  const double hs[] = {0.00258, 0.00194, 0.00129};
  const double R[] = {5.8, 5.7, 5.75};
  for (int k = 0; k < 3; ++k) pts.push_back(run("a" + std::to_string(k), hs[k], "morris_monaghan", R[k], 4.5 - 300 * hs[k]));
  pts.push_back(run("b0", 0.00258, "published", 5.0, 3.0));
  pts.push_back(run("b1", 0.00129, "published", 5.0, 3.5));
  // The same scheme with its projectile fitted (resolution.projectile_h = r_p / ceil(r_p / h)) is
  // a scheme of its own.
  for (int k = 0; k < 3; ++k) {
    PointData f = run("f" + std::to_string(k), hs[k], "morris_monaghan", 5.0, 4.0);
    f.scene["resolution"]["projectile_h"] = 0.005 / std::ceil(0.005 / hs[k] - 1e-9);
    pts.push_back(f);
  }
  const Table t = reportTable("extrapolation", pts);
  ASSERT_EQ(t.rows.size(), 6u);  // R_rim, d_c, R_app of morris_monaghan, then of it fitted
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  EXPECT_EQ(t.rows[0][col("scheme")], "quartz 100 m/s, rz, morris_monaghan");
  EXPECT_EQ(t.rows[0][col("measure")], "R_rim");
  EXPECT_EQ(t.rows[0][col("status")], "oscillating: no order");
  EXPECT_EQ(t.rows[1][col("measure")], "d_c");
  EXPECT_EQ(t.rows[1][col("h_cm")], "0.258 / 0.194 / 0.129");
  EXPECT_EQ(t.rows[1][col("order")], "1.00");
  EXPECT_EQ(t.rows[1][col("extrapolated_cm")], "4.500");
  EXPECT_EQ(t.rows[1][col("finest_minus_extrapolated_pct")], "-8.6");  // 4.113 against 4.5
  EXPECT_EQ(t.rows[2][col("status")], "a level has no value");  // no apparent crater in these results
  EXPECT_EQ(t.rows[3][col("scheme")], "quartz 100 m/s, rz, morris_monaghan, fitted projectile");
  EXPECT_EQ(t.rows[4][col("status")], "a step within 2 se: no order");  // equal values: no step at all
}
