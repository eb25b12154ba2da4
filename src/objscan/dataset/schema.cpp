#include "objscan/dataset/schema.h"

#include <array>
#include <string_view>

#include "objscan/core/error.h"

namespace objscan::dataset {

namespace {

// Migration i takes the schema from version i to version i + 1. Never edit a
// released migration: append a new one.
constexpr std::array<std::string_view, 4> kMigrations = {
    // v1: the catalog of scans and categories.
    R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE categories(name TEXT PRIMARY KEY) WITHOUT ROWID;
CREATE TABLE scans(
  id TEXT PRIMARY KEY,
  path TEXT,
  category TEXT REFERENCES categories(name),
  mode TEXT NOT NULL DEFAULT 'unknown' CHECK(mode IN ('stationary', 'handheld', 'unknown')),
  frames INTEGER,
  duration_s REAL,
  width INTEGER,
  height INTEGER,
  size_bytes INTEGER,
  content_hash TEXT,
  has_rgbd INTEGER NOT NULL DEFAULT 1,
  has_mesh INTEGER NOT NULL DEFAULT 0,
  source TEXT NOT NULL,
  added TEXT NOT NULL
) WITHOUT ROWID;
CREATE INDEX scans_category ON scans(category);
CREATE INDEX scans_hash ON scans(content_hash);
)sql",
    // v2: batch runs and their per-scan results.
    R"sql(
CREATE TABLE runs(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  pipeline TEXT NOT NULL,
  job_command TEXT NOT NULL,
  options TEXT NOT NULL,
  version TEXT NOT NULL,
  started TEXT NOT NULL,
  output_dir TEXT NOT NULL,
  slurm_jobs TEXT NOT NULL DEFAULT ''
);
CREATE TABLE results(
  run_id INTEGER NOT NULL REFERENCES runs(id),
  scan_id TEXT NOT NULL REFERENCES scans(id),
  status TEXT NOT NULL CHECK(status IN ('success', 'lost', 'failed', 'rejected')),
  lost_at INTEGER,
  reason TEXT NOT NULL DEFAULT '',
  metrics TEXT NOT NULL DEFAULT '{}',
  output_dir TEXT NOT NULL DEFAULT '',
  outputs TEXT NOT NULL DEFAULT '[]',
  exit_code INTEGER,
  started TEXT NOT NULL DEFAULT '',
  finished TEXT NOT NULL DEFAULT '',
  seconds REAL NOT NULL DEFAULT 0,
  attempt INTEGER NOT NULL DEFAULT 1,
  PRIMARY KEY(run_id, scan_id)
) WITHOUT ROWID;
CREATE INDEX results_run_status ON results(run_id, status);
)sql",
    // v3: screening outcomes.
    R"sql(
CREATE TABLE screening(
  scan_id TEXT PRIMARY KEY REFERENCES scans(id),
  passed INTEGER NOT NULL,
  reasons TEXT NOT NULL,
  measures TEXT NOT NULL,
  options TEXT NOT NULL,
  screened TEXT NOT NULL
) WITHOUT ROWID;
)sql",
    // v4: the inspection's verdict of each result (objscan inspect, run after each job).
    R"sql(
ALTER TABLE results ADD COLUMN verdict TEXT CHECK(verdict IN ('accept', 'reject'));
ALTER TABLE results ADD COLUMN score REAL;
ALTER TABLE results ADD COLUMN verdict_reasons TEXT NOT NULL DEFAULT '';
)sql",
};

}  // namespace

int latest_schema_version() { return static_cast<int>(kMigrations.size()); }

void migrate(sql::Db& db, int target) {
  const int latest = latest_schema_version();
  if (target < 0) target = latest;
  require(target <= latest, "schema version {} is unknown (latest is {})", target, latest);
  const auto current = db.query_int("PRAGMA user_version");
  if (current > latest)
    throw_for_file<FormatError>(db.file().string(),
                                "catalog schema version {} is newer than this objscan knows ({}); "
                                "use a newer objscan",
                                current, latest);
  for (int v = static_cast<int>(current); v < target; ++v) {
    sql::Transaction tx(db);
    db.exec(kMigrations[static_cast<std::size_t>(v)]);
    db.exec("PRAGMA user_version = " + std::to_string(v + 1));
    tx.commit();
  }
}

}  // namespace objscan::dataset
