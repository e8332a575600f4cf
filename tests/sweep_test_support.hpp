#pragma once
// Helpers for the sweep tests: files, commands, processes, and a small fast study.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "database.hpp"

namespace crater::testutil {

namespace fs = std::filesystem;

inline fs::path scratchDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("craterlab_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline void writeFile(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

inline std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

struct CommandResult {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

inline CommandResult runCommand(const std::string& cmd) {
  CommandResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), int(buf.size()), p)) r.output += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// Start a program (argv[0] a path) with stdout/stderr to `log`; returns its pid.
inline pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "a");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}

inline int waitFor(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

/// Child process ids of `pid` (from /proc).
inline std::vector<pid_t> childrenOf(pid_t pid) {
  std::vector<pid_t> out;
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

inline void sleepSeconds(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

/// A study of four small points (quarter targets, 3 ms, checkpoint every 200 steps), a few
/// seconds each on one core.
inline std::string smallStudy(const std::string& name, double end_time = 0.003) {
  std::ostringstream s;
  s << R"({ "name": ")" << name << R"(",
  "base": { "geometry": "3d", "symmetry": { "x": true, "y": true },
    "target": { "shape": "hemisphere", "radius": 0.06, "shell": 0.005, "material": "quartz",
                "porosity": 0.4, "poisson": 0.25 },
    "projectile": { "shape": "cylinder", "radius": 0.005, "height": 0.01, "material": "polycarbonate",
                    "speed": 100.0, "angle_deg": 90 },
    "resolution": { "h": 0.005, "support": 2.0 }, "gravity": 9.8,
    "run": { "end_time": )" << end_time << R"(, "checkpoint_steps": 200, "allow_small_target": true } },
  "grid": { "target.material": ["quartz", "glass"], "projectile.speed": [50, 100] } })";
  return s.str();
}

/// point id -> metric name -> value, leaving out what measures the machine, not the physics.
inline std::map<std::string, std::map<std::string, double>> physicsMetrics(const fs::path& db_file) {
  db::Database db(db_file.string(), db::Database::Mode::ReadOnly);
  auto q = db.prepare(
      "SELECT point_id, name, value FROM metrics WHERE name NOT IN ('run.wall_s', 'run.settle_wall_s', "
      "'run.particle_steps_per_s', 'run.resumed', 'run.engine_processes', 'run.threads')");
  std::map<std::string, std::map<std::string, double>> m;
  while (q.step()) m[q.text(0)][q.text(1)] = q.isNull(2) ? NAN : q.real(2);
  return m;
}

inline std::string integrity(const fs::path& db_file) {
  db::Database db(db_file.string(), db::Database::Mode::ReadOnly);
  return db.integrityCheck();
}

}  // namespace crater::testutil
