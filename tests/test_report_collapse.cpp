// Unit: `sweep report --table collapse` shows, beside each released column's runout, where
// the potential energy it released went (result.json `energy` as shares of it): the viscosity,
// the deviatoric stress, the floor. Results that gave fractions of 1 J show no shares.
#include <gtest/gtest.h>

#include <algorithm>

#include "report/report_tables.hpp"
#include "sweep_test_support.hpp"

using namespace crater::sweep;
using nlohmann::json;

TEST(ReportCollapse, ShowsWhereTheReleasedEnergyWentOnlyWhereItIsGivenAsShares) {
  auto column = [](const std::string& id, const char* of) {
    PointData p;
    p.id = id;
    p.coords = json::object();
    p.scene = {{"geometry", "rz"}, {"resolution", {{"h", 0.00258}}}, {"target", {{"material", "quartz"}}}};
    p.result = crater::RunResult::fromJson(
        {{"collapse", {{"aspect_ratio", 1.0}, {"runout", 0.7}, {"at_rest", true}, {"rest_time_s", 0.2}}},
         {"energy", {{"viscous_heat_fraction", 0.672}, {"deviatoric_work_fraction", 0.199},
                     {"boundary_work_fraction", 0.128}, {"of", of}}},
         {"run", {{"wall_s", 30.0}}}});
    return p;
  };
  const Table t = reportTable("collapse", {column("new", "released potential energy"), column("old", "")});
  auto at = [&](size_t row, const char* name) {
    return t.rows[row][size_t(std::find(t.header.begin(), t.header.end(), name) - t.header.begin())];
  };
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(at(0, "runout"), "0.700");
  EXPECT_EQ(at(0, "viscous_share"), "0.672");
  EXPECT_EQ(at(0, "deviatoric_share"), "0.199");
  EXPECT_EQ(at(0, "floor_share"), "0.128");
  // A result written before the shares (its fractions were of 1 J) shows none.
  EXPECT_EQ(at(1, "viscous_share"), "");
  EXPECT_EQ(at(1, "floor_share"), "");
}
