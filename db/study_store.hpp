#pragma once
/// @file study_store.hpp
/// @brief Typed access to the results database for the sweep driver: studies and their
/// points, attempts, and the ingest of a finished run. Every write is one transaction.
#include <cstdint>
#include <utility>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "database.hpp"
#include "status.hpp"

namespace crater::db {

/// The scene fields kept as indexed columns of points (the usual study axes), in order: the
/// column and the scene field (dotted path) it holds.
struct IndexedColumn {
  const char* column;
  const char* scene_path;
};
inline const std::vector<IndexedColumn>& indexedColumns() {
  static const std::vector<IndexedColumn> c = {
      {"geometry", "geometry"},           {"target_shape", "target.shape"},   {"material", "target.material"},
      {"porosity", "target.porosity"},    {"poisson", "target.poisson"},      {"projectile", "projectile.material"},
      {"speed", "projectile.speed"},      {"angle_deg", "projectile.angle_deg"}, {"h", "resolution.h"},
      {"support", "resolution.support"},  {"radius", "target.radius"},        {"end_time", "run.end_time"}};
  return c;
}

struct PointRecord {
  std::string id;          ///< hash of the canonical scene
  std::string scene_json;  ///< canonical scene
  std::string coords_json; ///< swept field -> value
  std::vector<nlohmann::json> columns;  ///< the indexedColumns() values (null where absent)
};

struct PointState {
  std::string id;
  PointStatus status = PointStatus::Pending;
  std::string last_error, coords_json, scene_json;
  int failures = 0;
  int ordinal = 0;
};

struct OpenAttempt {
  int64_t id = 0;
  std::string point_id, backend;
  AttemptState state = AttemptState::Running;
  std::string slurm_job_id, slurm_job_name, slurm_tag;
  int slurm_task = -1;
};

struct AttemptInfo {
  std::string backend, host, engine_version, engine_commit;
  AttemptState state = AttemptState::Running;  ///< running (local) or queued (slurm)
  std::string slurm_job_id, slurm_job_name, slurm_tag;
  int slurm_task = -1;
};

struct SeriesData {
  std::string name;
  std::vector<double> x, value;
};

class StudyStore {
 public:
  explicit StudyStore(Database& db) : db_(db) {}

  /// Record the study and its expansion: new points are added as pending, known points keep
  /// their status and results, and the study's links are replaced by exactly these points.
  int64_t syncStudy(const std::string& name, const std::string& variant, const std::string& file,
                    const std::string& spec_json, const std::vector<PointRecord>& points);
  /// The study's id, or -1 if it was never run.
  int64_t findStudy(const std::string& name, const std::string& variant);
  std::vector<PointState> points(int64_t study);
  /// A metric of a point's last ingested result (a dotted result.json path), or `fallback`.
  double metric(const std::string& point, const std::string& name, double fallback);
  /// The point's last ingested result.json ("" when none).
  std::string resultJson(const std::string& point);
  /// A series of the point's last ingested result (empty when absent).
  SeriesData series(const std::string& point, const std::string& name);

  int64_t beginAttempt(const std::string& point, const AttemptInfo& a);
  /// A run that ended badly: the point becomes failed and its failure count grows.
  void failAttempt(int64_t attempt, const std::string& point, int exit_status, const std::string& reason,
                   const std::string& stderr_tail, double wall_s);
  /// A run cut short by something outside it (the driver killed, a busy folder): the point goes
  /// back to pending and resumes from its checkpoint; not counted as a failure.
  void interruptAttempt(int64_t attempt, const std::string& point, const std::string& reason);
  /// Attempts of the study's points that have not ended (running or queued).
  std::vector<OpenAttempt> openAttempts(int64_t study);
  /// The finished run of a point: result, metrics and series, attempt and point marked done.
  /// Attempt 0 (none on record: the driver died before recording it, or the database was
  /// lost) records one from the result's engine, host and wall time.
  void ingest(const std::string& point, int64_t attempt, const std::string& result_json,
              const std::vector<std::pair<std::string, double>>& metrics, const std::vector<SeriesData>& series,
              double wall_s, const std::string& engine_version, const std::string& engine_commit,
              const std::string& host);
  /// --retry-failed: failed points of the study become pending with a fresh failure count.
  int resetFailures(int64_t study);
  /// A SLURM submission and its queued attempts, recorded in one transaction *before* sbatch
  /// runs, so a driver killed at any moment never loses track of what it submitted.
  void recordSlurmSubmission(int64_t study, const std::string& tag, const std::string& job_name,
                             const std::string& list_file, const std::vector<std::string>& points,
                             const AttemptInfo& base);
  /// sbatch's answer for a submission.
  void setSlurmJobId(const std::string& tag, const std::string& job_id);

 private:
  Database& db_;
};

}  // namespace crater::db
