// A fragment's files in outdir/fragments (stage 1 outputs, read back on resume):
//   fragment_%03d.ply        its cloud (points, normals, colours; binary PLY)
//   fragment_%03d.json       its optimised pose graph (posegraph JSON)
//   fragment_%03d.meta.json  frames, loss, statistics and the digest of the
//                            input and options that made it; written last,
//                            so a fragment is complete iff its meta exists.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "objscan/hifi/fragment.h"

namespace objscan::hifi {

std::filesystem::path fragment_file(const std::filesystem::path& outdir, int id, const char* suffix);

// Writes the three files atomically (meta last). reached_end: the fragment
// took the scan's last frame.
void write_fragment(const std::filesystem::path& outdir, const Fragment& f, bool reached_end,
                    const std::string& digest);

struct StoredFragment {
  Fragment fragment;
  bool reached_end = false;
};
// The fragment if its three files exist, its meta's digest is `digest` and
// all parse; nullopt otherwise (it is then made again).
std::optional<StoredFragment> read_fragment(const std::filesystem::path& outdir, int id, const std::string& digest);

// Removes the files of fragments id, id + 1, ... (stale outputs of an earlier run).
void remove_fragments_from(const std::filesystem::path& outdir, int id);

// The fragment's summary for report.json.
nlohmann::json fragment_json(const Fragment& f);

}  // namespace objscan::hifi
