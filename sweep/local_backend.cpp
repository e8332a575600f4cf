#include "local_backend.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <thread>

#include "io/atomic_file.hpp"
#include "ingest.hpp"
#include "version.hpp"

namespace crater::sweep {

namespace {

volatile sig_atomic_t g_stop = 0;
void onStop(int) { g_stop = 1; }
void onAlarm(int) {}

struct Running {
  db::PointState point;
  int64_t attempt;
  std::chrono::steady_clock::time_point start;
};

int usableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, int(sysconf(_SC_NPROCESSORS_ONLN)));
}

std::string lastLine(const std::string& text) {
  size_t end = text.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

std::string clock(double s) {
  char b[32];
  const long t = long(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

pid_t launch(const DriverContext& c, const std::string& dir, int threads, int64_t attempt) {
  const std::string log = dir + "/engine.log";
  {
    FILE* f = std::fopen(log.c_str(), "a");
    if (f) {
      const std::time_t now = std::time(nullptr);
      char when[64];
      std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      std::fprintf(f, "=== attempt %lld on %s at %s, %d threads ===\n", static_cast<long long>(attempt),
                   c.host.c_str(), when, threads);
      std::fclose(f);
    }
  }
  const std::string th = std::to_string(threads);
  const std::string scene = dir + "/scene.json";
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches the driver, which stops engines itself.
    setpgid(0, 0);
    // If the driver dies (even by SIGKILL), the engine dies too; it resumes from its
    // checkpoint when the study is run again.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(99);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    const int nul = open("/dev/null", O_RDONLY);
    if (nul >= 0) dup2(nul, 0);
    execl(c.engine.c_str(), c.engine.c_str(), "run", scene.c_str(), "--out", dir.c_str(), "--resume", "--quiet",
          "--threads", th.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

/// Points at a time: as given, else one per core (or per --threads cores), at most the points.
/// Independent points on their own cores beat one point on all of them: an engine's threads
/// wait for each other at every loop, two engines never do (docs/performance.md, threads).
int jobsFor(const RunOptions& o, size_t points) {
  if (o.jobs > 0) return o.jobs;
  const int per_point = o.threads > 0 ? o.threads : 1;
  return std::max(1, std::min(usableCores() / per_point, int(std::max<size_t>(points, 1))));
}

/// The local run of a list of points: engines started --jobs at a time, each exit recorded.
class LocalRunner {
 public:
  LocalRunner(const DriverContext& c, const std::vector<db::PointState>& todo, LocalStats& stats)
      : c_(c), stats_(stats), queue_(todo.begin(), todo.end()), total_(todo.size()),
        jobs_(jobsFor(c.opt, todo.size())),
        threads_(c.opt.threads > 0 ? c.opt.threads : std::max(1, usableCores() / jobs_)),
        show_(c.opt.progress && isatty(2)) {}

  int run() {
    installSignals();
    auto busy_since = std::chrono::steady_clock::now();
    auto add_busy = [&] {
      stats_.driver_busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_since).count();
    };
    while (!queue_.empty() || !running_.empty()) {
      while (!g_stop && running_.size() < size_t(jobs_) && !queue_.empty()) startNext();
      if (g_stop && running_.empty()) break;
      if (g_stop)
        for (auto& [pid, r] : running_) kill(-pid, SIGTERM);
      draw();
      add_busy();
      int st = 0;
      const pid_t pid = waitpid(-1, &st, 0);
      busy_since = std::chrono::steady_clock::now();
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      }
      auto it = running_.find(pid);
      if (it == running_.end()) continue;
      const Running r = it->second;
      running_.erase(it);
      ended(r, st);
    }
    add_busy();
    restoreSignals();
    return g_stop ? 130 : 0;
  }

 private:
  const DriverContext& c_;
  LocalStats& stats_;
  std::deque<db::PointState> queue_;
  std::map<pid_t, Running> running_;
  const size_t total_;
  const int jobs_, threads_;
  const bool show_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();

  void installSignals() {
    struct sigaction sa {};
    sa.sa_handler = onStop;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR so the loop sees the flag
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    struct sigaction al {};
    al.sa_handler = onAlarm;
    sigemptyset(&al.sa_mask);
    sigaction(SIGALRM, &al, nullptr);
    if (show_) {
      itimerval tv{{0, 500000}, {0, 500000}};  // redraw the progress line twice a second
      setitimer(ITIMER_REAL, &tv, nullptr);
    }
  }

  void restoreSignals() {
    if (show_) {
      itimerval off{};
      setitimer(ITIMER_REAL, &off, nullptr);
      draw();
      std::fprintf(stderr, "\n");
    }
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
  }

  void draw() const {
    if (!show_) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const int ended = stats_.done + stats_.failed;
    const double eta = ended > 0 ? el / ended * double(total_ - size_t(ended)) : 0.0;
    std::fprintf(stderr, "\rsweep %s: %d/%zu done, %zu running, %d failed, %s elapsed%s%s   ", c_.spec.name.c_str(),
                 stats_.done, total_, running_.size(), stats_.failed, clock(el).c_str(), ended > 0 ? ", ETA " : "",
                 ended > 0 ? clock(eta).c_str() : "");
    std::fflush(stderr);
  }

  void startNext() {
    db::PointState p = queue_.front();
    queue_.pop_front();
    db::AttemptInfo a;
    a.backend = "local";
    a.host = c_.host;
    a.engine_version = kVersion;
    a.engine_commit = kCommit;
    const int64_t attempt = c_.store.beginAttempt(p.id, a);
    const pid_t pid = launch(c_, c_.wd.pointDir(p.id), threads_, attempt);
    running_[pid] = Running{p, attempt, std::chrono::steady_clock::now()};
  }

  /// Record how an engine ended: done (ingested), interrupted (by our stop, or a busy folder:
  /// retried), or failed with the reason.
  void ended(const Running& r, int st) {
    const std::string dir = c_.wd.pointDir(r.point.id);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    const std::string tail = fileTail(dir + "/engine.log", 4000);
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0 && hasResult(dir)) {
      ++(ingestPoint(c_.store, r.point.id, dir, long(r.attempt)) ? stats_.done : stats_.failed);
    } else if (g_stop) {
      c_.store.interruptAttempt(r.attempt, r.point.id, "sweep run stopped by a signal; resumes from its checkpoint");
      ++stats_.interrupted;
    } else if (WIFEXITED(st) && WEXITSTATUS(st) == 3) {
      // The folder is locked by an engine of an earlier, killed driver that has not died yet.
      c_.store.interruptAttempt(r.attempt, r.point.id, "output folder busy; retried");
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      queue_.push_back(r.point);
    } else {
      std::string reason;
      if (WIFSIGNALED(st))
        reason = "engine killed by signal " + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")";
      else if (WIFEXITED(st) && WEXITSTATUS(st) == 0) reason = "engine exited 0 but wrote no result.json";
      else reason = "engine exit " + std::to_string(WEXITSTATUS(st)) + ": " + lastLine(tail);
      c_.store.failAttempt(r.attempt, r.point.id, WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st), reason, tail, wall);
      ++stats_.failed;
      if (!show_) std::fprintf(stderr, "sweep: point %s failed: %s\n", r.point.id.c_str(), reason.c_str());
    }
  }
};

}  // namespace

int runLocal(const DriverContext& c, const std::vector<db::PointState>& todo, LocalStats& stats) {
  return LocalRunner(c, todo, stats).run();
}

}  // namespace crater::sweep
