// Unit: study files expand into distinct points with stable ids (grid, zip, union of blocks).
#include <gtest/gtest.h>

#include <set>

#include "util/config_reader.hpp"
#include "study.hpp"
#include "sweep_test_support.hpp"
#include "test_support.hpp"

using namespace crater;
using namespace crater::sweep;
using namespace crater::testutil;
using nlohmann::json;

namespace {

StudySpec load(const fs::path& dir, const std::string& text, std::vector<std::string> sets = {}) {
  writeFile(dir / "s.json", text);
  return loadStudy((dir / "s.json").string(), sets);
}

}  // namespace

TEST(StudyExpansion, UnionOfBlocksRunsASharedPointOnce) {
  // The porosity/Poisson study of the issue: 3 + 4 cells, (0.4, 0.25) in both blocks, 3
  // replicates of each: 18 points.
  const StudySpec s = loadStudy(std::string(CRATERLAB_SOURCE_DIR) + "/studies/porosity_poisson.json");
  const auto pts = expandStudy(s);
  ASSERT_EQ(pts.size(), 18u);
  std::set<std::pair<double, double>> combos;
  for (const auto& p : pts)
    combos.insert({p.scene["target"]["porosity"].get<double>(), p.scene["target"]["poisson"].get<double>()});
  const std::set<std::pair<double, double>> want = {{0.3, 0.25}, {0.4, 0.25}, {0.5, 0.25},
                                                    {0.4, 0.027}, {0.4, 0.1}, {0.4, 0.4}};
  EXPECT_EQ(combos, want);
  std::set<std::string> ensembles;
  for (const auto& p : pts) ensembles.insert(p.coords["replicate_of"].get<std::string>());
  EXPECT_EQ(ensembles.size(), 6u);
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

TEST(StudyExpansion, FieldReplicatesPerturbTheFieldAndKeepMemberZeroAsThePoint) {
  const fs::path d = scratchDir("replicates");
  const std::string base = R"({ "name": "g", "base": )" + smallImpactScene().dump() + R"(, "grid": { "projectile.speed": [100, 200] })";
  const auto plain = expandStudy(load(d, base + " }"));
  const auto reps = expandStudy(load(d, base + R"(, "replicates": { "count": 3, "field": "projectile.speed" } })"));
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(reps.size(), 6u);
  for (size_t g = 0; g < 2; ++g) {
    const double v = plain[g].scene["projectile"]["speed"].get<double>();
    for (int k = 0; k < 3; ++k) {
      const StudyPoint& p = reps[3 * g + size_t(k)];
      EXPECT_EQ(p.coords["replicate"].get<int>(), k);
      EXPECT_EQ(p.coords["replicate_of"].get<std::string>(), plain[g].id);  // member 0's id
      EXPECT_EQ(p.coords["projectile.speed"], plain[g].coords["projectile.speed"]);
      // k x 1e-12 m/s, as bench/rim_history.sh's members: 100.0 + k * 1e-12 in double.
      EXPECT_EQ(p.scene["projectile"]["speed"].get<double>(), v + double(k) * 1e-12);
      json same = p.scene, ref = plain[g].scene;
      same["projectile"].erase("speed");
      ref["projectile"].erase("speed");
      EXPECT_EQ(same, ref) << "a member differs from its point only in the perturbed field";
    }
    // Member 0 is the point itself: a study that gains replicates keeps its results.
    EXPECT_EQ(reps[3 * g].id, plain[g].id);
    EXPECT_EQ(reps[3 * g].scene, plain[g].scene);
  }
  std::set<std::string> ids;
  for (const auto& p : reps) ids.insert(p.id);
  EXPECT_EQ(ids.size(), 6u);
  fs::remove_all(d);
}

TEST(StudyExpansion, JitterReplicatesAreTheDefaultAndDrawEachMembersLatticeFromItsOwnSeed) {
  const fs::path d = scratchDir("replicates_jitter");
  const std::string base = R"({ "name": "g", "base": )" + smallImpactScene().dump() + R"(, "grid": { "projectile.speed": [100, 200] })";
  const auto plain = expandStudy(load(d, base + " }"));
  const auto reps = expandStudy(load(d, base + R"(, "replicates": 3 })"));
  const auto wide = expandStudy(load(d, base + R"(, "replicates": { "count": 3, "jitter": 0.1 } })"));
  ASSERT_EQ(reps.size(), 6u);
  for (size_t g = 0; g < 2; ++g)
    for (int k = 0; k < 3; ++k) {
      const StudyPoint& p = reps[3 * g + size_t(k)];
      EXPECT_EQ(p.coords["replicate"].get<int>(), k);
      EXPECT_EQ(p.coords["replicate_of"].get<std::string>(), reps[3 * g].id);
      EXPECT_EQ(p.scene["resolution"]["jitter"].get<double>(), Replicates::kDefaultJitter);
      EXPECT_EQ(p.scene["resolution"]["seed"].get<long>(), k);
      EXPECT_EQ(wide[3 * g + size_t(k)].scene["resolution"]["jitter"].get<double>(), 0.1);
      // Everything else is the point's scene: the speed is not touched.
      json same = p.scene, ref = plain[g].scene;
      same["resolution"].erase("jitter");
      same["resolution"].erase("seed");
      EXPECT_EQ(same, ref);
    }
  // An unjittered scene has no jitter fields, so its id is what it was before they existed.
  EXPECT_FALSE(plain[0].scene["resolution"].contains("jitter"));
  // A scene that gives its own jitter keeps it; the replicates only vary the seed.
  const auto own = expandStudy(load(d, base + R"(, "set": { "resolution.jitter": 0.02 }, "replicates": 2 })"));
  EXPECT_EQ(own[1].scene["resolution"]["jitter"].get<double>(), 0.02);
  EXPECT_EQ(own[1].scene["resolution"]["seed"].get<long>(), 1);
  EXPECT_THROW(load(d, base + R"(, "replicates": { "count": 2, "jitter": 0.5 } })"), SceneError);
  EXPECT_THROW(load(d, base + R"(, "replicates": { "count": 2, "jitter": 0.1, "step": 1e-12 } })"), SceneError);
  fs::remove_all(d);
}

TEST(StudyExpansion, ABlocksReplicatesReplaceTheStudysAndMayPerturbAnotherField) {
  const fs::path d = scratchDir("replicates_block");
  const auto pts = expandStudy(load(d, R"({ "name": "g", "base": )" + smallImpactScene().dump() + R"(, "replicates": 2,
    "blocks": [ { "set": { "target.material": "glass" } },
                { "set": { "target.material": "quartz" }, "replicates": { "count": 3, "field": "target.porosity", "step": 0.01 } },
                { "set": { "target.poisson": 0.3 }, "replicates": 1 } ] })"));
  ASSERT_EQ(pts.size(), 2u + 3u + 1u);
  EXPECT_EQ(pts[1].scene["resolution"]["seed"].get<long>(), 1);  // the study's replicates: jitter
  EXPECT_FALSE(pts[2].scene["resolution"].contains("jitter"));  // the block's own: the field
  const double phi = pts[2].scene["target"]["porosity"].get<double>();
  EXPECT_EQ(pts[4].scene["target"]["porosity"].get<double>(), phi + 2 * 0.01);
  EXPECT_EQ(pts[4].coords["replicate_of"].get<std::string>(), pts[2].id);
  EXPECT_FALSE(pts[5].coords.contains("replicate"));  // one run: no replicate coordinate
  fs::remove_all(d);
}

TEST(StudyExpansion, EveryShippedStudyExpandsIntoValidScenes) {
  // A shipped study whose field names or values have fallen behind the scene schema (or whose
  // target is below 1.5 x the planned crater without saying so) would fail only when a user runs
  // it. expandStudy validates every point's scene as `crater run` does.
  int studies = 0;
  for (const auto& e : fs::directory_iterator(fs::path(CRATERLAB_SOURCE_DIR) / "studies")) {
    if (e.path().extension() != ".json") continue;
    ++studies;
    SCOPED_TRACE(e.path().filename().string());
    try {
      EXPECT_GT(expandStudy(loadStudy(e.path().string())).size(), 0u);
    } catch (const std::exception& err) {
      ADD_FAILURE() << err.what();
    }
  }
  EXPECT_GE(studies, 10);
}
