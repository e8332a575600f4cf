// Behaviour: bad study files give a one-line error naming the field, a non-zero exit, and leave
// the study's database and folders exactly as they were.
#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

using namespace crater::testutil;

namespace {

const char* kScene = R"({ "geometry": "3d", "projectile": null, "gravity": 0.0,
    "target": { "shape": "hemisphere", "radius": 0.03, "shell": 0.005, "material": "quartz",
                "porosity": 0.4, "poisson": 0.25 },
    "resolution": { "h": 0.005 }, "run": { "end_time": 1e-5 } })";

std::string study(const std::string& body) { return "{ \"name\": \"bad\", \"base\": " + std::string(kScene) + ", " + body + " }"; }

/// Every file of a folder with its size and content, to compare before and after.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream b;
    b << in.rdbuf();
    s[fs::relative(e.path(), dir).string()] = b.str();
  }
  return s;
}

struct BadStudy {
  const char* name;
  std::string text;
  const char* field;
  std::string extra = "";
};

}  // namespace

TEST(StudyErrors, EachKindGivesOneLineNamingTheFieldAndLeavesTheDatabaseUnchanged) {
  const fs::path d = scratchDir("study_errors");
  const fs::path work = d / "work";
  const std::string sweep = std::string(SWEEP_BIN) + " run ";
  // A real database first: a one-point study of an unstruck target, run to completion.
  writeFile(d / "good.json", study(R"("grid": { "target.porosity": [0.4] })"));
  const auto good = runCommand(sweep + (d / "good.json").string() + " --workdir " + work.string() + " --quiet");
  ASSERT_EQ(good.status, 0) << good.output;
  const auto before = snapshot(work);
  ASSERT_TRUE(before.count("results.sqlite"));

  const std::vector<BadStudy> cases = {
      {"syntax error", "{ \"name\": \"bad\", ", "not valid JSON"},
      {"not an object", "[1, 2]", "JSON object"},
      {"missing name", "{ \"base\": " + std::string(kScene) + " }", "name"},
      {"bad name", R"({ "name": "a b/c", "base": {} })", "name"},
      {"unknown study field", study(R"("grids": {})"), "grids"},
      {"missing base", R"({ "name": "bad", "grid": { "target.porosity": [0.3] } })", "base"},
      {"base file not found", R"({ "name": "bad", "base": "no/such/scene.json" })", "base"},
      {"unknown axis field", study(R"("grid": { "target.porosty": [0.3] })"), "target.porosty"},
      {"empty axis", study(R"("grid": { "target.porosity": [] })"), "target.porosity"},
      {"axis not a list", study(R"("grid": { "projectile.speed": 100 })"), "projectile.speed"},
      {"porosity 1.2", study(R"("grid": { "target.porosity": [0.3, 1.2] })"), "target.porosity"},
      {"negative speed", study(R"("grid": { "projectile.speed": [-5] })"),
       "projectile.speed"},
      {"unknown material", study(R"("grid": { "target.material": ["quartz", "cheese"] })"), "target.material"},
      {"duplicate key", study(R"("grid": { "target.porosity": [0.3], "target.porosity": [0.5] })"), "duplicate"},
      {"zip lengths differ", study(R"("zip": { "target.porosity": [0.3, 0.5], "target.poisson": [0.2] })"),
       "target.poisson"},
      {"swept in grid and zip", study(R"("blocks": [ { "grid": { "target.porosity": [0.3] }, "zip": { "target.porosity": [0.5] } } ])"),
       "target.porosity"},
      {"value listed twice", study(R"("grid": { "target.poisson": [0.2, 0.2] })"), "target.poisson"},
      {"max_attempts 0", study(R"("max_attempts": 0)"), "max_attempts"},
      {"empty blocks", study(R"("blocks": [])"), "blocks"},
      {"swept and set", study(R"("blocks": [ { "grid": { "target.porosity": [0.3] }, "set": { "target.porosity": 0.5 } } ])"),
       "target.porosity"},
      {"poisson out of range in set", study(R"("set": { "target.poisson": 0.7 })"), "target.poisson"},
      {"replicates 0", study(R"("replicates": 0)"), "replicates"},
      {"replicates not an integer", study(R"("replicates": 2.5)"), "replicates"},
      {"replicates unknown key", study(R"("replicates": { "count": 2, "stride": 1 })"), "replicates.stride"},
      {"replicates step 0", study(R"("replicates": { "count": 2, "field": "target.porosity", "step": 0 })"),
       "replicates.step"},
      {"replicates step below precision", study(R"("replicates": { "count": 2, "field": "target.porosity", "step": 1e-30 })"),
       "replicates.step"},
      {"replicates of a text field", study(R"("replicates": { "count": 2, "field": "target.material" })"),
       "replicates.field"},
      {"replicates jitter 0.5", study(R"("replicates": { "count": 2, "jitter": 0.5 })"), "replicates.jitter"},
      {"speed replicates without a projectile", study(R"("replicates": { "count": 3, "field": "projectile.speed" })"),
       "projectile.speed"},
      {"replicate porosity out of range", study(R"("replicates": { "count": 3, "field": "target.porosity", "step": 0.3 })"),
       "target.porosity"},
      {"block replicates 20000", study(R"("blocks": [ { "replicates": 20000 } ])"), "blocks[0].replicates"},
      {"bad --set field", study(R"("grid": { "target.porosity": [0.4] })"), "target.porosty",
       "--set target.porosty=0.3"},
      {"bad --set syntax", study(R"("grid": { "target.porosity": [0.4] })"), "--set", "--set =3"},
  };
  EXPECT_GE(cases.size(), 15u);
  for (const auto& c : cases) {
    writeFile(d / "bad.json", c.text);
    const auto r = runCommand(sweep + (d / "bad.json").string() + " --workdir " + work.string() + " " + c.extra);
    EXPECT_NE(r.status, 0) << c.name;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": " << r.output;
    EXPECT_EQ(snapshot(work), before) << c.name << ": the work folder changed";
  }
  EXPECT_EQ(integrity(work / "results.sqlite"), "ok");
  fs::remove_all(d);
}
