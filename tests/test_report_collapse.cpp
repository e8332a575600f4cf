// Unit: `sweep report --table collapse` gives one row per released column, its replicate members
// pooled (the runout's mean and standard error), and beside it where the potential energy it
// released went (result.json `energy` as shares of it): the viscosity, the deviatoric stress,
// the floor. Results that gave fractions of 1 J show no shares.
#include <gtest/gtest.h>

#include <algorithm>

#include "report/report_tables.hpp"
#include "sweep_test_support.hpp"

using namespace crater::sweep;
using nlohmann::json;

namespace {

PointData column(const std::string& id, const std::string& of, int k, double runout, const char* energy_of) {
  PointData p;
  p.id = id;
  p.coords = json::object();
  if (!of.empty()) p.coords = {{"replicate", k}, {"replicate_of", of}};
  p.scene = {{"geometry", "rz"}, {"resolution", {{"h", 0.00258}}}, {"target", {{"material", "quartz"}}}};
  p.result = crater::RunResult::fromJson(
      {{"collapse", {{"aspect_ratio", 1.0}, {"runout", runout}, {"at_rest", true}, {"rest_time_s", 0.2}}},
       {"energy", {{"viscous_heat_fraction", 0.672}, {"deviatoric_work_fraction", 0.199},
                   {"boundary_work_fraction", 0.128}, {"of", energy_of}}},
       {"run", {{"wall_s", 30.0}}}});
  return p;
}

std::string at(const Table& t, size_t row, const char* name) {
  return t.rows[row][size_t(std::find(t.header.begin(), t.header.end(), name) - t.header.begin())];
}

}  // namespace

TEST(ReportCollapse, ShowsWhereTheReleasedEnergyWentOnlyWhereItIsGivenAsShares) {
  const Table t = reportTable("collapse", {column("new", "", 0, 0.7, "released potential energy"),
                                           column("old", "", 0, 0.7, "")});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(at(t, 0, "runout"), "0.700");
  EXPECT_EQ(at(t, 0, "viscous_share"), "0.672");
  EXPECT_EQ(at(t, 0, "deviatoric_share"), "0.199");
  EXPECT_EQ(at(t, 0, "floor_share"), "0.128");
  // A result written before the shares (its fractions were of 1 J) shows none.
  EXPECT_EQ(at(t, 1, "viscous_share"), "");
  EXPECT_EQ(at(t, 1, "floor_share"), "");
}

TEST(ReportCollapse, PoolsTheReplicateMembersOfAColumn) {
  // Runouts 0.6, 0.7, 0.8: mean 0.7, sd 0.1, se 0.1 / sqrt 3 = 0.058; a single point: no se.
  const Table t = reportTable("collapse", {column("a0", "a0", 0, 0.6, "released potential energy"),
                                           column("a1", "a0", 1, 0.7, "released potential energy"),
                                           column("b", "", 0, 0.9, "released potential energy"),
                                           column("a2", "a0", 2, 0.8, "released potential energy")});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(at(t, 0, "members"), "3");
  EXPECT_EQ(at(t, 0, "runout"), "0.700");
  EXPECT_EQ(at(t, 0, "runout_se"), "0.058");
  EXPECT_EQ(at(t, 1, "members"), "1");
  EXPECT_EQ(at(t, 1, "runout"), "0.900");
  EXPECT_EQ(at(t, 1, "runout_se"), "");
}
