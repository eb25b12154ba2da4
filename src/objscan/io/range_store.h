// A FileStore over byte ranges of one recording file (.klg, .sens): each
// frame's depth and colour are a named range ("frame 12 depth"), read with
// pread when the frame is decoded. Internal to io.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>

#include "objscan/core/error.h"
#include "objscan/io/binary_file.h"
#include "objscan/io/file_store.h"

namespace objscan::io::detail {

class RangeStore final : public FileStore {
 public:
  explicit RangeStore(std::shared_ptr<BinaryFile> file) : file_(std::move(file)), prefix_(file_->name() + ":") {}
  // Names `size` bytes at `offset`; returns the name.
  std::string add(std::string name, std::uint64_t offset, std::uint64_t size) {
    ranges_[name] = {offset, size};
    return name;
  }
  void read(const std::string& name, Bytes& out) override {
    const auto it = ranges_.find(name);
    if (it == ranges_.end()) throw_for_file<IoError>(describe(name), "no such part of the recording");
    file_->read_at(it->second.offset, it->second.size, out, name);
  }
  const std::string& prefix() const override { return prefix_; }

 private:
  struct Range {
    std::uint64_t offset, size;
  };
  std::shared_ptr<BinaryFile> file_;
  std::string prefix_;
  std::unordered_map<std::string, Range> ranges_;
};

}  // namespace objscan::io::detail
