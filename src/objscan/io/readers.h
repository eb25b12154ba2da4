// The layout readers behind open_frame_source (frame_source.h describes the
// layouts). Each lists a sequence's frames; SequenceSource decodes them.
// Internal to io; declared here so that tests can reach the pieces.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "objscan/io/frame_source.h"
#include "objscan/io/sequence.h"

namespace objscan::io::detail {

// Ground truth is read only if options.load_ground_truth.
Sequence read_redwood_zip(const std::filesystem::path& zip_path, const SourceOptions& options);
Sequence read_redwood_folder(const std::filesystem::path& folder, const SourceOptions& options);
Sequence read_tum(const std::filesystem::path& folder, const SourceOptions& options);
Sequence read_seven_scenes(const std::filesystem::path& folder, const SourceOptions& options);
Sequence read_open3d(const std::filesystem::path& folder, const SourceOptions& options);
// The recordings (one file each; frame_source.h describes them).
Sequence read_realsense_bag(const std::filesystem::path& bag, const SourceOptions& options);
Sequence read_klg(const std::filesystem::path& klg, const SourceOptions& options);
Sequence read_sens(const std::filesystem::path& sens, const SourceOptions& options);

// A .oni recording through OpenNI2's file playback (oni_reader.cpp; IoError
// saying so in a build without OpenNI2). options.frames applies as it reads.
std::unique_ptr<FrameSource> open_oni(const std::filesystem::path& file, const SourceOptions& options);

// A .oni recording through OpenNI2's file playback (oni_reader.cpp; IoError
// saying so in a build without OpenNI2). options.frames applies as it reads.
std::unique_ptr<FrameSource> open_oni(const std::filesystem::path& file, const SourceOptions& options);

// What a path looks like (cheap checks on names only).
bool is_zip_file(const std::filesystem::path& path);  // by the "PK" signature
bool looks_like_oni(const std::filesystem::path& file);  // by OpenNI's "NI10" file signature
bool is_rosbag_file(const std::filesystem::path& path);  // by the "#ROSBAG V" line (any version)
bool looks_like_tum(const std::filesystem::path& folder);
bool looks_like_seven_scenes(const std::filesystem::path& folder);
bool looks_like_redwood_folder(const std::filesystem::path& folder);
bool looks_like_open3d(const std::filesystem::path& folder);

// The names of the regular files directly in `folder`, sorted. IoError if unreadable.
std::vector<std::string> list_files(const std::filesystem::path& folder);

// TUM's associate.py: every pair (i, j) with |first[i] - second[j]| <
// max_difference_s, taken in order of increasing difference, each index
// used at most once; returned sorted by first. Inputs must be sorted.
std::vector<std::pair<std::size_t, std::size_t>> associate_timestamps(
    const std::vector<double>& first, const std::vector<double>& second, double max_difference_s);

}  // namespace objscan::io::detail
