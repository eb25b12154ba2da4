#include "objscan/dataset/check.h"

#include <algorithm>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/dataset/catalog.h"

namespace objscan::dataset {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kExamples = 5;

// The rows of a check pragma ("ok" alone when there is nothing to report).
std::vector<std::string> pragma_rows(sql::Db& db, const std::string& pragma) {
  std::vector<std::string> rows;
  sql::Stmt st(db, pragma);
  while (st.step()) {
    // One row may hold several lines, under a "*** in database main ***" heading.
    std::string text = st.is_null(0) ? std::string() : st.text(0);
    for (std::size_t start = 0; start <= text.size();) {
      const std::size_t nl = std::min(text.find('\n', start), text.size());
      std::string line = text.substr(start, nl - start);
      if (!line.empty() && line.rfind("***", 0) != 0) rows.push_back(std::move(line));
      start = nl + 1;
    }
  }
  return rows;
}

fs::path catalog_file(const fs::path& dir_or_file) {
  std::error_code ec;
  const fs::path file = fs::is_directory(dir_or_file, ec) ? dir_or_file / kCatalogFileName : dir_or_file;
  if (!fs::exists(file, ec)) throw_for_file<IoError>(file.string(), "no catalog here");
  return file;
}

void check_records(Catalog& c, CatalogCheck& out) {
  out.schema_version = c.schema_version();
  std::error_code ec;
  for (const ScanRecord& s : c.scans({})) {
    ++out.scans;
    if (!s.path) continue;
    ++out.scans_with_data;
    if (fs::exists(*s.path, ec)) continue;
    ++out.scans_data_missing;
    if (out.examples.size() < kExamples) out.examples.push_back(fmt::format("scan {}: {} is gone", s.id, *s.path));
  }
  for (const RunRecord& run : c.runs())
    for (const auto& [id, r] : c.results(run.id)) {
      ++out.results;
      if (r.output_dir.empty() || fs::exists(r.output_dir, ec)) continue;
      ++out.results_folder_missing;
      if (out.examples.size() < kExamples)
        out.examples.push_back(fmt::format("run {}, scan {}: {} is gone", run.name, id, r.output_dir));
    }
}

}  // namespace

std::vector<std::string> sqlite_damage(sql::Db& db, bool quick, int max_messages) {
  try {
    auto rows = pragma_rows(db, fmt::format("PRAGMA {}({})", quick ? "quick_check" : "integrity_check", max_messages));
    if (rows.size() == 1 && rows[0] == "ok") rows.clear();
    if (!quick && rows.empty()) {
      sql::Stmt fk(db, "PRAGMA foreign_key_check");
      while (fk.step() && static_cast<int>(rows.size()) < max_messages)
        rows.push_back(
            fmt::format("row {} of table {} refers to a missing row of {}", fk.i64(1), fk.text(0), fk.text(2)));
    }
    return rows;
  } catch (const Error& e) {
    return {e.what()};  // so damaged that SQLite cannot read it (e.g. "database disk image is malformed")
  }
}

CatalogCheck check_catalog(const fs::path& dir_or_file) {
  CatalogCheck out;
  out.file = catalog_file(dir_or_file);
  {
    sql::Db db(out.file, /*create=*/false);
    // The quick check names the pages (the full one may stop at the first malformed one).
    out.damage = sqlite_damage(db, /*quick=*/true);
    if (out.damage.empty()) out.damage = sqlite_damage(db, /*quick=*/false);
  }
  if (!out.sound()) return out;
  Catalog c = Catalog::open(out.file);
  check_records(c, out);
  return out;
}

}  // namespace objscan::dataset
