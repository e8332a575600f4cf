#pragma once
/// @file driver.hpp
/// @brief `sweep run`: expand a study, record it, recover from an earlier interrupted run,
/// and hand the points that still need running to a backend (local processes or SLURM).
#include <string>
#include <vector>

#include "database.hpp"
#include "study.hpp"
#include "study_store.hpp"
#include "workdir.hpp"

namespace crater::sweep {

struct RunOptions {
  std::string workdir;
  std::vector<std::string> overrides;
  std::string backend = "local";  ///< local | slurm
  int jobs = 0;                   ///< local: points at a time (0: cores / threads, at most the points)
  int threads = 0;                ///< engine threads per point (0: cores / jobs)
  bool retry_failed = false;
  bool progress = true;           ///< progress line (only on a terminal)
  bool wait = true;               ///< slurm: poll until the submitted points end
  std::string partition;          ///< slurm
  int max_parallel = 0;           ///< slurm: %K throttle (0: none)
  int cpus_per_task = 1;          ///< slurm
  double poll_s = 5.0;            ///< slurm: squeue interval
  std::string engine;             ///< crater binary ("" : found beside sweep)
};

/// Everything a backend needs to run points and record them.
struct DriverContext {
  const StudySpec& spec;
  const Workdir& wd;
  db::StudyStore& store;
  int64_t study;
  std::string engine;             ///< path of the crater binary
  std::string host;
  const RunOptions& opt;
};

/// Run a study; returns the exit status (0: every point done; 1: some failed; 3: another
/// driver holds the work folder). Bad study files throw SceneError before anything is written.
int runStudy(const std::string& study_file, const RunOptions& o);

/// The crater binary: $CRATER_BIN, else beside this executable (installed or build tree).
std::string findEngine(const std::string& given);
/// Throws SceneError unless `engine` is an executable crater engine.
void checkEngine(const std::string& engine);
std::string hostName();
/// Points that should run now: pending, or failed fewer than max_attempts times.
bool shouldRun(const db::PointState& p, int max_attempts);

}  // namespace crater::sweep
