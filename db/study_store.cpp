#include "study_store.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace crater::db {

using nlohmann::json;

namespace {

void bindJson(Statement& st, int i, const json& v) {
  if (v.is_number()) st.bind(i, v.get<double>());
  else if (v.is_string()) st.bind(i, v.get<std::string>());
  else st.bindNull(i);
}

}  // namespace

int64_t StudyStore::syncStudy(const std::string& name, const std::string& variant, const std::string& file,
                              const std::string& spec_json, const std::vector<PointRecord>& points) {
  Transaction tx(db_);
  {
    Statement up = db_.prepare(
        "INSERT INTO studies (name, variant, file, spec_json) VALUES (?1, ?2, ?3, ?4) "
        "ON CONFLICT (name, variant) DO UPDATE SET file = ?3, spec_json = ?4, "
        "updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')");
    up.bind(1, name).bind(2, variant).bind(3, file).bind(4, spec_json).run();
  }
  const int64_t study = findStudy(name, variant);
  std::string cols, marks;
  for (size_t k = 0; k < indexedColumns().size(); ++k) {
    cols += std::string(", ") + indexedColumns()[k].column;
    marks += ", ?" + std::to_string(k + 3);
  }
  Statement ins = db_.prepare("INSERT OR IGNORE INTO points (id, scene_json" + cols + ") VALUES (?1, ?2" + marks + ")");
  Statement del = db_.prepare("DELETE FROM study_points WHERE study_id = ?1");
  del.bind(1, study).run();
  Statement link = db_.prepare("INSERT INTO study_points (study_id, point_id, ordinal, coords) VALUES (?1, ?2, ?3, ?4)");
  int ordinal = 0;
  for (const auto& p : points) {
    ins.bind(1, p.id).bind(2, p.scene_json);
    for (size_t k = 0; k < indexedColumns().size(); ++k)
      bindJson(ins, int(3 + k), k < p.columns.size() ? p.columns[k] : json());
    ins.run();
    link.bind(1, study).bind(2, p.id).bind(3, ordinal++).bind(4, p.coords_json).run();
  }
  tx.commit();
  return study;
}

int64_t StudyStore::findStudy(const std::string& name, const std::string& variant) {
  Statement q = db_.prepare("SELECT id FROM studies WHERE name = ?1 AND variant = ?2");
  q.bind(1, name).bind(2, variant);
  return q.step() ? q.integer(0) : -1;
}

std::vector<PointState> StudyStore::points(int64_t study) {
  Statement q = db_.prepare(
      "SELECT p.id, p.status, COALESCE(p.last_error, ''), sp.coords, p.failures, sp.ordinal, p.scene_json "
      "FROM study_points sp JOIN points p ON p.id = sp.point_id WHERE sp.study_id = ?1 ORDER BY sp.ordinal");
  q.bind(1, study);
  std::vector<PointState> out;
  while (q.step()) {
    PointState s;
    s.id = q.text(0);
    s.status = pointStatus(q.text(1));
    s.last_error = q.text(2);
    s.coords_json = q.text(3);
    s.failures = int(q.integer(4));
    s.ordinal = int(q.integer(5));
    s.scene_json = q.text(6);
    out.push_back(std::move(s));
  }
  return out;
}

double StudyStore::metric(const std::string& point, const std::string& name, double fallback) {
  Statement q = db_.prepare("SELECT value FROM metrics WHERE point_id = ?1 AND name = ?2");
  q.bind(1, point).bind(2, name);
  return q.step() && !q.isNull(0) ? q.real(0) : fallback;
}

std::string StudyStore::resultJson(const std::string& point) {
  Statement q = db_.prepare("SELECT result_json FROM results WHERE point_id = ?1");
  q.bind(1, point);
  return q.step() ? q.text(0) : "";
}

SeriesData StudyStore::series(const std::string& point, const std::string& name) {
  SeriesData s{name, {}, {}};
  Statement p = db_.prepare("SELECT x, value FROM series_packed WHERE point_id = ?1 AND name = ?2");
  p.bind(1, point).bind(2, name);
  if (p.step()) {
    s.x = p.doubles(0);
    s.value = p.doubles(1);
    return s;
  }
  // A point ingested before the packed table: one row per sample.
  Statement q = db_.prepare("SELECT x, value FROM series WHERE point_id = ?1 AND name = ?2 ORDER BY idx");
  q.bind(1, point).bind(2, name);
  while (q.step()) {
    s.x.push_back(q.isNull(0) ? NAN : q.real(0));
    s.value.push_back(q.isNull(1) ? NAN : q.real(1));
  }
  return s;
}

int64_t StudyStore::beginAttempt(const std::string& point, const AttemptInfo& a) {
  Transaction tx(db_);
  Statement ins = db_.prepare(
      "INSERT INTO attempts (point_id, backend, state, host, engine_version, engine_commit, slurm_job_id, "
      "slurm_task, slurm_job_name) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  ins.bind(1, point).bind(2, a.backend).bind(3, toString(a.state)).bind(4, a.host).bind(5, a.engine_version).bind(6, a.engine_commit);
  if (a.slurm_job_id.empty()) ins.bindNull(7).bindNull(8).bindNull(9);
  else ins.bind(7, a.slurm_job_id).bind(8, a.slurm_task).bind(9, a.slurm_job_name);
  ins.run();
  const int64_t id = db_.lastInsertId();
  Statement up = db_.prepare("UPDATE points SET status = ?2 WHERE id = ?1");
  up.bind(1, point).bind(2, toString(a.state)).run();
  tx.commit();
  return id;
}

void StudyStore::failAttempt(int64_t attempt, const std::string& point, int exit_status, const std::string& reason,
                             const std::string& stderr_tail, double wall_s) {
  Transaction tx(db_);
  Statement a = db_.prepare(
      "UPDATE attempts SET state = 'failed', ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), exit_status = ?2, "
      "reason = ?3, stderr_tail = ?4, wall_s = ?5 WHERE id = ?1");
  a.bind(1, attempt).bind(2, exit_status).bind(3, reason).bind(4, stderr_tail).bind(5, wall_s).run();
  Statement p = db_.prepare(
      "UPDATE points SET status = 'failed', failures = failures + 1, last_error = ?2 WHERE id = ?1 AND status != 'done'");
  p.bind(1, point).bind(2, reason).run();
  tx.commit();
}

void StudyStore::interruptAttempt(int64_t attempt, const std::string& point, const std::string& reason) {
  Transaction tx(db_);
  Statement a = db_.prepare(
      "UPDATE attempts SET state = 'interrupted', ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), reason = ?2 "
      "WHERE id = ?1");
  a.bind(1, attempt).bind(2, reason).run();
  Statement p = db_.prepare(
      "UPDATE points SET status = CASE WHEN failures > 0 THEN 'failed' ELSE 'pending' END "
      "WHERE id = ?1 AND status IN ('running', 'queued')");
  p.bind(1, point).run();
  tx.commit();
}

std::vector<OpenAttempt> StudyStore::openAttempts(int64_t study) {
  Statement q = db_.prepare(
      "SELECT a.id, a.point_id, a.backend, a.state, COALESCE(a.slurm_job_id, ''), COALESCE(a.slurm_task, -1), "
      "COALESCE(a.slurm_job_name, ''), COALESCE(a.slurm_tag, '') FROM attempts a JOIN study_points sp ON sp.point_id = a.point_id "
      "WHERE sp.study_id = ?1 AND a.ended_at IS NULL ORDER BY a.id");
  q.bind(1, study);
  std::vector<OpenAttempt> out;
  while (q.step())
    out.push_back(
        OpenAttempt{q.integer(0), q.text(1), q.text(2), attemptState(q.text(3)), q.text(4), q.text(6), q.text(7),
                    int(q.integer(5))});
  return out;
}

void StudyStore::ingest(const std::string& point, int64_t attempt, const std::string& result_json,
                        const std::vector<std::pair<std::string, double>>& metrics, const std::vector<SeriesData>& series,
                        double wall_s, const std::string& engine_version, const std::string& engine_commit,
                        const std::string& host) {
  Transaction tx(db_);
  if (attempt <= 0) {
    Statement a = db_.prepare(
        "INSERT INTO attempts (point_id, backend, state, host, engine_version, engine_commit, reason) "
        "VALUES (?1, 'local', 'running', ?2, ?3, ?4, 're-ingested from the point folder: no attempt was on record')");
    a.bind(1, point).bind(2, host).bind(3, engine_version).bind(4, engine_commit).run();
    attempt = db_.lastInsertId();
  }
  Statement clear_m = db_.prepare("DELETE FROM metrics WHERE point_id = ?1");
  clear_m.bind(1, point).run();
  Statement clear_s = db_.prepare("DELETE FROM series WHERE point_id = ?1");
  clear_s.bind(1, point).run();
  Statement res = db_.prepare("INSERT OR REPLACE INTO results (point_id, attempt_id, result_json) VALUES (?1, ?2, ?3)");
  res.bind(1, point);
  if (attempt > 0) res.bind(2, attempt); else res.bindNull(2);
  res.bind(3, result_json).run();
  Statement m = db_.prepare("INSERT INTO metrics (point_id, name, value) VALUES (?1, ?2, ?3)");
  for (const auto& [k, v] : metrics) m.bind(1, point).bind(2, k).bind(3, v).run();
  Statement clear_p = db_.prepare("DELETE FROM series_packed WHERE point_id = ?1");
  clear_p.bind(1, point).run();
  Statement s = db_.prepare("INSERT INTO series_packed (point_id, name, n, x, value) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const auto& ser : series)
    s.bind(1, point).bind(2, ser.name).bind(3, int64_t(ser.x.size())).bindDoubles(4, ser.x).bindDoubles(5, ser.value).run();
  {
    Statement a = db_.prepare(
        "UPDATE attempts SET state = 'done', ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), exit_status = 0, "
        "wall_s = ?2, engine_version = ?3, engine_commit = ?4, host = COALESCE(NULLIF(?5, ''), host) WHERE id = ?1");
    a.bind(1, attempt).bind(2, wall_s).bind(3, engine_version).bind(4, engine_commit).bind(5, host).run();
  }
  Statement p = db_.prepare(
      "UPDATE points SET status = 'done', last_error = NULL, done_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?1");
  p.bind(1, point).run();
  tx.commit();
}

int StudyStore::resetFailures(int64_t study) {
  Transaction tx(db_);
  Statement p = db_.prepare(
      "UPDATE points SET status = 'pending', failures = 0 WHERE status = 'failed' AND id IN "
      "(SELECT point_id FROM study_points WHERE study_id = ?1)");
  p.bind(1, study).run();
  const int n = int(db_.scalarInt("SELECT changes()").value_or(0));
  tx.commit();
  return n;
}

void StudyStore::recordSlurmSubmission(int64_t study, const std::string& tag, const std::string& job_name,
                                       const std::string& list_file, const std::vector<std::string>& points,
                                       const AttemptInfo& base) {
  Transaction tx(db_);
  Statement j = db_.prepare("INSERT INTO slurm_jobs (study_id, tag, job_name, tasks, list_file) VALUES (?1, ?2, ?3, ?4, ?5)");
  j.bind(1, study).bind(2, tag).bind(3, job_name).bind(4, int64_t(points.size())).bind(5, list_file).run();
  Statement ins = db_.prepare(
      "INSERT INTO attempts (point_id, backend, state, host, engine_version, engine_commit, slurm_task, "
      "slurm_job_name, slurm_tag) VALUES (?1, 'slurm', 'queued', ?2, ?3, ?4, ?5, ?6, ?7)");
  Statement up = db_.prepare("UPDATE points SET status = 'queued' WHERE id = ?1");
  for (size_t k = 0; k < points.size(); ++k) {
    ins.bind(1, points[k]).bind(2, base.host).bind(3, base.engine_version).bind(4, base.engine_commit)
        .bind(5, int64_t(k)).bind(6, job_name).bind(7, tag).run();
    up.bind(1, points[k]).run();
  }
  tx.commit();
}

void StudyStore::setSlurmJobId(const std::string& tag, const std::string& job_id) {
  Transaction tx(db_);
  Statement j = db_.prepare("UPDATE slurm_jobs SET job_id = ?2 WHERE tag = ?1");
  j.bind(1, tag).bind(2, job_id).run();
  Statement a = db_.prepare("UPDATE attempts SET slurm_job_id = ?2 WHERE slurm_tag = ?1");
  a.bind(1, tag).bind(2, job_id).run();
  tx.commit();
}

}  // namespace crater::db
