#pragma once
/// @file ingest.hpp
/// @brief Turn a finished engine folder (result.json, energy.csv, profile.csv) into database
/// rows: every number of result.json as a metric named by its path; energy.csv, profile.csv and
/// probes.csv as series (the per-particle peak-acceleration and attenuation files stay in the folder).
#include <string>

#include "study_store.hpp"

namespace crater::sweep {

/// True when the engine has written its final result in `point_dir`.
bool hasResult(const std::string& point_dir);
/// Ingest the point's outputs in one transaction (attempt 0: no attempt on record, e.g. a
/// result found after the driver was killed between the engine's exit and the ingest).
void ingestPoint(db::StudyStore& store, const std::string& point_id, const std::string& point_dir, long attempt);

}  // namespace crater::sweep
