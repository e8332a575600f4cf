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

int runSlurm(const DriverContext& c, SlurmStats& stats) {
  const std::string name = slurmJobName(c);
  fs::create_directories(c.wd.slurmDir());
  const std::string script = c.wd.slurmDir() + "/task.sh";
  writeFileAtomic(script, kTaskScript);
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  const bool show = c.opt.progress && isatty(2);
  auto busy0 = std::chrono::steady_clock::now();

  // ---- what is alive now ----
  std::map<std::pair<std::string, int>, std::string> alive;
  auto refresh = [&] {
    alive.clear();
    for (auto& [k, st] : squeueTasks(name)) alive[k] = st;
  };
  // Finalize open attempts whose task has left the queue: ingest, fail, or (never submitted)
  // put back to pending. Returns how many are still alive.
  auto finalizeEnded = [&] {
    int live = 0;
    for (const auto& a : c.store.openAttempts(c.study)) {
      if (a.backend != "slurm") continue;
      if (alive.count({a.slurm_tag, a.slurm_task})) {
        ++live;
        continue;
      }
      const std::string dir = c.wd.pointDir(a.point_id);
      const std::string exit_file = dir + "/slurm_exit." + a.slurm_tag;
      if (hasResult(dir)) {
        ingestPoint(c.store, a.point_id, dir, long(a.id));
        ++stats.done;
      } else if (fs::exists(exit_file)) {
        const std::string tail = fileTail(dir + "/engine.log", 4000);
        const int code = std::atoi(readFile(exit_file).c_str());
        c.store.failAttempt(a.id, a.point_id, code, "array task exit " + std::to_string(code), tail, 0.0);
        ++stats.failed;
      } else if (a.slurm_job_id.empty()) {
        c.store.interruptAttempt(a.id, a.point_id, "driver stopped before sbatch answered; resubmitted");
      } else {
        c.store.failAttempt(a.id, a.point_id, -1,
                            "array task " + a.slurm_job_id + "_" + std::to_string(a.slurm_task) +
                                " left the queue without a result (cancelled, time limit or node failure)",
                            fileTail(dir + "/engine.log", 4000), 0.0);
        ++stats.failed;
      }
    }
    return live;
  };
  refresh();
  finalizeEnded();

  // ---- submit what has no live task, in arrays of at most MaxArraySize ----
  std::vector<std::string> ids;
  {
    // Points that became pending in finalizeEnded() are submitted as well.
    const auto open = c.store.openAttempts(c.study);
    std::set<std::string> busy;
    for (const auto& a : open) busy.insert(a.point_id);
    for (const auto& p : c.store.points(c.study))
      if (!busy.count(p.id) && shouldRun(p, c.spec.max_attempts)) ids.push_back(p.id);
  }
  const int chunk = maxArraySize();
  for (size_t start = 0; start < ids.size(); start += size_t(chunk)) {
    const std::vector<std::string> part(ids.begin() + long(start), ids.begin() + long(std::min(ids.size(), start + size_t(chunk))));
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    const std::string tag = name + "-" + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now).count()) +
                            "-" + std::to_string(start / size_t(chunk));
    const std::string list = c.wd.slurmDir() + "/" + tag + ".list";
    std::string text;
    for (const auto& id : part) text += c.wd.pointDir(id) + "\n";
    writeFileAtomic(list, text);
    db::AttemptInfo base;
    base.host = c.host;
    base.engine_version = kVersion;
    base.engine_commit = kCommit;
    c.store.recordSlurmSubmission(c.study, tag, name, list, part, base);
    std::string array = "0-" + std::to_string(part.size() - 1);
    if (c.opt.max_parallel > 0) array += "%" + std::to_string(c.opt.max_parallel);
    std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=" + name, "--array=" + array,
                                     "--comment=" + tag, "--cpus-per-task=" + std::to_string(c.opt.cpus_per_task),
                                     "--output=" + c.wd.slurmDir() + "/" + tag + "_%a.out",
                                     "--export=ALL,CRATER_BIN=" + c.engine};
    if (!c.opt.partition.empty()) argv.push_back("--partition=" + c.opt.partition);
    argv.push_back(script);
    argv.push_back(list);
    std::string out;
    const int rc = capture(argv, out);
    if (rc != 0) {
      for (const auto& a : c.store.openAttempts(c.study))
        if (a.slurm_tag == tag) c.store.failAttempt(a.id, a.point_id, rc, "sbatch failed (exit " + std::to_string(rc) + ")", out, 0.0);
      throw std::runtime_error("sbatch failed with exit " + std::to_string(rc) + ": " + out);
    }
    const std::string job = out.substr(0, out.find_first_of(";\n"));
    c.store.setSlurmJobId(tag, job);
    stats.submitted += int(part.size());
    if (!show && c.opt.progress)
      std::fprintf(stderr, "sweep: submitted %zu points as array job %s (%s)\n", part.size(), job.c_str(), name.c_str());
  }

  // ---- poll until every attempt has ended ----
  int live = 0;
  for (;;) {
    refresh();
    live = finalizeEnded();
    if (show) {
      int pd = 0, r = 0;
      for (auto& [k, st] : alive) (st == "PD" ? pd : r)++;
      std::fprintf(stderr, "\rsweep %s (slurm %s): %d done, %d failed, %d queued, %d running   ", c.spec.name.c_str(),
                   name.c_str(), stats.done, stats.failed, pd, r);
      std::fflush(stderr);
    }
    if (live == 0 || !c.opt.wait) break;
    stats.driver_busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy0).count();
    std::this_thread::sleep_for(std::chrono::duration<double>(c.opt.poll_s));
    busy0 = std::chrono::steady_clock::now();
  }
  stats.driver_busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy0).count();
  if (show) std::fprintf(stderr, "\n");
  stats.still_queued = live;
  return 0;
}

}  // namespace crater::sweep
