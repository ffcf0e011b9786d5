// The file backend: frames as CSV text or as one FNV-1a hash, on a stdio
// stream (stdout for the CLI). Hosted only.
#pragma once
#include <cstdio>
#include <string>

#include "mien/engine/frame_hash.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::hal {

// Header `tick,time,<40 canonical names>`, then one row per frame; time in
// seconds (tick / tick_hz) and values with 6 decimals, formatted from the
// integers so every architecture prints the same bytes.
class CsvFrameSink final : public FrameSink {
 public:
  CsvFrameSink(std::FILE* out, unsigned tick_hz) : out_(out), tick_hz_(tick_hz) {}
  bool write_header();
  bool write(const Frame& frame) override;

 private:
  std::FILE* out_;
  unsigned tick_hz_;
};

class HashFrameSink final : public FrameSink {
 public:
  bool write(const Frame& frame) override {
    hasher_.add(frame);
    return true;
  }
  std::uint64_t value() const { return hasher_.value(); }

 private:
  FrameHasher hasher_;
};

// "0x" + 16 lower-case hex digits.
std::string format_hash(std::uint64_t h);

}  // namespace mien::hal
