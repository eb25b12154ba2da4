#include "objscan/dataset/catalog.h"

#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "objscan/dataset/check.h"
#include "objscan/dataset/schema.h"
#include "objscan/dataset/util.h"

namespace objscan::dataset {

namespace fs = std::filesystem;

namespace {

void configure(sql::Db& db) {
  db.exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;");
}

// The first statement that reads the file: a non-SQLite file fails here.
void check_identity(sql::Db& db) {
  const auto app = db.query_int("PRAGMA application_id");
  if (app != kCatalogApplicationId)
    throw_for_file<FormatError>(db.file().string(),
                                "is an SQLite database but not an objscan catalog "
                                "(application_id {:#x})",
                                app);
}

[[noreturn]] void throw_damaged(const fs::path& file, const std::string& finding) {
  throw_for_file<FormatError>(file.string(),
                              "the catalog is damaged (SQLite: {}); `objscan dataset check -d {}` lists what is "
                              "wrong; restore the file from a copy",
                              finding, file.parent_path().string());
}

constexpr const char* kScanColumns =
    "id, path, category, mode, frames, duration_s, width, height, size_bytes, content_hash, "
    "has_rgbd, has_mesh, source, added";

ScanRecord read_scan(const sql::Stmt& st) {
  ScanRecord s;
  s.id = st.text(0);
  s.path = st.opt_text(1);
  s.category = st.opt_text(2);
  s.mode = parse_mode(st.text(3));
  s.frames = st.opt_i64(4);
  s.duration_s = st.opt_f64(5);
  if (auto w = st.opt_i64(6)) s.width = static_cast<int>(*w);
  if (auto h = st.opt_i64(7)) s.height = static_cast<int>(*h);
  s.size_bytes = st.opt_i64(8);
  s.content_hash = st.opt_text(9);
  s.has_rgbd = st.i64(10) != 0;
  s.has_mesh = st.i64(11) != 0;
  s.source = st.text(12);
  s.added = st.text(13);
  return s;
}

std::string placeholders(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += i ? ",?" : "?";
  return s;
}

constexpr const char* kRunColumns =
    "id, name, pipeline, job_command, options, version, started, output_dir, slurm_jobs";

RunRecord read_run(const sql::Stmt& st) {
  return RunRecord{st.i64(0),  st.text(1), st.text(2), st.text(3), st.text(4),
                   st.text(5), st.text(6), st.text(7), st.text(8)};
}

}  // namespace

Catalog::Catalog(fs::path dir, sql::Db db) : dir_(std::move(dir)), db_(std::move(db)) {}

Catalog Catalog::create(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_for_file<IoError>(dir.string(), "cannot create folder: {}", ec.message());
  const fs::path file = dir / kCatalogFileName;
  if (fs::exists(file)) return open(dir);
  sql::Db db(file, /*create=*/true);
  configure(db);
  db.exec("PRAGMA application_id = " + std::to_string(kCatalogApplicationId));
  migrate(db);
  Catalog c(fs::absolute(dir), std::move(db));
  sql::Stmt st(c.db_, "INSERT INTO meta(key, value) VALUES('created', ?)");
  st.bind(1, utc_now()).run();
  return c;
}

Catalog Catalog::open(const fs::path& dir_or_file) {
  std::error_code ec;
  const bool is_dir = fs::is_directory(dir_or_file, ec);
  const fs::path file = is_dir ? dir_or_file / kCatalogFileName : dir_or_file;
  if (!fs::exists(file, ec)) {
    if (is_dir)
      throw_for_file<IoError>(dir_or_file.string(),
                              "no catalog here (no {}); create one with `objscan dataset init {}`",
                              kCatalogFileName, dir_or_file.string());
    throw_for_file<IoError>(file.string(), "no such dataset folder or catalog file");
  }
  sql::Db db(file, /*create=*/false);
  try {
    check_identity(db);
  } catch (const FormatError& e) {
    if (std::string(e.what()).find("objscan catalog") != std::string::npos) throw;
    if (std::string(e.what()).find("malformed") != std::string::npos) throw_damaged(file, e.what());
    throw_for_file<FormatError>(file.string(), "not an objscan catalog (not an SQLite database)");
  }
  // A damaged file (cut short, partly overwritten) is refused before anything reads or writes it.
  if (const auto damage = sqlite_damage(db, /*quick=*/true, 3); !damage.empty()) throw_damaged(file, damage.front());
  configure(db);
  migrate(db);
  return Catalog(fs::absolute(file).parent_path(), std::move(db));
}

int Catalog::schema_version() { return static_cast<int>(db_.query_int("PRAGMA user_version")); }

// ---- scans and categories ----

void Catalog::put_scan(const ScanRecord& s) {
  if (s.category) require_category(*s.category);
  sql::Stmt st(db_, R"(
INSERT INTO scans(id, path, category, mode, frames, duration_s, width, height, size_bytes,
                  content_hash, has_rgbd, has_mesh, source, added)
VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?)
ON CONFLICT(id) DO UPDATE SET path = excluded.path, category = excluded.category,
  mode = excluded.mode, frames = excluded.frames, duration_s = excluded.duration_s,
  width = excluded.width, height = excluded.height, size_bytes = excluded.size_bytes,
  content_hash = excluded.content_hash, has_rgbd = excluded.has_rgbd,
  has_mesh = excluded.has_mesh, source = excluded.source)");
  st.bind(1, s.id).bind(2, s.path).bind(3, s.category).bind(4, to_string(s.mode));
  st.bind(5, s.frames).bind(6, s.duration_s);
  st.bind(7, s.width).bind(8, s.height).bind(9, s.size_bytes).bind(10, s.content_hash);
  st.bind(11, s.has_rgbd ? 1 : 0).bind(12, s.has_mesh ? 1 : 0).bind(13, s.source);
  st.bind(14, s.added.empty() ? utc_now() : s.added);
  st.run();
}

std::optional<ScanRecord> Catalog::find_scan(const std::string& id) {
  sql::Stmt st(db_, std::string("SELECT ") + kScanColumns + " FROM scans WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_scan(st);
}

void Catalog::add_category(const std::string& name) {
  require(!name.empty(), "a category name must not be empty");
  sql::Stmt st(db_, "INSERT OR IGNORE INTO categories(name) VALUES(?)");
  st.bind(1, name).run();
}

bool Catalog::has_category(const std::string& name) {
  sql::Stmt st(db_, "SELECT 1 FROM categories WHERE name = ?");
  st.bind(1, name);
  return st.step();
}

void Catalog::require_category(const std::string& name) {
  if (!has_category(name))
    throw InvalidArgument(fmt::format(
        "{}: no category '{}' in this catalog (see `objscan dataset stats`, or add it with "
        "`objscan dataset add --category`)",
        file().string(), name));
}

std::vector<ScanRecord> Catalog::scans(const ScanFilter& f) {
  f.check();
  for (const auto& c : f.categories) require_category(c);
  std::string sql = std::string("SELECT ") + kScanColumns + " FROM scans s WHERE 1";
  if (!f.categories.empty())
    sql += " AND s.category IN (" + placeholders(f.categories.size()) + ")";
  if (!f.ids.empty()) sql += " AND s.id IN (" + placeholders(f.ids.size()) + ")";
  if (f.rgbd_only) sql += " AND s.has_rgbd";
  if (f.local_only) sql += " AND s.path IS NOT NULL";
  std::optional<RunRecord> run;
  if (f.status) {
    run = require_run(f.run.value_or(""));
    if (*f.status == "pending")
      sql += " AND NOT EXISTS (SELECT 1 FROM results r WHERE r.run_id = ? AND r.scan_id = s.id)";
    else
      sql += " AND EXISTS (SELECT 1 FROM results r WHERE r.run_id = ? AND r.scan_id = s.id "
             "AND r.status = ?)";
  }
  sql += " ORDER BY s.id";
  sql::Stmt st(db_, sql);
  int i = 1;
  for (const auto& c : f.categories) st.bind(i++, c);
  for (const auto& id : f.ids) st.bind(i++, id);
  if (run) {
    st.bind(i++, run->id);
    if (*f.status != "pending") st.bind(i++, *f.status);
  }
  std::vector<ScanRecord> out;
  while (st.step()) out.push_back(read_scan(st));
  for (const auto& id : f.ids)
    if (!find_scan(id)) throw InvalidArgument(fmt::format("{}: no scan '{}' in this catalog",
                                                          file().string(), id));
  return out;
}

// ---- runs and results ----

RunRecord Catalog::open_run(const RunRecord& r) {
  require(!r.name.empty(), "a run needs a name");
  if (auto existing = find_run(r.name)) return *existing;
  sql::Stmt st(db_,
               "INSERT INTO runs(name, pipeline, job_command, options, version, started, "
               "output_dir, slurm_jobs) VALUES(?,?,?,?,?,?,?,?)");
  st.bind(1, r.name).bind(2, r.pipeline).bind(3, r.job_command).bind(4, r.options_json);
  st.bind(5, r.version).bind(6, r.started.empty() ? utc_now() : r.started);
  st.bind(7, r.output_dir).bind(8, r.slurm_jobs).run();
  return *find_run(r.name);
}

std::optional<RunRecord> Catalog::find_run(const std::string& name) {
  sql::Stmt st(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE name = ?");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

RunRecord Catalog::require_run(const std::string& name) {
  if (name.empty()) {
    sql::Stmt st(db_, std::string("SELECT ") + kRunColumns + " FROM runs ORDER BY id DESC LIMIT 1");
    if (!st.step())
      throw InvalidArgument(fmt::format("{}: no batch run yet (start one with `objscan dataset batch`)",
                                        file().string()));
    return read_run(st);
  }
  if (auto r = find_run(name)) return *r;
  throw InvalidArgument(fmt::format("{}: no run named '{}'", file().string(), name));
}

std::vector<RunRecord> Catalog::runs() {
  sql::Stmt st(db_, std::string("SELECT ") + kRunColumns + " FROM runs ORDER BY id");
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

void Catalog::set_slurm_jobs(std::int64_t run_id, const std::string& jobs) {
  sql::Stmt st(db_, "UPDATE runs SET slurm_jobs = ? WHERE id = ?");
  st.bind(1, jobs).bind(2, run_id).run();
}

void Catalog::record_result(const ResultRecord& r) {
  sql::Transaction tx(db_);
  sql::Stmt st(db_, R"(
INSERT INTO results(run_id, scan_id, status, lost_at, reason, metrics, output_dir, outputs,
                    exit_code, started, finished, seconds, attempt, verdict, score, verdict_reasons)
VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)
ON CONFLICT(run_id, scan_id) DO UPDATE SET status = excluded.status,
  lost_at = excluded.lost_at, reason = excluded.reason, metrics = excluded.metrics,
  output_dir = excluded.output_dir, outputs = excluded.outputs, exit_code = excluded.exit_code,
  started = excluded.started, finished = excluded.finished, seconds = excluded.seconds,
  verdict = excluded.verdict, score = excluded.score, verdict_reasons = excluded.verdict_reasons,
  attempt = results.attempt + 1)");
  st.bind(1, r.run_id).bind(2, r.scan_id).bind(3, to_string(r.status)).bind(4, r.lost_at);
  st.bind(5, r.reason).bind(6, r.metrics_json).bind(7, r.output_dir).bind(8, r.outputs_json);
  st.bind(9, r.exit_code).bind(10, r.started).bind(11, r.finished).bind(12, r.seconds);
  st.bind(13, r.attempt).bind(14, r.verdict).bind(15, r.score).bind(16, r.verdict_reasons).run();
  tx.commit();
}

std::map<std::string, ResultRecord> Catalog::results(std::int64_t run_id) {
  sql::Stmt st(db_,
               "SELECT scan_id, status, lost_at, reason, metrics, output_dir, outputs, exit_code, "
               "started, finished, seconds, attempt, verdict, score, verdict_reasons FROM results WHERE run_id = ?");
  st.bind(1, run_id);
  std::map<std::string, ResultRecord> out;
  while (st.step()) {
    ResultRecord r;
    r.run_id = run_id;
    r.scan_id = st.text(0);
    r.status = parse_status(st.text(1));
    r.lost_at = st.opt_i64(2);
    r.reason = st.text(3);
    r.metrics_json = st.text(4);
    r.output_dir = st.text(5);
    r.outputs_json = st.text(6);
    if (auto e = st.opt_i64(7)) r.exit_code = static_cast<int>(*e);
    r.started = st.text(8);
    r.finished = st.text(9);
    r.seconds = st.f64(10);
    r.attempt = static_cast<int>(st.i64(11));
    r.verdict = st.opt_text(12);
    r.score = st.opt_f64(13);
    r.verdict_reasons = st.text(14);
    out.emplace(r.scan_id, std::move(r));
  }
  return out;
}

// ---- screening ----

void Catalog::record_screening(std::span<const ScreenRecord> records) {
  sql::Transaction tx(db_);
  sql::Stmt st(db_,
               "INSERT OR REPLACE INTO screening(scan_id, passed, reasons, measures, options, "
               "screened) VALUES(?,?,?,?,?,?)");
  for (const auto& r : records) {
    st.bind(1, r.scan_id).bind(2, r.passed ? 1 : 0).bind(3, nlohmann::json(r.reasons).dump());
    st.bind(4, r.measures_json).bind(5, r.options_json);
    st.bind(6, r.screened.empty() ? utc_now() : r.screened).run();
  }
  tx.commit();
}

std::map<std::string, ScreenRecord> Catalog::screening() {
  sql::Stmt st(db_, "SELECT scan_id, passed, reasons, measures, options, screened FROM screening");
  std::map<std::string, ScreenRecord> out;
  while (st.step()) {
    ScreenRecord r;
    r.scan_id = st.text(0);
    r.passed = st.i64(1) != 0;
    r.reasons = nlohmann::json::parse(st.text(2)).get<std::vector<std::string>>();
    r.measures_json = st.text(3);
    r.options_json = st.text(4);
    r.screened = st.text(5);
    out.emplace(r.scan_id, std::move(r));
  }
  return out;
}

}  // namespace objscan::dataset
