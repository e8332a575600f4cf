// Behaviour: inputs and faults a new user meets, each refused or survived with one line that
// names the file, field or point, no crash, no hang, nothing half-written; wrong results are
// flagged, not passed as good ones. One block per case of the hardening issue:
//   1 memory and size are bounded before anything is allocated;
//   2 `sweep query` runs one read-only statement;
//   3 a damaged point file fails that point and lets the rest run;
//   4 wrong results do not pass as good ones;
//   5 an engine that cannot run is the driver's error;
//   6 messages name what is wrong;
//   7 series are stored one row per point and series;
//   8 re-ingesting after the database is lost records the attempts.
// (test_scene_errors and test_study_errors hold the other bad scene and study files.)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "io/run_result.hpp"
#include "sweep_test_support.hpp"

using namespace crater::testutil;
using nlohmann::json;

namespace {

/// The binaries under test; CRATERLAB_TEST_CRATER / CRATERLAB_TEST_SWEEP point them at another
/// build (to show that a case fails there).
std::string binary(const char* env, const char* built) { return std::getenv(env) ? std::getenv(env) : built; }
const std::string kCrater = binary("CRATERLAB_TEST_CRATER", CRATER_BIN), kSweep = binary("CRATERLAB_TEST_SWEEP", SWEEP_BIN);
const std::string kScenes = std::string(CRATERLAB_SOURCE_DIR) + "/scenes/";

/// A tiny unstruck or struck rz scene: milliseconds per run.
json tinyScene(bool projectile = true) {
  json s = json::parse(R"({ "geometry": "rz", "gravity": 0.0,
    "target": { "shape": "hemisphere", "radius": 0.03, "shell": 0.005, "material": "quartz" },
    "projectile": { "radius": 0.005, "speed": 50.0 },
    "resolution": { "h": 0.005 }, "run": { "end_time": 2e-5, "allow_small_target": true } })");
  if (!projectile) s["projectile"] = nullptr;
  return s;
}

/// A study of two tiny points.
std::string tinyStudy(const std::string& name) {
  json st = {{"name", name}, {"base", tinyScene()}, {"grid", {{"projectile.speed", {40.0, 50.0}}}}};
  return st.dump();
}

CommandResult craterCli(const std::string& args) { return runCommand(kCrater + " " + args); }
CommandResult sweep(const std::string& args) { return runCommand(kSweep + " " + args); }

/// The one line of an error: exactly one line, naming `what`.
void expectOneLine(const CommandResult& r, int status, const std::string& what) {
  EXPECT_EQ(r.status, status) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << "expected '" << what << "' in: " << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

int64_t scalar(const fs::path& db, const std::string& sql) {
  crater::db::Database d(db.string(), crater::db::Database::Mode::ReadOnly);
  return d.scalarInt(sql).value_or(-1);
}

double seconds(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- 1. memory and size ----

TEST(BadInputs, TooManyParticlesAreRefusedBeforeAnythingIsBuilt) {
  const fs::path d = scratchDir("bad_size");
  for (const std::string args : {"quick_quartz_rz.json --set resolution.h=1e-5", "quick_quartz_3d.json --set resolution.h=1e-4"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = craterCli("run " + kScenes + args + " --out " + (d / "out").string());
    EXPECT_LT(seconds(t0), 5.0) << args;
    expectOneLine(r, 2, "--max-particles");
    EXPECT_NE(r.output.find("run.max_particles"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "out" / "result.json"));
  }
  fs::remove_all(d);
}

TEST(BadInputs, PlanAnswersInUnderASecondForABillionParticles) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = craterCli("plan " + kScenes + "reference_quartz.json --set resolution.h=0.00018 --json");
  EXPECT_LT(seconds(t0), 1.0);
  ASSERT_EQ(r.status, 0) << r.output;
  const json plan = json::parse(r.output);
  EXPECT_GT(plan["particles"]["total"].get<double>(), 1e9);
  EXPECT_LT(plan["particles"]["limit"].get<double>(), plan["particles"]["total"].get<double>());
  const auto text = craterCli("plan " + kScenes + "reference_quartz.json --set resolution.h=0.00018");
  EXPECT_NE(text.output.find("crater run refuses this"), std::string::npos) << text.output;
  // The option raises the limit: planned against 1e12 particles, nothing is refused.
  const auto raised = craterCli("plan " + kScenes + "reference_quartz.json --set resolution.h=0.00018 --max-particles 1e12");
  EXPECT_EQ(raised.output.find("crater run refuses this"), std::string::npos) << raised.output;
}

TEST(BadInputs, AStudyOfAMillionPointsIsRefusedBeforeExpanding) {
  const fs::path d = scratchDir("bad_points");
  std::vector<double> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 10.0 + double(i);
  json st = {{"name", "huge"}, {"base", tinyScene()}, {"grid", {{"projectile.speed", v}, {"target.porosity", json::array()}}}};
  std::vector<double> phi(1000);
  for (size_t i = 0; i < phi.size(); ++i) phi[i] = 0.3 + 1e-4 * double(i);
  st["grid"]["target.porosity"] = phi;
  writeFile(d / "huge.json", st.dump());
  for (const std::string cmd : {"run", "expand"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = sweep(cmd + " " + (d / "huge.json").string() + " --workdir " + (d / "w").string());
    EXPECT_LT(seconds(t0), 5.0);
    expectOneLine(r, 2, "max_points");
  }
  EXPECT_FALSE(fs::exists(d / "w" / "results.sqlite"));
  fs::remove_all(d);
}

// ---- 2. sweep query: one read-only statement ----

TEST(BadInputs, QueryRunsOneReadOnlyStatement) {
  const fs::path d = scratchDir("bad_query");
  writeFile(d / "s.json", tinyStudy("q"));
  const std::string study = (d / "s.json").string() + " --workdir " + (d / "w").string();
  ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
  for (const std::string sql : {"", "   ", ";", "-- only a comment", "/* a comment */"})
    expectOneLine(sweep("query " + study + " '" + sql + "'"), 4, "empty SQL");
  const fs::path copy = d / "copy.sqlite";
  for (const std::string& sql : std::vector<std::string>{"VACUUM INTO '" + copy.string() + "'", "DELETE FROM points",
                                "ATTACH DATABASE '" + (d / "x.sqlite").string() + "' AS x", "PRAGMA user_version = 7",
                                "UPDATE points SET status = 'pending'"})
    expectOneLine(sweep("query " + study + " \"" + sql + "\""), 4, "read-only query");
  EXPECT_FALSE(fs::exists(copy));
  EXPECT_FALSE(fs::exists(d / "x.sqlite"));
  expectOneLine(sweep("query " + study + " 'SELECT 1; DROP TABLE results'"), 4, "more than one SQL statement");
  EXPECT_EQ(scalar(d / "w" / "results.sqlite", "SELECT COUNT(*) FROM results"), 2);
  EXPECT_EQ(scalar(d / "w" / "results.sqlite", "SELECT COUNT(*) FROM points WHERE status = 'done'"), 2);
  const auto ok = sweep("query " + study + " 'SELECT COUNT(*) AS n FROM study_points_v' --format csv");
  EXPECT_EQ(ok.status, 0);
  EXPECT_EQ(ok.output, "n\n2\n");
  // A statement that never ends is stopped at its time limit, with one line and a non-zero exit.
  const std::string forever = "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x+1 FROM c) SELECT count(*) FROM c";
  const auto t0 = std::chrono::steady_clock::now();
  expectOneLine(sweep("query " + study + " '" + forever + "' --timeout 2"), 4, "stopped after 2 s");
  EXPECT_LT(seconds(t0), 10.0);
  // The rows printed are capped unless asked: the rest is counted on stderr.
  const std::string many = "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x+1 FROM c WHERE x < 5000) SELECT x FROM c";
  const auto capped = sweep("query " + study + " '" + many + "' --format csv");
  EXPECT_EQ(capped.status, 0);
  EXPECT_EQ(std::count(capped.output.begin(), capped.output.end(), '\n'), 1 + 1000 + 1) << "header, 1000 rows, the note";
  EXPECT_NE(capped.output.find("4000 more rows not printed"), std::string::npos);
  const auto all = sweep("query " + study + " '" + many + "' --format csv --limit 0");
  EXPECT_EQ(std::count(all.output.begin(), all.output.end(), '\n'), 1 + 5000);
  // The views are in the file: a plain SQLite client sees them.
  EXPECT_EQ(scalar(d / "w" / "results.sqlite", "SELECT COUNT(DISTINCT point_id) FROM study_metrics"), 2);
  EXPECT_EQ(scalar(d / "w" / "results.sqlite", "SELECT COUNT(*) FROM study_points_v"), 2);
  fs::remove_all(d);
}

// ---- 3. a damaged point file ----

TEST(BadInputs, ADamagedResultFailsItsPointAndTheRestRuns) {
  for (const std::string damage : {"{ \"crater\": ", "{ \"crater\": { \"rim_radius_m\": NaN } }"}) {
    const fs::path d = scratchDir("bad_result");
    writeFile(d / "s.json", tinyStudy("dmg"));
    const std::string study = (d / "s.json").string() + " --workdir " + (d / "w").string();
    ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
    // The database lost, one point's result damaged: the next run must ingest the other, fail
    // this one with the reason, and run it again.
    fs::remove(d / "w" / "results.sqlite");
    std::string damaged_id;
    for (const auto& e : fs::directory_iterator(d / "w" / "points")) {
      damaged_id = e.path().filename().string();
      writeFile(e.path() / "result.json", damage);
      break;
    }
    const auto r = sweep("run " + study);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("points/" + damaged_id + "/result.json is not a valid result"), std::string::npos) << r.output;
    const fs::path db = d / "w" / "results.sqlite";
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM points WHERE status = 'done'"), 2);
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM attempts WHERE state = 'failed' AND reason LIKE '%not a valid result%'"), 1);
    EXPECT_TRUE(fs::exists(d / "w" / "points" / damaged_id / "result.json.damaged"));
    fs::remove_all(d);
  }
}

TEST(BadInputs, ACorruptDatabaseIsAnErrorNotACrash) {
  const fs::path d = scratchDir("bad_db");
  writeFile(d / "s.json", tinyStudy("cdb"));
  const std::string study = (d / "s.json").string() + " --workdir " + (d / "w").string();
  ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
  const fs::path db = d / "w" / "results.sqlite";
  {  // every page but the first (which holds the schema) overwritten with noise
    const auto size = fs::file_size(db);
    ASSERT_GT(size, 8192u);
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string noise(size - 4096, '\x5a');
    f.write(noise.data(), std::streamsize(noise.size()));
  }
  for (const std::string cmd : {"status", "results", "report"}) {
    const auto r = sweep(cmd + " " + study);
    EXPECT_NE(r.status, 0) << cmd;
    EXPECT_LT(r.status, 128) << cmd << " crashed: " << r.output;
    EXPECT_NE(r.output.find("results.sqlite"), std::string::npos) << cmd << ": " << r.output;
  }
  fs::remove_all(d);
}

// ---- 4. wrong results ----

TEST(BadInputs, ASandProjectileIsRefused) {
  expectOneLine(craterCli("run " + kScenes + "quick_quartz_rz.json --out /tmp/craterlab_sand_projectile "
                       "--set projectile.material=quartz"),
                2, "projectile.material = \"quartz\" is a granular material");
}

TEST(BadInputs, AnEnergyErrorAboveTheLimitFlagsTheResult) {
  crater::RunResult r;
  r.run.energy_error = 0.06;
  r.run.internal_energy_deficit = 0.0;
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("energy error 6%"), std::string::npos) << r.warnings()[0];
  r.run.energy_error = 0.004;
  EXPECT_TRUE(r.warnings().empty());
  r.run.internal_energy_deficit = 0.3;  // motion on energy no impact supplied
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("numerical instability"), std::string::npos);
}

TEST(BadInputs, ResumeRefusesAFolderOfAnotherScene) {
  const fs::path d = scratchDir("bad_resume");
  writeFile(d / "a.json", tinyScene().dump());
  json other = tinyScene();
  other["projectile"]["speed"] = 60.0;
  writeFile(d / "b.json", other.dump());
  const std::string out = " --out " + (d / "o").string() + " --quiet";
  ASSERT_EQ(craterCli("run " + (d / "a.json").string() + out).status, 0);
  const std::string before = readText(d / "o" / "result.json");
  expectOneLine(craterCli("run " + (d / "b.json").string() + out + " --resume"), 2, "another scene");
  EXPECT_EQ(readText(d / "o" / "result.json"), before);
  // A checkpoint of another scene: the same refusal.
  fs::remove(d / "o" / "result.json");
  json ck = tinyScene();
  ck["run"]["end_time"] = 1.0;
  ck["run"]["checkpoint_steps"] = 5;
  writeFile(d / "c.json", ck.dump());
  const pid_t pid = spawn({kCrater, "run", (d / "c.json").string(), "--out", (d / "o").string(), "--quiet"}, d / "c.log");
  for (int i = 0; i < 200 && !fs::exists(d / "o" / "checkpoint.bin"); ++i) sleepSeconds(0.02);
  kill(pid, SIGKILL);
  waitFor(pid);
  ASSERT_TRUE(fs::exists(d / "o" / "checkpoint.bin"));
  expectOneLine(craterCli("run " + (d / "b.json").string() + out + " --resume"), 2, "checkpoint.bin belongs to another scene");
  fs::remove_all(d);
}

TEST(BadInputs, AFreshRunLeavesNoOutputOfAnEarlierOne) {
  const fs::path d = scratchDir("bad_rerun");
  json s = tinyScene();
  s["run"]["snapshots"] = 2;
  writeFile(d / "snap.json", s.dump());
  writeFile(d / "plain.json", tinyScene().dump());
  const std::string out = " --out " + (d / "o").string() + " --quiet";
  ASSERT_EQ(craterCli("run " + (d / "snap.json").string() + out).status, 0);
  ASSERT_TRUE(fs::exists(d / "o" / "snapshot_00002.vtu"));
  writeFile(d / "o" / "notes.txt", "mine");
  ASSERT_EQ(craterCli("run " + (d / "plain.json").string() + out).status, 0);
  for (const auto& e : fs::directory_iterator(d / "o"))
    EXPECT_NE(e.path().extension(), ".vtu") << e.path() << " is left from the earlier run";
  EXPECT_TRUE(fs::exists(d / "o" / "notes.txt"));  // not an output: kept
  fs::remove_all(d);
}

TEST(BadInputs, NoProjectileReportsNoRim) {
  const fs::path d = scratchDir("bad_norim");
  writeFile(d / "s.json", tinyScene(false).dump());
  const auto r = craterCli("run " + (d / "s.json").string() + " --out " + (d / "o").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no crater rim found"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("R_rim ="), std::string::npos) << r.output;
  fs::remove_all(d);
}

// ---- 5. an engine that cannot run ----

TEST(BadInputs, AWrongEngineIsTheDriversErrorAndCountsNoAttempt) {
  const fs::path d = scratchDir("bad_engine");
  writeFile(d / "s.json", tinyStudy("eng"));
  const std::string study = (d / "s.json").string() + " --workdir " + (d / "w").string();
  expectOneLine(sweep("run " + study + " --engine " + (d / "no_such_crater").string()), 2, "cannot execute");
  expectOneLine(sweep("run " + study + " --engine /bin/true"), 2, "not the crater engine");
  EXPECT_FALSE(fs::exists(d / "w" / "results.sqlite"));
  // The right engine then runs every point at its first attempt.
  ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
  EXPECT_EQ(scalar(d / "w" / "results.sqlite", "SELECT COUNT(*) FROM attempts"), 2);
  fs::remove_all(d);
}

// ---- 6. messages that name what is wrong ----

TEST(BadInputs, MessagesNameTheFieldOrFile) {
  const fs::path d = scratchDir("bad_messages");
  auto runScene = [&](const std::string& text, const std::string& extra = "") {
    writeFile(d / "scene.json", text);
    return craterCli("run " + (d / "scene.json").string() + " --out " + (d / "o").string() + " --quiet " + extra);
  };
  const std::string good = tinyScene().dump();
  // An output folder that cannot be made (its parent is a file): not "another run uses it".
  writeFile(d / "file", "x");
  expectOneLine(craterCli("run " + kScenes + "quick_quartz_rz.json --out " + (d / "file" / "sub").string()), 2,
                "cannot create the output folder");
  expectOneLine(runScene(good, "--set 'materials={\"a\":{\"alias\":\"b\"},\"b\":{\"alias\":\"a\"}}' --set target.material=a"),
                2, "the aliases loop (a -> b -> a)");
  expectOneLine(runScene(good, "--set 'materials={\"a\":{\"alias\":\"nope\"}}' --set target.material=a"), 2,
                "materials.a is an alias of \"nope\", which is not a known material");
  std::string big = good;
  big.replace(big.find("50.0"), 4, "1e400");
  expectOneLine(runScene(big), 2, "projectile.speed: the number 1e400 is beyond the range");
  std::string null_speed = good;
  null_speed.replace(null_speed.find("50.0"), 4, "null");
  expectOneLine(runScene(null_speed), 2, "projectile.speed: null is not a value here");
  std::string dup = good;
  dup.replace(dup.find("\"speed\":50.0"), 12, "\"speed\":50.0,\"speed\":60.0");
  expectOneLine(runScene(dup), 2, "projectile.speed: duplicate key");
  // An empty results database (a zero-byte file): not "no such table".
  writeFile(d / "s.json", tinyStudy("empty"));
  fs::create_directories(d / "w");
  writeFile(d / "w" / "results.sqlite", "");
  expectOneLine(sweep("status " + (d / "s.json").string() + " --workdir " + (d / "w").string()), 4,
                "not a craterlab results database");
  // "grid": {} sweeps nothing: refused like an empty axis.
  writeFile(d / "g.json", json({{"name", "g"}, {"base", tinyScene()}, {"grid", json::object()}}).dump());
  expectOneLine(sweep("run " + (d / "g.json").string() + " --workdir " + (d / "gw").string()), 2, "grid: empty");
  fs::remove_all(d);
}

// ---- 7 and 8. series packed; attempts recorded on re-ingest ----

TEST(BadInputs, SeriesArePackedAndReIngestRecordsTheAttempts) {
  const fs::path d = scratchDir("bad_ingest");
  writeFile(d / "s.json", tinyStudy("ing"));
  const std::string study = (d / "s.json").string() + " --workdir " + (d / "w").string();
  ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
  const fs::path db = d / "w" / "results.sqlite";
  const int64_t series = scalar(db, "SELECT COUNT(*) FROM series_packed");
  EXPECT_GT(series, 10);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM series"), 0);  // no row per sample
  EXPECT_EQ(scalar(db, "SELECT COUNT(DISTINCT point_id || name) FROM series_packed"), series);
  // The database lost: the results are re-ingested, with an attempt each that keeps the
  // engine, host and wall time of the run.
  fs::remove(db);
  ASSERT_EQ(sweep("run " + study + " --quiet").status, 0);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM attempts WHERE state = 'done' AND host != '' AND engine_commit != '' "
                       "AND wall_s > 0"), 2);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM series_packed"), series);
  fs::remove_all(d);
}
