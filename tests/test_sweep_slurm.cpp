// Behaviour, against a real single-node SLURM (scripts/local_slurm.sh; skipped when SLURM's
// daemons are not installed or we are not root): a study goes through --backend slurm as job
// arrays split at MaxArraySize; the driver is killed with SIGKILL while tasks are queued; the
// re-run adopts the queued tasks instead of resubmitting, and no point runs twice.
#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

using namespace crater;
using namespace crater::testutil;

namespace {

class LocalSlurm : public ::testing::Test {
 protected:
  fs::path base;
  void SetUp() override {
    if (geteuid() != 0 || runCommand("command -v slurmctld && command -v slurmd && command -v sbatch").status != 0)
      GTEST_SKIP() << "SLURM daemons not installed or not root (CI installs them: scripts/setup.sh --with-slurm)";
    base = scratchDir("slurm");
    // MaxArraySize 4: a six-point study needs two arrays.
    const auto r = runCommand(std::string(CRATERLAB_SOURCE_DIR) + "/scripts/local_slurm.sh start " + base.string() + " 4");
    ASSERT_EQ(r.status, 0) << r.output;
    setenv("SLURM_CONF", (base / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    if (base.empty()) return;
    runCommand("scancel --user=$(id -un) 2>/dev/null; true");  // a private cluster: nothing left behind
    runCommand(std::string(CRATERLAB_SOURCE_DIR) + "/scripts/local_slurm.sh stop " + base.string());
    sleepSeconds(0.5);
    fs::remove_all(base);
  }
};

int64_t count(const fs::path& db_file, const std::string& sql) {
  db::Database db(db_file.string(), db::Database::Mode::ReadOnly);
  return db.scalarInt(sql).value_or(-1);
}

}  // namespace

TEST_F(LocalSlurm, KilledDriverAdoptsQueuedTasksAndNothingRunsTwice) {
  const fs::path d = base / "study";
  fs::create_directories(d);
  std::string text = smallStudy("slurmy", 0.002);
  text.replace(text.find("[50, 100]"), 9, "[50, 100, 200]");  // six points
  writeFile(d / "s.json", text);
  const fs::path work = d / "work", db_file = work / "results.sqlite";
  const std::vector<std::string> run = {SWEEP_BIN, "run", (d / "s.json").string(), "--workdir", work.string(),
                                        "--backend", "slurm", "--max-parallel", "1", "--poll", "0.3", "--quiet"};

  const pid_t p = spawn(run, d / "driver.log");
  // Wait until both arrays are submitted and some of their tasks are still pending.
  int pending = 0;
  for (int k = 0; k < 300; ++k) {
    sleepSeconds(0.1);
    if (!fs::exists(db_file)) continue;
    const auto q = runCommand("squeue -h -r -o %t");  // a private cluster: only this study's tasks
    pending = int(std::count(q.output.begin(), q.output.end(), 'P'));
    if (count(db_file, "SELECT COUNT(*) FROM slurm_jobs WHERE job_id IS NOT NULL") == 2 && pending >= 2) break;
  }
  ASSERT_GE(pending, 2) << "tasks were not queued long enough to kill the driver";
  kill(p, SIGKILL);
  waitFor(p);
  EXPECT_EQ(integrity(db_file), "ok");
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM attempts"), 6);
  const auto queued = runCommand("squeue -h -r -o %i");
  EXPECT_FALSE(queued.output.empty()) << "the array tasks should outlive the driver";

  // The re-run submits nothing new: it tracks the queued tasks until they end, then ingests.
  const auto again = runCommand(std::string(SWEEP_BIN) + " run " + (d / "s.json").string() + " --workdir " +
                                work.string() + " --backend slurm --poll 0.3");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(again.output.find("submitted"), std::string::npos) << again.output;
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM points WHERE status = 'done'"), 6);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM slurm_jobs"), 2) << "split at MaxArraySize = 4: 4 + 2";
  EXPECT_EQ(count(db_file, "SELECT MAX(tasks) FROM slurm_jobs"), 4);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM attempts"), 6);
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM attempts WHERE state = 'done'"), 6);
  // Each point's engine ran exactly once: one line per array task that started it.
  int points = 0;
  for (const auto& e : fs::directory_iterator(work / "points")) {
    const std::string log = readText(e.path() / "slurm_tasks.log");
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << e.path() << ":\n" << log;
    ++points;
  }
  EXPECT_EQ(points, 6);

  // A third run finds everything done and submits nothing.
  const auto third = runCommand(std::string(SWEEP_BIN) + " run " + (d / "s.json").string() + " --workdir " +
                                work.string() + " --backend slurm --poll 0.3");
  EXPECT_EQ(third.status, 0) << third.output;
  EXPECT_EQ(count(db_file, "SELECT COUNT(*) FROM slurm_jobs"), 2);
  EXPECT_EQ(integrity(db_file), "ok");
}
