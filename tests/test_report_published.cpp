// Unit: `sweep report --table published` puts the 8 published runs beside a study's runs of the
// same sand and speed on the reference bed (porosity 0.4, Poisson 0.25), replicates pooled,
// with the difference per cell; other beds and speeds are left out.
#include <gtest/gtest.h>

#include <algorithm>

#include "report/report_tables.hpp"

using namespace crater::sweep;
using nlohmann::json;

namespace {

PointData run(const std::string& sand, double speed, double porosity, double R_cm, double d_cm) {
  PointData p;
  p.id = sand + std::to_string(speed) + std::to_string(R_cm);
  p.coords = json::object();
  p.scene = {{"geometry", "rz"},
             {"resolution", {{"h", 0.00258}}},
             {"target", {{"material", sand}, {"porosity", porosity}, {"poisson", 0.25}}},
             {"projectile", {{"speed", speed}}}};
  p.result = crater::RunResult::fromJson(
      {{"crater", {{"rim_radius_m", R_cm / 100}, {"depth_m", d_cm / 100}, {"rim_found", true}}},
       {"run", {{"t_end_s", 0.3}, {"wall_s", 1.0}}}});
  return p;
}

}  // namespace

TEST(ReportPublished, OursBesideThePublishedRunsWithTheDifference) {
  const std::vector<PointData> pts = {run("quartz", 100, 0.4, 5.0, 3.0), run("quartz", 100, 0.4, 5.4, 3.5),
                                      run("quartz", 100, 0.5, 9.9, 9.9),  // another bed: not run 5
                                      run("glass", 1000, 0.4, 15.4, 5.9), run("glass", 150, 0.4, 7.0, 3.0)};
  const Table t = reportTable("published", pts);
  auto col = [&](const std::string& n) { return size_t(std::find(t.header.begin(), t.header.end(), n) - t.header.begin()); };
  ASSERT_EQ(t.rows.size(), 2u);  // runs 4 and 5 only: no published run at 150 m/s
  const auto& glass = t.rows[0];
  const auto& quartz = t.rows[1];
  EXPECT_EQ(glass[col("run")], "4");
  EXPECT_EQ(glass[col("R_rim_pub_cm")], "14.0");
  EXPECT_EQ(glass[col("R_rim_diff")], "+10%");
  EXPECT_EQ(glass[col("d_c_diff")], "+0%");
  EXPECT_EQ(quartz[col("run")], "5");
  EXPECT_EQ(quartz[col("runs")], "2");
  EXPECT_EQ(quartz[col("R_rim_cm")], "5.20 ± 0.20");  // the two replicates' mean ± se
  EXPECT_EQ(quartz[col("R_rim_diff")], "+11%");
  EXPECT_EQ(quartz[col("d_c_cm")], "3.25 ± 0.25");
  EXPECT_EQ(quartz[col("d_c_diff")], "+30%");
  EXPECT_EQ(quartz[col("alpha_pub")], "2.48");
  EXPECT_EQ(quartz[col("alpha")], "");  // no attenuation fit in these results
}
