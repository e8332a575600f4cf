#pragma once
/// @file slurm_backend.hpp
/// @brief Hand a study's pending points to SLURM as job arrays and track them with squeue.
///
/// Each submission has a tag (its list file's name) recorded with its queued attempts in the
/// database before sbatch runs, and passed to sbatch as the job comment; the driver matches
/// squeue's lines to attempts by (tag, array index), never by job id alone (ids restart when
/// a cluster's state is wiped). Array tasks only run the engine and write files in the point's
/// folder; the driver ingests them. A point whose task is still queued or running is never
/// submitted again.
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "driver.hpp"

namespace crater::sweep {

struct SlurmStats {
  int submitted = 0, done = 0, failed = 0, still_queued = 0;
  double driver_busy_s = 0.0;
};

/// The study's job name: unique to the work folder and --set variant.
std::string slurmJobName(const DriverContext& c);
/// Alive array tasks of a job name as (tag, index) -> squeue state (PD, R, CG, ...).
std::vector<std::pair<std::pair<std::string, int>, std::string>> squeueTasks(const std::string& job_name);
/// Finalize attempts whose tasks have left the queue; submit the points that should run and have
/// no live task.
/// With opt.wait, poll until every attempt of the study has ended.
int runSlurm(const DriverContext& c, SlurmStats& stats);

}  // namespace crater::sweep
