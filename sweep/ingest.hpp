#pragma once
/// @file ingest.hpp
/// @brief Turn a finished engine folder into database rows: the result (io/run_result.hpp) and
/// every number of it as a metric named by its path; energy.csv, profile.csv, probes.csv and
/// crater_history.csv as series, the attenuation snapshot thinned to at most 4000 particles
/// (the per-particle peak-acceleration map stays in the folder).
#include <string>

#include "study_store.hpp"

namespace crater::sweep {

/// True when the engine has written its final result in `point_dir`.
bool hasResult(const std::string& point_dir);
/// Ingest the point's outputs in one transaction (attempt 0: no attempt on record, e.g. a
/// result found after the driver was killed between the engine's exit, or the database lost:
/// then an attempt is recorded from the result's engine, host and wall time). A damaged
/// result.json fails the point with the reason (false), and nothing else changes.
bool ingestPoint(db::StudyStore& store, const std::string& point_id, const std::string& point_dir, long attempt);

}  // namespace crater::sweep
