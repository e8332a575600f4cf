#include "driver.hpp"

#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "util/config_reader.hpp"
#include "ingest.hpp"
#include "local_backend.hpp"
#include "slurm_backend.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;

std::string findEngine(const std::string& given) {
  if (!given.empty()) return fs::absolute(given).string();
  if (const char* env = std::getenv("CRATER_BIN")) return fs::absolute(env).string();
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    const fs::path dir = fs::path(self).parent_path();
    for (const fs::path& p : {dir / "crater", dir / ".." / "engine" / "crater"})
      if (fs::exists(p)) return fs::canonical(p).string();
  }
  throw std::runtime_error("cannot find the crater engine beside sweep; set CRATER_BIN or --engine");
}

std::string hostName() {
  char b[256] = {0};
  gethostname(b, sizeof b - 1);
  return b;
}

bool shouldRun(const db::PointState& p, int max_attempts) {
  return p.status == "pending" || (p.status == "failed" && p.failures < max_attempts);
}

int runStudy(const std::string& study_file, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything that can be wrong with the study is found here, before any file is written.
  const StudySpec spec = loadStudy(study_file, o.overrides);
  const std::vector<StudyPoint> points = expandStudy(spec);
  if (o.backend != "local" && o.backend != "slurm")
    throw SceneError("--backend " + o.backend + ": expected local or slurm");
  const std::string engine = findEngine(o.engine);
  const double expand_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Workdir wd(o.workdir, study_file, spec.name);
  if (!wd.lockDriver()) {
    std::fprintf(stderr, "sweep: error: another sweep run is driving %s\n", wd.root().c_str());
    return 3;
  }
  db::Database db(wd.database());
  db::StudyStore store(db);
  std::vector<db::PointRecord> records;
  for (const auto& p : points) records.push_back({p.id, p.scene.dump(), p.coords.dump()});
  const int64_t study = store.syncStudy(spec.name, spec.variant(), fs::absolute(study_file).string(),
                                        spec.source.dump(), records);
  for (const auto& p : points) {
    const std::string dir = wd.pointDir(p.id);
    fs::create_directories(dir);
    if (!fs::exists(dir + "/scene.json")) writeFileAtomic(dir + "/scene.json", p.scene.dump(2) + "\n");
  }
  if (o.retry_failed) {
    const int n = store.resetFailures(study);
    if (n > 0 && o.progress) std::fprintf(stderr, "sweep: %d failed points will run again (--retry-failed)\n", n);
  }

  // ---- recovery: what an earlier driver left behind ----
  // Local attempts still open belong to a dead driver (we hold the driver lock, and engines die
  // with their driver); their engines resume from the last checkpoint.
  for (const auto& a : store.openAttempts(study)) {
    if (a.backend != "local") continue;
    if (hasResult(wd.pointDir(a.point_id))) ingestPoint(store, a.point_id, wd.pointDir(a.point_id), long(a.id));
    else store.interruptAttempt(a.id, a.point_id, "driver stopped before the engine finished; resumes from its checkpoint");
  }
  // A result written after the last ingest (the driver killed in between) is ingested, not re-run.
  for (const auto& p : store.points(study))
    if (p.status != "done" && p.status != "queued" && hasResult(wd.pointDir(p.id))) ingestPoint(store, p.id, wd.pointDir(p.id), 0);

  DriverContext ctx{spec, wd, store, study, engine, hostName(), o};
  int rc = 0;
  double busy = 0.0;
  int ran = 0;
  if (o.backend == "local") {
    std::vector<db::PointState> todo;
    for (const auto& p : store.points(study))
      if (shouldRun(p, spec.max_attempts)) todo.push_back(p);
    LocalStats st;
    rc = runLocal(ctx, todo, st);
    busy = st.driver_busy_s;
    ran = st.done + st.failed + st.interrupted;
  } else {
    SlurmStats st;
    rc = runSlurm(ctx, st);
    busy = st.driver_busy_s;
    ran = st.done + st.failed;
  }

  int done = 0, failed = 0, other = 0;
  std::string unphysical;  // done points whose motion drew on energy no impact supplied
  int n_unphysical = 0;
  for (const auto& p : store.points(study)) {
    if (p.status == "done") ++done;
    else if (p.status == "failed") ++failed;
    else ++other;
    if (p.status == "done" &&
        store.metric(p.id, "run.internal_energy_deficit", 0.0) > store.metric(p.id, "run.energy_error", 0.0)) {
      unphysical += (n_unphysical++ ? " " : "") + p.id;
    }
  }
  // Not only on a terminal: a log must say it too (crater run's warning, Simulation::energyDeficit).
  if (n_unphysical > 0)
    std::fprintf(stderr,
                 "sweep %s: warning: %d done point%s drew on energy the impact never supplied "
                 "(run.internal_energy_deficit above run.energy_error; sweep results, column energy_deficit): %s; "
                 "%s from a numerical instability\n",
                 spec.name.c_str(), n_unphysical, n_unphysical == 1 ? "" : "s", unphysical.c_str(),
                 n_unphysical == 1 ? "its crater comes" : "their craters come");
  if (o.progress) {
    std::fprintf(stderr, "sweep %s: %d of %zu points done, %d failed, %d not finished (%s)\n", spec.name.c_str(), done,
                 points.size(), failed, other, wd.root().c_str());
    if (ran > 0)
      std::fprintf(stderr, "sweep %s: driver overhead %.1f ms per point (expand %.1f ms for %zu points, schedule and ingest %.1f ms per point)\n",
                   spec.name.c_str(), 1e3 * (expand_s / double(points.size()) + busy / ran), 1e3 * expand_s,
                   points.size(), 1e3 * busy / ran);
  }
  if (rc != 0) return rc;
  if (failed > 0) return 1;
  return 0;
}

}  // namespace crater::sweep
