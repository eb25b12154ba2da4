#include "objscan/capture/recordings.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/capture/recording_folder.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/catalog.h"
#include "objscan/dataset/stats.h"
#include "objscan/io/frame_source.h"

namespace objscan::capture {

namespace fs = std::filesystem;

namespace {

// What follows "<name>" in the files of a recording.
constexpr std::string_view kOwnSuffixes[] = {
    "", ".zip", ".recording.json", ".intrinsic.json", ".reconstruction", ".reconstruction.log", ".catalog.log"};

std::vector<fs::path> files_of(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (std::string_view suffix : kOwnSuffixes)
    if (const fs::path p = dir / (name + std::string(suffix)); fs::exists(fs::symlink_status(p, ec))) out.push_back(p);
  return out;
}

bool exists_in(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  for (std::string_view suffix : kOwnSuffixes)
    if (fs::exists(dir / (name + std::string(suffix)), ec)) return true;
  return fs::exists(partial_path(dir, name), ec);
}

// Moves the files; undoes the moves done if one fails.
void move_files(const std::vector<std::pair<fs::path, fs::path>>& moves) {
  std::size_t done = 0;
  std::error_code ec;
  for (; done < moves.size(); ++done) {
    fs::rename(moves[done].first, moves[done].second, ec);
    if (ec) break;
  }
  if (!ec) return;
  const std::string why = ec.message();
  for (std::size_t i = done; i-- > 0;) fs::rename(moves[i].second, moves[i].first, ec);
  throw_for_file<IoError>(moves[done].first.string(), "cannot move to {}: {}", moves[done].second.string(), why);
}

std::uint64_t size_of(const fs::path& p) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return fs::file_size(p, ec);
  std::uint64_t total = 0;
  for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

std::string file_date(const fs::path& p) {
  std::error_code ec;
  const auto t = fs::last_write_time(p, ec);
  if (ec) return {};
  return utc_time_text(std::chrono::system_clock::to_time_t(std::chrono::file_clock::to_sys(t)));
}

std::string report_status(const fs::path& reconstruction) {
  try {
    return nlohmann::json::parse(read_file(reconstruction / "report.json")).value("status", std::string());
  } catch (const std::exception&) {
    return {};
  }
}

}  // namespace

RecordingStore::RecordingStore(fs::path folder) : folder_(std::move(folder)) {}

fs::path RecordingStore::trash_folder() const { return folder_ / std::string(kTrashFolder); }

std::vector<RecordingEntry> RecordingStore::list() const { return list_in(folder_); }
std::vector<RecordingEntry> RecordingStore::list_trash() const { return list_in(trash_folder()); }

std::vector<RecordingEntry> RecordingStore::list_in(const fs::path& dir) const {
  std::vector<RecordingEntry> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    std::string name;
    if (it->is_regular_file(ec) && file.ends_with(".zip") && file.front() != '.')
      name = file.substr(0, file.size() - 4);
    else if (it->is_directory(ec) && fs::is_regular_file(sidecar_path(dir, file), ec) && valid_recording_name(file))
      name = file;
    if (name.empty()) continue;
    RecordingEntry e;
    e.name = name;
    e.scan = it->path();
    e.size_bytes = size_of(e.scan);
    const fs::path sc = sidecar_path(dir, name);
    e.has_sidecar = fs::is_regular_file(sc, ec);
    try {
      if (e.has_sidecar) e.sidecar = read_sidecar(sc);
    } catch (const Error&) {
      e.has_sidecar = false;  // listed all the same, without what the sidecar would say
    }
    e.sidecar.name = name;
    e.date = e.has_sidecar && !e.sidecar.start_time.empty() ? e.sidecar.start_time : file_date(e.scan);
    const fs::path rec = dir / (name + ".reconstruction");
    if (fs::is_directory(rec, ec)) {
      e.reconstruction = rec;
      e.reconstruction_status = report_status(rec);
    }
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const RecordingEntry& a, const RecordingEntry& b) {
    return a.date != b.date ? a.date > b.date : a.name < b.name;
  });
  return out;
}

RecordingSidecar RecordingStore::sidecar_of(const std::string& name) const {
  const fs::path sc = sidecar_path(folder_, name);
  std::error_code ec;
  require(fs::exists(folder_ / (name + ".zip"), ec) || fs::is_directory(folder_ / name, ec),
          "{}: no recording named \"{}\"", folder_.string(), name);
  if (fs::is_regular_file(sc, ec)) return read_sidecar(sc);
  RecordingSidecar s;  // a zip without a sidecar gets one
  s.name = name;
  s.state = "complete";
  return s;
}

void RecordingStore::write(const RecordingSidecar& s) const { write_sidecar(sidecar_path(folder_, s.name), s); }

void RecordingStore::rename(const std::string& name, const std::string& new_name) {
  require(valid_recording_name(new_name), "recording name \"{}\": use letters, digits, '-', '_' and '.'", new_name);
  RecordingSidecar s = sidecar_of(name);
  if (new_name == name) return;
  require(!recording_name_taken(folder_, new_name), "{}: a recording named \"{}\" exists (here or in the trash)",
          folder_.string(), new_name);
  std::vector<std::pair<fs::path, fs::path>> moves;
  for (const fs::path& p : files_of(folder_, name))
    moves.emplace_back(p, folder_ / (new_name + p.filename().string().substr(name.size())));
  move_files(moves);
  s.name = new_name;
  write(s);
}

void RecordingStore::set_mark(const std::string& name, const std::string& mark) {
  require(valid_mark(mark), "mark \"{}\" must be good, bad or none", mark);
  RecordingSidecar s = sidecar_of(name);
  s.mark = mark;
  write(s);
}

void RecordingStore::set_mode(const std::string& name, const std::string& mode) {
  require(valid_mode(mode), "mode \"{}\" must be stationary, handheld or unknown", mode);
  RecordingSidecar s = sidecar_of(name);
  s.mode = mode;
  write(s);
}

void RecordingStore::set_category(const std::string& name, const std::string& category) {
  require(category.size() <= 100 && category.find_first_of("\n\r\t") == std::string::npos,
          "category \"{}\" must be one line of at most 100 characters", category);
  RecordingSidecar s = sidecar_of(name);
  s.category = category;
  write(s);
}

void RecordingStore::trash(const std::string& name) {
  sidecar_of(name);  // it exists
  std::error_code ec;
  fs::create_directories(trash_folder(), ec);
  if (ec) throw_for_file<IoError>(trash_folder().string(), "cannot create the trash folder: {}", ec.message());
  std::vector<std::pair<fs::path, fs::path>> moves;
  for (const fs::path& p : files_of(folder_, name)) moves.emplace_back(p, trash_folder() / p.filename());
  move_files(moves);
}

void RecordingStore::restore(const std::string& name) {
  const std::vector<fs::path> files = files_of(trash_folder(), name);
  require(!files.empty(), "{}: no recording named \"{}\" in the trash", trash_folder().string(), name);
  require(!exists_in(folder_, name), "{}: a recording named \"{}\" exists again; rename it first", folder_.string(),
          name);
  std::vector<std::pair<fs::path, fs::path>> moves;
  for (const fs::path& p : files) moves.emplace_back(p, folder_ / p.filename());
  move_files(moves);
}

ImageRgb8 RecordingStore::thumbnail(const RecordingEntry& entry, int width) const {
  ImageRgb8 out;
  try {
    io::SourceOptions o;
    o.compute_intensity = false;
    o.load_ground_truth = false;
    auto src = io::open_frame_source(entry.scan, o);
    RgbdFrame f;
    while (src->next(f) == io::FrameStatus::kBadFrame) {
    }
    if (f.color.empty()) return out;
    const int w = std::max(1, width), h = std::max(1, f.color.height() * w / f.color.width());
    out.resize(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) out(x, y) = f.color(x * f.color.width() / w, y * f.color.height() / h);
  } catch (const Error&) {
    out.resize(0, 0);
  }
  return out;
}

std::vector<std::string> catalog_categories(const fs::path& dataset_dir) {
  dataset::Catalog catalog = dataset::Catalog::open(dataset_dir);
  std::vector<std::string> out;
  for (const dataset::CategoryStats& c : dataset::compute_stats(catalog).by_category) out.push_back(c.name);
  return out;
}

}  // namespace objscan::capture
