// Behaviour: a study survives SIGKILL of its driver at any moment, and of an engine mid-run.
// After re-running, every point is present exactly once, with metrics identical to an
// uninterrupted run of the same study. Two parallel jobs and concurrent readers never meet a
// locked database, and the database passes PRAGMA integrity_check.
#include <gtest/gtest.h>

#include <cstring>

#include "sweep_test_support.hpp"

using namespace crater;
using namespace crater::testutil;

namespace {

std::vector<std::string> sweepRun(const fs::path& study, const fs::path& work) {
  return {SWEEP_BIN, "run", study.string(), "--workdir", work.string(), "--jobs", "2", "--quiet"};
}

int64_t count(const fs::path& db_file, const std::string& sql) {
  db::Database db(db_file.string(), db::Database::Mode::ReadOnly);
  return db.scalarInt(sql).value_or(-1);
}

void expectSameMetrics(const fs::path& a, const fs::path& b) {
  const auto ma = physicsMetrics(a), mb = physicsMetrics(b);
  ASSERT_EQ(ma.size(), mb.size());
  for (const auto& [id, m] : ma) {
    ASSERT_TRUE(mb.count(id)) << id;
    const auto& n = mb.at(id);
    ASSERT_EQ(m.size(), n.size()) << id;
    for (const auto& [name, v] : m) {
      ASSERT_TRUE(n.count(name)) << id << " " << name;
      const double w = n.at(name);
      EXPECT_TRUE(std::memcmp(&v, &w, sizeof v) == 0) << id << " " << name << ": " << v << " vs " << w;
    }
  }
}

/// Every series of every point (packed: one row per point and series), in a fixed order.
std::vector<std::string> allSeries(const fs::path& db_file) {
  crater::db::Database db(db_file.string(), crater::db::Database::Mode::ReadOnly);
  auto q = db.prepare("SELECT point_id, name, n, hex(x), hex(value) FROM series_packed ORDER BY point_id, name");
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.text(0) + " " + q.text(1) + " " + q.text(2) + " " + q.text(3) + " " + q.text(4));
  return out;
}

}  // namespace

TEST(SweepResume, KilledDriverAndEngineLoseAndDuplicateNothing) {
  const fs::path d = scratchDir("sweep_resume");
  writeFile(d / "small.json", smallStudy("small"));

  // ---- uninterrupted reference, with readers hammering the database meanwhile ----
  const pid_t ref = spawn(sweepRun(d / "small.json", d / "ref"), d / "ref.log");
  int readers_failed = 0, reads = 0;
  for (;;) {
    int st = 0;
    if (waitpid(ref, &st, WNOHANG) == ref) {
      ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << readText(d / "ref.log");
      break;
    }
    if (fs::exists(d / "ref" / "results.sqlite")) {
      for (const char* view : {"status", "results"}) {
        const auto r = runCommand(std::string(SWEEP_BIN) + " " + view + " " + (d / "small.json").string() +
                                  " --workdir " + (d / "ref").string());
        ++reads;
        if (r.status != 0 && r.output.find("has not been run") == std::string::npos) {
          ++readers_failed;
          ADD_FAILURE() << view << ": " << r.output;
        }
        // While a driver runs, its pending points are its own to start, not the next run's.
        if (r.output.find("(driver running)") != std::string::npos) {
          EXPECT_EQ(r.output.find("next sweep run"), std::string::npos) << r.output;
        }
      }
    }
    sleepSeconds(0.05);
  }
  EXPECT_EQ(readers_failed, 0);
  EXPECT_GT(reads, 10);
  const fs::path ref_db = d / "ref" / "results.sqlite";
  EXPECT_EQ(count(ref_db, "SELECT COUNT(*) FROM points WHERE status = 'done'"), 4);
  EXPECT_EQ(integrity(ref_db), "ok");

  // ---- the same study: first an engine killed mid-run while its driver lives on ----
  const fs::path work = d / "killed";
  {
    const pid_t p = spawn(sweepRun(d / "small.json", work), d / "killed.log");
    pid_t engine = -1;
    fs::path engine_dir;
    for (int k = 0; k < 400 && engine < 0; ++k) {
      sleepSeconds(0.02);
      const auto ch = childrenOf(p);
      if (ch.empty()) continue;
      // The engine's output folder, from its command line (... --out DIR ...).
      std::ifstream cl("/proc/" + std::to_string(ch.front()) + "/cmdline", std::ios::binary);
      std::vector<std::string> args;
      for (std::string a; std::getline(cl, a, '\0');) args.push_back(a);
      for (size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == "--out") engine_dir = args[i + 1];
      if (!engine_dir.empty()) engine = ch.front();
    }
    ASSERT_GT(engine, 0) << "no engine started";
    // Past its first checkpoint (written right after the settling), well before its end.
    for (int k = 0; k < 1000 && !fs::exists(engine_dir / "checkpoint.bin"); ++k) sleepSeconds(0.01);
    ASSERT_TRUE(fs::exists(engine_dir / "checkpoint.bin"));
    ASSERT_FALSE(fs::exists(engine_dir / "result.json"));
    kill(engine, SIGKILL);
    EXPECT_EQ(waitFor(p), 1) << "a killed engine is a failed point for this run";
  }
  // ---- then the driver killed with SIGKILL at several moments ----
  int kills = 0;
  for (double at : {0.05, 0.4, 1.3, 2.2}) {
    const pid_t p = spawn(sweepRun(d / "small.json", work), d / "killed.log");
    sleepSeconds(at);
    kill(p, SIGKILL);
    waitFor(p);
    ++kills;
    if (fs::exists(work / "results.sqlite")) {
      EXPECT_EQ(integrity(work / "results.sqlite"), "ok") << "after kill " << kills;
    }
  }
  const fs::path db_file = work / "results.sqlite";
  EXPECT_GE(count(db_file, "SELECT COUNT(*) FROM attempts WHERE state = 'failed'"), 1);
  EXPECT_GE(count(db_file, "SELECT COUNT(*) FROM attempts WHERE state = 'interrupted'"), 1);

  // ---- re-run to completion ----
  const auto fin = runCommand(std::string(SWEEP_BIN) + " run " + (d / "small.json").string() + " --workdir " +
                              work.string() + " --jobs 2 --quiet");
  ASSERT_EQ(fin.status, 0) << fin.output << readText(d / "killed.log");
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM points"), 4);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM points WHERE status = 'done'"), 4);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM results"), 4);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM study_points"), 4);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM (SELECT point_id FROM attempts WHERE state = 'done' GROUP BY point_id HAVING COUNT(*) > 1)"), 0)
      << "a point was finished twice";
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM metrics"), count(ref_db, "SELECT COUNT(*) FROM metrics"));
  EXPECT_GT(count(ref_db, "SELECT COUNT(*) FROM series_packed"), 0);
  EXPECT_TRUE(allSeries(db_file) == allSeries(ref_db)) << "a series differs from the uninterrupted run's";
  EXPECT_GE(count(db_file, "SELECT COUNT(*) FROM metrics WHERE name = 'run.resumed' AND value = 1"), 1)
      << "no engine resumed from a checkpoint";
  expectSameMetrics(ref_db, db_file);
  EXPECT_EQ(integrity(db_file), "ok");

  // ---- running a finished study again runs nothing ----
  const auto again = runCommand(std::string(SWEEP_BIN) + " run " + (d / "small.json").string() + " --workdir " +
                                work.string());
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.output.find("4 of 4 points done"), std::string::npos) << again.output;
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM attempts WHERE state = 'done'"), 4);

  // ---- reports and figures from the finished database ----
  const std::string base = std::string(SWEEP_BIN) + " report " + (d / "small.json").string() + " --workdir " + work.string();
  const auto runs = runCommand(base + " --table runs --format csv");
  ASSERT_EQ(runs.status, 0) << runs.output;
  EXPECT_EQ(std::count(runs.output.begin(), runs.output.end(), '\n'), 5) << runs.output;  // header + 4 runs
  const auto scaling = runCommand(base + " --table scaling --format csv");
  ASSERT_EQ(scaling.status, 0) << scaling.output;
  // One row per material; b (column 6) equals mu / (3 (2 + mu)) (column 7), docs/model.md 7.
  std::istringstream rows(scaling.output);
  std::string line;
  std::getline(rows, line);
  int materials = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) c.push_back(f);
    ASSERT_GE(c.size(), 7u) << line;
    EXPECT_EQ(c[5].substr(0, c[5].find(' ')), c[6]) << line;
    ++materials;
  }
  EXPECT_EQ(materials, 2);
  EXPECT_EQ(runCommand(base + " --table porosity-poisson --format tex").status, 0);
  if (fs::exists("/usr/bin/python3") && runCommand("/usr/bin/python3 -c 'import matplotlib'").status == 0) {
    const auto plot = runCommand(std::string(SWEEP_BIN) + " plot " + (d / "small.json").string() + " --workdir " +
                                 work.string() + " --figure scaling --out " + (d / "scaling.png").string());
    EXPECT_EQ(plot.status, 0) << plot.output;
    EXPECT_GT(fs::file_size(d / "scaling.png"), 1000u);
  }
  fs::remove_all(d);
}
