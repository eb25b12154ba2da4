#include "objscan/capture/recording_folder.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/redwood_format.h"
#include "objscan/io/redwood_writer.h"

namespace objscan::capture {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLockFile = ".lock";

// The suffixes of a recording's files beside it.
constexpr std::string_view kSuffixes[] = {"", ".zip", ".partial", ".recording.json", ".intrinsic.json"};

// The first and last bytes of a file say whether it was written to its end.
bool looks_whole(const fs::path& file, bool png) {
  std::ifstream in(file, std::ios::binary);
  unsigned char head[8] = {}, tail[12] = {};
  if (!in.read(reinterpret_cast<char*>(head), 8)) return false;
  in.seekg(-12, std::ios::end);
  if (!in.read(reinterpret_cast<char*>(tail), 12)) return false;
  if (png)  // signature; the IEND chunk: length 0, "IEND", CRC
    return head[0] == 0x89 && head[1] == 'P' && head[2] == 'N' && head[3] == 'G' &&
           std::memcmp(tail + 4, "IEND", 4) == 0;
  return head[0] == 0xFF && head[1] == 0xD8 && tail[10] == 0xFF && tail[11] == 0xD9;  // SOI ... EOI
}

bool decodes(const fs::path& color, const fs::path& depth) {
  try {
    io::Bytes bytes;
    ImageRgb8 rgb;
    ImageU16 d;
    io::read_file_bytes(color, bytes);
    io::decode_jpeg_rgb(bytes, rgb, color.string());
    io::read_file_bytes(depth, bytes);
    io::decode_png_u16(bytes, d, depth.string());
    return rgb.width() == d.width() && rgb.height() == d.height();
  } catch (const Error&) {
    return false;
  }
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

struct FramePair {
  std::string color, depth;  // file names, empty if missing
};

}  // namespace

fs::path partial_path(const fs::path& folder, std::string_view name) {
  return folder / (std::string(name) + std::string(kPartialSuffix));
}

bool valid_recording_name(std::string_view name) {
  if (name.empty() || name.size() > 100 || name.front() == '.' || name.ends_with(kPartialSuffix)) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return name != kTrashFolder;
}

bool recording_name_taken(const fs::path& folder, std::string_view name) {
  std::error_code ec;
  for (const fs::path& dir : {folder, folder / std::string(kTrashFolder)})
    for (std::string_view suffix : kSuffixes)
      if (fs::exists(dir / (std::string(name) + std::string(suffix)), ec)) return true;
  return false;
}

std::string unique_recording_name(const fs::path& folder, const std::string& base) {
  if (!recording_name_taken(folder, base)) return base;
  for (int i = 2;; ++i)
    if (const std::string n = fmt::format("{}-{}", base, i); !recording_name_taken(folder, n)) return n;
}

std::string timestamped_name() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char buf[32];
  std::strftime(buf, sizeof(buf), "scan-%Y%m%d-%H%M%S", &local);
  return buf;
}

std::optional<RecordingLock> RecordingLock::try_lock(const fs::path& partial) {
  const fs::path file = partial / kLockFile;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw_for_file<IoError>(file.string(), "cannot open the lock file: {}", std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return RecordingLock(fd);
}

RecordingLock::~RecordingLock() {
  if (fd_ >= 0) ::close(fd_);
}

RecordingLock create_partial(const fs::path& folder, std::string_view name) {
  require(valid_recording_name(name), "recording name \"{}\": use letters, digits, '-', '_', '.'", name);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw_for_file<IoError>(folder.string(), "cannot create the recordings folder: {}", ec.message());
  const fs::path final_path = partial_path(folder, name);
  const fs::path tmp = folder / fmt::format(".{}.partial.tmp-{}", name, ::getpid());
  fs::remove_all(tmp, ec);
  if (!fs::create_directories(tmp / "rgb", ec) || !fs::create_directories(tmp / "depth", ec))
    throw_for_file<IoError>(folder.string(), "cannot create {}: {}", tmp.string(), ec.message());
  std::optional<RecordingLock> lock = RecordingLock::try_lock(tmp);
  if (!lock) throw_for_file<IoError>(tmp.string(), "cannot lock the new recording");
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, final_path.c_str(), RENAME_NOREPLACE) != 0) {
    const int e = errno;
    fs::remove_all(tmp, ec);
    if (e == EEXIST) throw InvalidArgument(fmt::format("{}: a recording of that name exists", final_path.string()));
    throw_for_file<IoError>(final_path.string(), "cannot create the recording: {}", std::strerror(e));
  }
  return std::move(*lock);
}

FrameFiles complete_frames(const fs::path& partial, bool remove_torn, int decode_last) {
  std::map<std::int64_t, FramePair> frames;
  for (const char* kind : {"rgb", "depth"}) {
    std::error_code ec;
    for (fs::directory_iterator it(partial / kind, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      if (is_temporary_file(file)) {
        if (remove_torn) remove_quietly(it->path());
        continue;
      }
      const auto name = io::parse_redwood_name(file);
      if (!name) continue;
      (std::strcmp(kind, "rgb") == 0 ? frames[name->frame].color : frames[name->frame].depth) = file;
    }
    if (ec) throw_for_file<IoError>((partial / kind).string(), "cannot list: {}", ec.message());
  }
  FrameFiles out;
  std::vector<std::int64_t> kept;
  const auto drop = [&](const FramePair& p) {
    ++out.torn;
    if (!remove_torn) return;
    if (!p.color.empty()) remove_quietly(partial / "rgb" / p.color);
    if (!p.depth.empty()) remove_quietly(partial / "depth" / p.depth);
  };
  for (const auto& [number, p] : frames) {
    const bool whole = !p.color.empty() && !p.depth.empty() && p.color.ends_with(".jpg") &&
                       p.color.substr(0, p.color.size() - 4) == p.depth.substr(0, p.depth.size() - 4) &&
                       looks_whole(partial / "rgb" / p.color, false) && looks_whole(partial / "depth" / p.depth, true);
    if (whole)
      kept.push_back(number);
    else
      drop(p);
  }
  // A crash can leave a file whose end looks right but whose middle does not.
  for (std::size_t k = kept.size() > static_cast<std::size_t>(decode_last) ? kept.size() - decode_last : 0;
       k < kept.size(); ++k) {
    const FramePair& p = frames[kept[k]];
    if (decodes(partial / "rgb" / p.color, partial / "depth" / p.depth)) continue;
    drop(p);
    kept[k] = -1;
  }
  for (std::int64_t number : kept) {
    if (number < 0) continue;
    const FramePair& p = frames[number];
    const std::string base = p.depth.substr(0, p.depth.size() - 4);
    const auto name = io::parse_redwood_name(p.depth);
    if (out.names.empty()) {
      out.first_frame = name->frame;
      out.first_timestamp_us = name->timestamp_us;
    }
    out.last_frame = name->frame;
    out.last_timestamp_us = name->timestamp_us;
    std::error_code ec;
    out.bytes += fs::file_size(partial / "rgb" / p.color, ec) + fs::file_size(partial / "depth" / p.depth, ec);
    out.names.push_back(base);
  }
  return out;
}

fs::path finish_recording(const fs::path& folder, RecordingSidecar& sidecar, const FrameFiles& frames,
                          const RecorderHooks& hooks, std::uint64_t reserve_bytes) {
  const fs::path partial = partial_path(folder, sidecar.name);
  sidecar.frames = static_cast<std::int64_t>(frames.names.size());
  sidecar.first_frame = frames.first_frame;
  sidecar.last_frame = frames.last_frame;
  sidecar.first_timestamp_us = frames.first_timestamp_us;
  sidecar.last_timestamp_us = frames.last_timestamp_us;
  sidecar.bytes = frames.bytes;
  std::error_code ec;
  if (frames.names.empty()) {  // nothing to keep
    fs::remove_all(partial, ec);
    remove_quietly(sidecar_path(folder, sidecar.name));
    remove_quietly(folder / (sidecar.name + ".intrinsic.json"));
    return {};
  }
  if (sidecar.layout == "zip") {
    const std::uint64_t free = hooks.free_bytes ? hooks.free_bytes(folder) : free_bytes(folder);
    if (free < frames.bytes + reserve_bytes) {
      sidecar.layout = "folder";
      sidecar.stop_detail += fmt::format("{}kept as a folder: {} MB free, a zip needs {} MB more",
                                         sidecar.stop_detail.empty() ? "" : "; ", free >> 20, frames.bytes >> 20);
    }
  }
  write_sidecar(sidecar_path(folder, sidecar.name), sidecar, hooks.write_file);
  if (sidecar.layout == "zip") {
    const fs::path zip = folder / (sidecar.name + ".zip");
    io::write_redwood_zip(zip, partial, frames.names);
    fs::remove_all(partial, ec);
    return zip;
  }
  const fs::path out = folder / sidecar.name;
  remove_quietly(partial / kLockFile);
  fs::rename(partial, out, ec);
  if (ec)
    throw_for_file<IoError>(partial.string(), "cannot rename the recording to {}: {}", out.string(), ec.message());
  return out;
}

}  // namespace objscan::capture
