#pragma once
/// @file local_backend.hpp
/// @brief Run points as `crater run` processes on this machine, --jobs at a time, the cores
/// split between them. The driver is the only database writer: it records each attempt
/// before the engine starts and ingests its result files after it exits.
#include <vector>

#include "driver.hpp"

namespace crater::sweep {

struct LocalStats {
  int done = 0, failed = 0, interrupted = 0;
  double driver_busy_s = 0.0;  ///< time spent outside waiting for engines (schedule + ingest)
};

/// Returns 130 when stopped by SIGINT/SIGTERM (the running points are marked interrupted and
/// will resume from their checkpoints), else 0.
int runLocal(const DriverContext& c, const std::vector<db::PointState>& todo, LocalStats& stats);

}  // namespace crater::sweep
