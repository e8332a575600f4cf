// Unit: study files expand into distinct points with stable ids (grid, zip, union of blocks).
#include <gtest/gtest.h>

#include <set>

#include "config_reader.hpp"
#include "study.hpp"
#include "sweep_test_support.hpp"
#include "test_support.hpp"

using namespace crater;
using namespace crater::sweep;
using namespace crater::testutil;

namespace {

StudySpec load(const fs::path& dir, const std::string& text, std::vector<std::string> sets = {}) {
  writeFile(dir / "s.json", text);
  return loadStudy((dir / "s.json").string(), sets);
}

}  // namespace

TEST(StudyExpansion, UnionOfBlocksRunsASharedPointOnce) {
  // The porosity/Poisson study of the issue: 3 + 4 points, (0.4, 0.25) in both blocks.
  const StudySpec s = loadStudy(std::string(CRATERLAB_SOURCE_DIR) + "/studies/porosity_poisson.json");
  const auto pts = expandStudy(s);
  ASSERT_EQ(pts.size(), 6u);
  std::set<std::pair<double, double>> combos;
  for (const auto& p : pts)
    combos.insert({p.scene["target"]["porosity"].get<double>(), p.scene["target"]["poisson"].get<double>()});
  const std::set<std::pair<double, double>> want = {{0.3, 0.25}, {0.4, 0.25}, {0.5, 0.25},
                                                    {0.4, 0.027}, {0.4, 0.1}, {0.4, 0.4}};
  EXPECT_EQ(combos, want);
  EXPECT_EQ(s.axisFields(), (std::vector<std::string>{"target.porosity", "target.poisson"}));
}

TEST(StudyExpansion, GridIsCartesianAndZipIsLockStep) {
  const fs::path d = scratchDir("expand");
  const StudySpec s = load(d, R"({ "name": "g", "base": )" + smallImpactScene().dump() + R"(,
    "blocks": [ { "grid": { "projectile.speed": [100, 200, 300], "target.material": ["glass", "quartz"] } },
                { "zip": { "projectile.speed": [400, 500], "run.end_time": [0.01, 0.02] } } ] })");
  const auto pts = expandStudy(s);
  ASSERT_EQ(pts.size(), 8u);
  EXPECT_EQ(pts[6].scene["projectile"]["speed"].get<double>(), 400.0);
  EXPECT_EQ(pts[6].scene["run"]["end_time"].get<double>(), 0.01);
  EXPECT_EQ(pts[7].scene["run"]["end_time"].get<double>(), 0.02);
  std::set<std::string> ids;
  for (const auto& p : pts) ids.insert(p.id);
  EXPECT_EQ(ids.size(), 8u);
  fs::remove_all(d);
}

TEST(StudyExpansion, IdsAreHashesOfTheCanonicalScene) {
  const fs::path d = scratchDir("ids");
  const std::string text = R"({ "name": "g", "base": )" + smallImpactScene().dump() +
                           R"(, "grid": { "projectile.speed": [100, 200] } })";
  const auto a = expandStudy(load(d, text));
  const auto b = expandStudy(load(d, text));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].id, b[0].id);  // re-expanding is idempotent
  EXPECT_EQ(a[0].id, pointId(a[0].scene));
  // A permission is not part of the identity: allowing a small target keeps the id (and the
  // results of a point that was run before the field existed).
  auto without = a[0].scene;
  without["run"].erase("allow_small_target");
  EXPECT_EQ(a[0].id, hashText(without.dump()));
  EXPECT_EQ(a[0].id.size(), 16u);
  // 100 and 100.0 are the same scene; writing a default explicitly changes nothing.
  const auto c = expandStudy(load(d, R"({ "name": "g", "base": )" + smallImpactScene().dump() +
                                         R"(, "set": { "gravity": 9.8 }, "grid": { "projectile.speed": [100.0] } })"));
  EXPECT_EQ(c[0].id, a[0].id);
  // --set makes a coarser copy with other ids; setting a swept field collapses the axis.
  const auto e = expandStudy(load(d, text, {"resolution.h=0.006"}));
  EXPECT_NE(e[0].id, a[0].id);
  EXPECT_EQ(e[0].scene["resolution"]["h"].get<double>(), 0.006);
  EXPECT_EQ(expandStudy(load(d, text, {"projectile.speed=150"})).size(), 1u);
  fs::remove_all(d);
}

TEST(StudyExpansion, StrictJsonRefusesDuplicateKeys) {
  EXPECT_THROW(parseStrictJson(R"({"a": {"b": 1, "b": 2}})", "x"), SceneError);
  try {
    parseStrictJson(R"({"a": {"b": 1, "b": 2}})", "x");
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("a.b"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(parseStrictJson(R"({"a": {"b": 1}, "c": {"b": 2}, "d": [{"b": 1}, {"b": 2}]})", "x"));
}
