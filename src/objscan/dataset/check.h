// `objscan dataset check`: is a catalog sound, and does it still match the
// files it describes? SQLite's own checks (PRAGMA integrity_check: every
// page, index and constraint; foreign_key_check) find a damaged file, e.g.
// one cut short by a full disk or overwritten in part; then the records
// against the disk: scans whose data is gone, results whose folder is gone.
// Catalog::open runs the quick form (PRAGMA quick_check) on every open, so
// that a damaged catalog is refused at once with a pointer here.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "objscan/dataset/sqlite.h"

namespace objscan::dataset {

struct CatalogCheck {
  std::filesystem::path file;       // the catalog file checked
  std::vector<std::string> damage;  // SQLite's findings (empty: the file is sound)
  int schema_version = 0;
  std::size_t scans = 0, scans_with_data = 0, scans_data_missing = 0;
  std::size_t results = 0, results_folder_missing = 0;
  std::vector<std::string> examples;  // the first few missing scans and folders
  bool sound() const { return damage.empty(); }
};

// Checks the catalog of a dataset folder (or a catalog file). Throws
// IoError if there is none; a damaged file is reported, not thrown.
CatalogCheck check_catalog(const std::filesystem::path& dir_or_file);

// SQLite's findings on an open database, at most max_messages of them
// (quick: PRAGMA quick_check, which skips the index contents and foreign keys).
std::vector<std::string> sqlite_damage(sql::Db& db, bool quick, int max_messages = 20);

}  // namespace objscan::dataset
