#include "schema.hpp"

#include "database.hpp"

namespace crater::db {

namespace {

// 1: studies, points, attempts, metrics, series, SLURM submissions.
const char* const kMigration1 = R"SQL(
CREATE TABLE studies (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  variant     TEXT NOT NULL DEFAULT '',   -- the --set overrides, canonical JSON ('' for none)
  file        TEXT NOT NULL,
  spec_json   TEXT NOT NULL,
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  updated_at  TEXT,
  UNIQUE (name, variant)
);
CREATE TABLE points (
  id           TEXT PRIMARY KEY,           -- hash of the canonical scene
  scene_json   TEXT NOT NULL,              -- the canonical scene (every default filled in)
  geometry     TEXT, target_shape TEXT, material TEXT, porosity REAL, poisson REAL,
  projectile   TEXT, speed REAL, angle_deg REAL, h REAL, support REAL, radius REAL, end_time REAL,
  status       TEXT NOT NULL DEFAULT 'pending'
               CHECK (status IN ('pending', 'running', 'queued', 'done', 'failed')),
  failures     INTEGER NOT NULL DEFAULT 0,  -- failed attempts since the last --retry-failed
  last_error   TEXT,
  done_at      TEXT
);
CREATE INDEX points_material ON points (material);
CREATE INDEX points_speed    ON points (speed);
CREATE INDEX points_porosity ON points (porosity);
CREATE INDEX points_poisson  ON points (poisson);
CREATE INDEX points_h        ON points (h);
CREATE INDEX points_radius   ON points (radius);
CREATE INDEX points_status   ON points (status);
CREATE TABLE study_points (
  study_id  INTEGER NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
  point_id  TEXT NOT NULL REFERENCES points (id),
  ordinal   INTEGER NOT NULL,                -- order of first appearance in the expansion
  coords    TEXT NOT NULL,                   -- JSON object: swept field -> value
  PRIMARY KEY (study_id, point_id)
);
CREATE TABLE attempts (
  id              INTEGER PRIMARY KEY,
  point_id        TEXT NOT NULL REFERENCES points (id),
  backend         TEXT NOT NULL CHECK (backend IN ('local', 'slurm')),
  state           TEXT NOT NULL CHECK (state IN ('running', 'queued', 'done', 'failed', 'interrupted')),
  started_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  ended_at        TEXT,
  exit_status     INTEGER,
  reason          TEXT,
  host            TEXT,
  engine_version  TEXT,
  engine_commit   TEXT,
  wall_s          REAL,
  stderr_tail     TEXT,
  slurm_job_id    TEXT,
  slurm_task      INTEGER,
  slurm_job_name  TEXT,
  slurm_tag       TEXT      -- the submission's own name (its list file), independent of job ids
);
CREATE INDEX attempts_point ON attempts (point_id);
CREATE INDEX attempts_open  ON attempts (state) WHERE ended_at IS NULL;
CREATE TABLE results (
  point_id     TEXT PRIMARY KEY REFERENCES points (id),
  attempt_id   INTEGER REFERENCES attempts (id),
  result_json  TEXT NOT NULL,
  ingested_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TABLE metrics (
  point_id  TEXT NOT NULL REFERENCES points (id),
  name      TEXT NOT NULL,   -- dotted path in result.json, e.g. crater.rim_radius_m
  value     REAL,
  PRIMARY KEY (point_id, name)
);
CREATE TABLE series (
  point_id  TEXT NOT NULL REFERENCES points (id),
  name      TEXT NOT NULL,   -- e.g. energy.total_J, profile.z_surface_m
  idx       INTEGER NOT NULL,
  x         REAL,            -- time [s] or radius [m]
  value     REAL,
  PRIMARY KEY (point_id, name, idx)
);
CREATE TABLE slurm_jobs (
  id            INTEGER PRIMARY KEY,
  study_id      INTEGER NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
  job_id        TEXT,     -- NULL until sbatch has answered
  tag           TEXT NOT NULL UNIQUE,
  job_name      TEXT NOT NULL,
  tasks         INTEGER NOT NULL,
  list_file     TEXT NOT NULL,
  submitted_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
)SQL";

// 2: series stored compactly, one row per point and series: n samples of x and value as
// little-endian IEEE-754 doubles (8 n bytes each). The row-per-sample table of migration 1 stays
// for results ingested before; a new ingest of a point clears its rows there.
const char* const kMigration2 = R"SQL(
CREATE TABLE series_packed (
  point_id  TEXT NOT NULL REFERENCES points (id),
  name      TEXT NOT NULL,   -- e.g. energy.total_J, profile.z_surface_m
  n         INTEGER NOT NULL,
  x         BLOB NOT NULL,   -- time [s] or radius [m], n doubles
  value     BLOB NOT NULL,   -- n doubles
  PRIMARY KEY (point_id, name)
);
)SQL";

// 3: the views `sweep query` offers, in the file itself, so that any SQLite client (Python's
// sqlite3, pandas.read_sql) sees them: every study's points with their coordinates, and their
// metrics by name. `sweep query` narrows both to its own study (same columns).
const char* const kMigration3 = R"SQL(
CREATE VIEW study_points_v AS
  SELECT sp.study_id, p.*, sp.ordinal, sp.coords FROM points p JOIN study_points sp ON sp.point_id = p.id;
CREATE VIEW study_metrics AS
  SELECT sp.study_id, m.* FROM metrics m JOIN study_points sp ON sp.point_id = m.point_id;
)SQL";

}  // namespace

const std::vector<std::string>& migrations() {
  static const std::vector<std::string> m = {kMigration1, kMigration2, kMigration3};
  return m;
}

void migrate(Database& db) {
  const auto& m = migrations();
  const int have = db.schemaVersion();
  if (have > int(m.size()))
    throw DbError(db.path() + ": schema version " + std::to_string(have) + " is newer than this build (" +
                  std::to_string(m.size()) + "); use a newer sweep");
  for (int k = have; k < int(m.size()); ++k) {
    Transaction tx(db);
    db.exec(m[size_t(k)]);
    db.exec("PRAGMA user_version = " + std::to_string(k + 1));
    tx.commit();
  }
}

}  // namespace crater::db
