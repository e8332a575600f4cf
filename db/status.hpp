#pragma once
/// @file status.hpp
/// @brief The states a point and an attempt go through, as stored in the database's CHECK'd
/// text columns (schema.cpp).
#include <string>

#include "database.hpp"

namespace crater::db {

/// A point: pending -> running (local) or queued (SLURM) -> done or failed.
enum class PointStatus { Pending, Running, Queued, Done, Failed };
/// One run of a point: running or queued, then done, failed or interrupted (not the engine's
/// fault: the driver stopped, the folder was busy; not counted as a failure).
enum class AttemptState { Running, Queued, Done, Failed, Interrupted };

inline const char* toString(PointStatus s) {
  switch (s) {
    case PointStatus::Pending: return "pending";
    case PointStatus::Running: return "running";
    case PointStatus::Queued: return "queued";
    case PointStatus::Done: return "done";
    case PointStatus::Failed: return "failed";
  }
  return "pending";
}

inline const char* toString(AttemptState s) {
  switch (s) {
    case AttemptState::Running: return "running";
    case AttemptState::Queued: return "queued";
    case AttemptState::Done: return "done";
    case AttemptState::Failed: return "failed";
    case AttemptState::Interrupted: return "interrupted";
  }
  return "running";
}

inline PointStatus pointStatus(const std::string& s) {
  for (PointStatus v : {PointStatus::Pending, PointStatus::Running, PointStatus::Queued, PointStatus::Done,
                        PointStatus::Failed})
    if (s == toString(v)) return v;
  throw DbError("unknown point status '" + s + "' in the database");
}

inline AttemptState attemptState(const std::string& s) {
  for (AttemptState v : {AttemptState::Running, AttemptState::Queued, AttemptState::Done, AttemptState::Failed,
                         AttemptState::Interrupted})
    if (s == toString(v)) return v;
  throw DbError("unknown attempt state '" + s + "' in the database");
}

}  // namespace crater::db
