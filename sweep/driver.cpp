#include "driver.hpp"

#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "io/run_result.hpp"
#include "util/config_reader.hpp"
#include "util/json_path.hpp"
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

void checkEngine(const std::string& engine) {
  // A wrong path must be the driver's error, before any attempt is recorded: every point
  // would otherwise fail its attempts and stay failed with the right engine too.
  std::error_code ec;
  if (!fs::is_regular_file(engine, ec) || ::access(engine.c_str(), X_OK) != 0)
    throw SceneError("--engine " + engine + ": cannot execute (no such executable file)");
  const std::string cmd = "'" + engine + "' --help 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  if (p) {
    char buf[512];
    while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    ::pclose(p);
  }
  if (out.find("crater:") == std::string::npos)
    throw SceneError("--engine " + engine + ": not the crater engine (its --help does not say \"crater:\")");
}

std::string hostName() {
  char b[256] = {0};
  gethostname(b, sizeof b - 1);
  return b;
}

bool shouldRun(const db::PointState& p, int max_attempts) {
  return p.status == db::PointStatus::Pending || (p.status == db::PointStatus::Failed && p.failures < max_attempts);
}

namespace {

/// Record the study and its expansion, and give every point its folder and scene.json.
int64_t recordStudy(const StudySpec& spec, const std::vector<StudyPoint>& points, const std::string& study_file,
                    const Workdir& wd, db::StudyStore& store) {
  std::vector<db::PointRecord> records;
  for (const auto& p : points) {
    db::PointRecord r{p.id, p.scene.dump(), p.coords.dump(), {}};
    for (const auto& col : db::indexedColumns()) r.columns.push_back(valueAt(p.scene, col.scene_path));
    records.push_back(std::move(r));
  }
  const int64_t study = store.syncStudy(spec.name, spec.variant(), fs::absolute(study_file).string(),
                                        spec.source.dump(), records);
  for (const auto& p : points) {
    const std::string dir = wd.pointDir(p.id);
    fs::create_directories(dir);
    if (!fs::exists(dir + "/scene.json")) writeFileAtomic(dir + "/scene.json", p.scene.dump(2) + "\n");
  }
  return study;
}

/// What an earlier driver left behind. Local attempts still open belong to a dead driver (we
/// hold the driver lock, and engines die with their driver); their engines resume from the
/// last checkpoint. A result written after the last ingest (the driver killed in between) is
/// ingested, not re-run.
void recover(int64_t study, const Workdir& wd, db::StudyStore& store) {
  for (const auto& a : store.openAttempts(study)) {
    if (a.backend != "local") continue;
    if (hasResult(wd.pointDir(a.point_id))) ingestPoint(store, a.point_id, wd.pointDir(a.point_id), long(a.id));
    else store.interruptAttempt(a.id, a.point_id, "driver stopped before the engine finished; resumes from its checkpoint");
  }
  for (const auto& p : store.points(study))
    if (p.status != db::PointStatus::Done && p.status != db::PointStatus::Queued && hasResult(wd.pointDir(p.id)))
      ingestPoint(store, p.id, wd.pointDir(p.id), 0);
}

/// Hand the points that should run to the backend; `busy` and `ran`: the driver's own time and
/// the points it handled, for the overhead line.
int dispatch(const DriverContext& ctx, double& busy, int& ran) {
  if (ctx.opt.backend == "local") {
    std::vector<db::PointState> todo;
    for (const auto& p : ctx.store.points(ctx.study))
      if (shouldRun(p, ctx.spec.max_attempts)) todo.push_back(p);
    LocalStats st;
    const int rc = runLocal(ctx, todo, st);
    busy = st.driver_busy_s;
    ran = st.done + st.failed + st.interrupted;
    return rc;
  }
  SlurmStats st;
  const int rc = runSlurm(ctx, st);
  busy = st.driver_busy_s;
  ran = st.done + st.failed;
  return rc;
}

/// The done points of one kind of untrustworthy result, for the summary.
struct Suspects {
  int n = 0;
  std::string ids;
  void add(const std::string& id) { ids += (n++ ? " " : "") + id; }
};

/// Count the points; name the done ones whose result is not to be trusted (RunResult::warnings:
/// motion that drew on energy no impact supplied, or an energy budget that does not close), not
/// only on a terminal: a log must say it too. Returns the number of failed points.
int summarize(const DriverContext& ctx, size_t total, bool progress) {
  int done = 0, failed = 0, other = 0;
  Suspects unstable, unbalanced;
  for (const auto& p : ctx.store.points(ctx.study)) {
    if (p.status == db::PointStatus::Done) ++done;
    else if (p.status == db::PointStatus::Failed) ++failed;
    else ++other;
    if (p.status != db::PointStatus::Done) continue;
    const std::string text = ctx.store.resultJson(p.id);
    if (text.empty()) continue;
    const RunResult r = RunResult::fromJson(nlohmann::json::parse(text));
    if (r.drewOnMissingEnergy()) unstable.add(p.id);
    else if (!r.warnings().empty()) unbalanced.add(p.id);
  }
  const char* name = ctx.spec.name.c_str();
  if (unstable.n > 0)
    std::fprintf(stderr,
                 "sweep %s: warning: %d done point%s drew on energy the impact never supplied "
                 "(run.internal_energy_deficit above run.energy_error; sweep results, column energy_deficit): %s; "
                 "%s from a numerical instability\n",
                 name, unstable.n, unstable.n == 1 ? "" : "s", unstable.ids.c_str(),
                 unstable.n == 1 ? "its crater comes" : "their craters come");
  if (unbalanced.n > 0)
    std::fprintf(stderr,
                 "sweep %s: warning: %d done point%s an energy error above %.3g%% of the impact energy (sweep "
                 "results, column quality): %s; not to be trusted\n",
                 name, unbalanced.n, unbalanced.n == 1 ? " has" : "s have", 100 * RunResult::kEnergyErrorLimit,
                 unbalanced.ids.c_str());
  if (progress)
    std::fprintf(stderr, "sweep %s: %d of %zu points done (%d of them suspect), %d failed, %d not finished (%s)\n",
                 name, done, total, unstable.n + unbalanced.n, failed, other, ctx.wd.root().c_str());
  return failed;
}

}  // namespace

int runStudy(const std::string& study_file, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything that can be wrong with the study is found here, before any file is written.
  const StudySpec spec = loadStudy(study_file, o.overrides);
  const std::vector<StudyPoint> points = expandStudy(spec);
  if (o.backend != "local" && o.backend != "slurm")
    throw SceneError("--backend " + o.backend + ": expected local or slurm");
  const std::string engine = findEngine(o.engine);
  checkEngine(engine);
  const double expand_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Workdir wd(o.workdir, study_file, spec.name);
  if (!wd.lockDriver()) {
    std::fprintf(stderr, "sweep: error: another sweep run is driving %s\n", wd.root().c_str());
    return 3;
  }
  db::Database db(wd.database());
  db::StudyStore store(db);
  const int64_t study = recordStudy(spec, points, study_file, wd, store);
  if (o.retry_failed) {
    const int n = store.resetFailures(study);
    if (n > 0 && o.progress) std::fprintf(stderr, "sweep: %d failed points will run again (--retry-failed)\n", n);
  }
  recover(study, wd, store);
  const DriverContext ctx{spec, wd, store, study, engine, hostName(), o};
  double busy = 0.0;
  int ran = 0;
  const int rc = dispatch(ctx, busy, ran);
  const int failed = summarize(ctx, points.size(), o.progress);
  if (o.progress && ran > 0)
    std::fprintf(stderr,
                 "sweep %s: driver overhead %.1f ms per point (expand %.1f ms for %zu points, schedule and ingest %.1f "
                 "ms per point)\n",
                 spec.name.c_str(), 1e3 * (expand_s / double(points.size()) + busy / ran), 1e3 * expand_s,
                 points.size(), 1e3 * busy / ran);
  if (rc != 0) return rc;
  return failed > 0 ? 1 : 0;
}

}  // namespace crater::sweep
