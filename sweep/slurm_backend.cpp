#include "slurm_backend.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "io/atomic_file.hpp"
#include "ingest.hpp"
#include "version.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;

namespace {

/// Run a command (argv, no shell), capturing stdout; returns the exit status.
int capture(const std::vector<std::string>& argv, std::string& out) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipefd[1], 1);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  close(pipefd[1]);
  out.clear();
  char buf[4096];
  ssize_t n;
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) out.append(buf, size_t(n));
  close(pipefd[0]);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

int maxArraySize() {
  std::string out;
  if (capture({"scontrol", "show", "config"}, out) != 0) return 1001;  // SLURM's default
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MaxArraySize", 0) == 0) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) return std::max(1, std::atoi(line.c_str() + eq + 1));
    }
  }
  return 1001;
}

const char* kTaskScript = R"SH(#!/bin/sh
# One array task of a craterlab study: run the engine for the point on line
# SLURM_ARRAY_TASK_ID + 1 of the list file. Tasks write files only; the driver ingests them.
list="$1"
tag=$(basename "$list" .list)
dir=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$list")
[ -n "$dir" ] || { echo "no line $SLURM_ARRAY_TASK_ID in $list" >&2; exit 2; }
echo "$tag $SLURM_ARRAY_TASK_ID job ${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID on $(hostname) at $(date -u +%FT%TZ)" >> "$dir/slurm_tasks.log"
"$CRATER_BIN" run "$dir/scene.json" --out "$dir" --resume --quiet --threads "${SLURM_CPUS_PER_TASK:-1}" >> "$dir/engine.log" 2>&1
rc=$?
echo "$rc" > "$dir/slurm_exit.$tag.tmp" && mv "$dir/slurm_exit.$tag.tmp" "$dir/slurm_exit.$tag"
exit $rc
)SH";

}  // namespace

std::string slurmJobName(const DriverContext& c) {
  return "craterlab-" + c.spec.name + "-" + hashText(c.wd.root() + "\n" + c.spec.variant()).substr(0, 8);
}

std::vector<std::pair<std::pair<std::string, int>, std::string>> squeueTasks(const std::string& job_name) {
  std::string out;
  // -r: one line per array task, including pending ones; %k: the comment, i.e. our tag.
  const int rc = capture({"squeue", "-h", "-r", "--name=" + job_name, "-o", "%i|%t|%k"}, out);
  if (rc != 0) throw std::runtime_error("squeue failed (exit " + std::to_string(rc) + "); is SLURM reachable?");
  std::vector<std::pair<std::pair<std::string, int>, std::string>> tasks;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const auto a = line.find('|'), b = line.find('|', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string id = line.substr(0, a), state = line.substr(a + 1, b - a - 1), tag = line.substr(b + 1);
    const auto us = id.find('_');
    if (us == std::string::npos || id[us + 1] == '[') continue;  // not an array task line
    tasks.push_back({{tag, std::atoi(id.c_str() + us + 1)}, state});
  }
  return tasks;
}

namespace {

/// One `sweep run --backend slurm`: what is alive, what ended, what to submit, the polling.
class SlurmRunner {
 public:
  SlurmRunner(const DriverContext& c, SlurmStats& stats)
      : c_(c), stats_(stats), name_(slurmJobName(c)), script_(c.wd.slurmDir() + "/task.sh"),
        show_(c.opt.progress && isatty(2)) {}

  int run() {
    fs::create_directories(c_.wd.slurmDir());
    writeFileAtomic(script_, kTaskScript);
    fs::permissions(script_, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
    busy0_ = std::chrono::steady_clock::now();
    refresh();
    finalizeEnded();
    const std::vector<std::string> ids = pointsToSubmit();
    const int chunk = maxArraySize();
    for (size_t start = 0; start < ids.size(); start += size_t(chunk))
      submit(std::vector<std::string>(ids.begin() + long(start),
                                      ids.begin() + long(std::min(ids.size(), start + size_t(chunk)))),
             start / size_t(chunk));
    stats_.still_queued = poll();
    return 0;
  }

 private:
  const DriverContext& c_;
  SlurmStats& stats_;
  const std::string name_, script_;
  const bool show_;
  std::map<std::pair<std::string, int>, std::string> alive_;  ///< (tag, task) -> squeue state
  std::chrono::steady_clock::time_point busy0_;

  void refresh() {
    alive_.clear();
    for (auto& [k, st] : squeueTasks(name_)) alive_[k] = st;
  }

  /// Finalize open attempts whose task has left the queue: ingest, fail, or (never submitted)
  /// put back to pending. Returns how many are still alive.
  int finalizeEnded() {
    int live = 0;
    for (const auto& a : c_.store.openAttempts(c_.study)) {
      if (a.backend != "slurm") continue;
      if (alive_.count({a.slurm_tag, a.slurm_task})) {
        ++live;
        continue;
      }
      const std::string dir = c_.wd.pointDir(a.point_id);
      const std::string exit_file = dir + "/slurm_exit." + a.slurm_tag;
      if (hasResult(dir)) {
        ++(ingestPoint(c_.store, a.point_id, dir, long(a.id)) ? stats_.done : stats_.failed);
      } else if (fs::exists(exit_file)) {
        const int code = std::atoi(readFile(exit_file).c_str());
        c_.store.failAttempt(a.id, a.point_id, code, "array task exit " + std::to_string(code),
                             fileTail(dir + "/engine.log", 4000), 0.0);
        ++stats_.failed;
      } else if (a.slurm_job_id.empty()) {
        c_.store.interruptAttempt(a.id, a.point_id, "driver stopped before sbatch answered; resubmitted");
      } else {
        c_.store.failAttempt(a.id, a.point_id, -1,
                             "array task " + a.slurm_job_id + "_" + std::to_string(a.slurm_task) +
                                 " left the queue without a result (cancelled, time limit or node failure)",
                             fileTail(dir + "/engine.log", 4000), 0.0);
        ++stats_.failed;
      }
    }
    return live;
  }

  /// The points that should run and have no live task (points that became pending in
  /// finalizeEnded() as well).
  std::vector<std::string> pointsToSubmit() {
    std::set<std::string> busy;
    for (const auto& a : c_.store.openAttempts(c_.study)) busy.insert(a.point_id);
    std::vector<std::string> ids;
    for (const auto& p : c_.store.points(c_.study))
      if (!busy.count(p.id) && shouldRun(p, c_.spec.max_attempts)) ids.push_back(p.id);
    return ids;
  }

  /// One array job, recorded (with its queued attempts) before sbatch runs.
  void submit(const std::vector<std::string>& part, size_t index) {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const std::string tag = name_ + "-" + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now).count()) +
                            "-" + std::to_string(index);
    const std::string list = c_.wd.slurmDir() + "/" + tag + ".list";
    std::string text;
    for (const auto& id : part) text += c_.wd.pointDir(id) + "\n";
    writeFileAtomic(list, text);
    db::AttemptInfo base;
    base.host = c_.host;
    base.engine_version = kVersion;
    base.engine_commit = kCommit;
    c_.store.recordSlurmSubmission(c_.study, tag, name_, list, part, base);
    std::string array = "0-" + std::to_string(part.size() - 1);
    if (c_.opt.max_parallel > 0) array += "%" + std::to_string(c_.opt.max_parallel);
    std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=" + name_, "--array=" + array,
                                     "--comment=" + tag, "--cpus-per-task=" + std::to_string(c_.opt.cpus_per_task),
                                     "--output=" + c_.wd.slurmDir() + "/" + tag + "_%a.out",
                                     "--export=ALL,CRATER_BIN=" + c_.engine};
    if (!c_.opt.partition.empty()) argv.push_back("--partition=" + c_.opt.partition);
    argv.push_back(script_);
    argv.push_back(list);
    std::string out;
    const int rc = capture(argv, out);
    if (rc != 0) {
      for (const auto& a : c_.store.openAttempts(c_.study))
        if (a.slurm_tag == tag) c_.store.failAttempt(a.id, a.point_id, rc, "sbatch failed (exit " + std::to_string(rc) + ")", out, 0.0);
      throw std::runtime_error("sbatch failed with exit " + std::to_string(rc) + ": " + out);
    }
    const std::string job = out.substr(0, out.find_first_of(";\n"));
    c_.store.setSlurmJobId(tag, job);
    stats_.submitted += int(part.size());
    if (!show_ && c_.opt.progress)
      std::fprintf(stderr, "sweep: submitted %zu points as array job %s (%s)\n", part.size(), job.c_str(), name_.c_str());
  }

  /// Poll until every attempt has ended (or once, without --wait); returns those still alive.
  int poll() {
    int live = 0;
    for (;;) {
      refresh();
      live = finalizeEnded();
      if (show_) {
        int pd = 0, r = 0;
        for (auto& [k, st] : alive_) (st == "PD" ? pd : r)++;
        std::fprintf(stderr, "\rsweep %s (slurm %s): %d done, %d failed, %d queued, %d running   ", c_.spec.name.c_str(),
                     name_.c_str(), stats_.done, stats_.failed, pd, r);
        std::fflush(stderr);
      }
      if (live == 0 || !c_.opt.wait) break;
      stats_.driver_busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy0_).count();
      std::this_thread::sleep_for(std::chrono::duration<double>(c_.opt.poll_s));
      busy0_ = std::chrono::steady_clock::now();
    }
    stats_.driver_busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy0_).count();
    if (show_) std::fprintf(stderr, "\n");
    return live;
  }
};

}  // namespace

int runSlurm(const DriverContext& c, SlurmStats& stats) { return SlurmRunner(c, stats).run(); }

}  // namespace crater::sweep
