// Splits a byte stream into request lines (NDJSON) with a length limit: a
// line longer than the limit is refused once and skipped to its newline,
// never buffered whole, so a client cannot grow the session's memory.
#pragma once
#include <cstddef>
#include <deque>
#include <string>

namespace mien::live {

class LineReader {
 public:
  struct Line {
    std::string text;   // without the newline (and a \r before it)
    std::string error;  // set instead of text for a line that was too long
  };

  explicit LineReader(std::size_t limit) : limit_(limit) {}

  void feed(const char* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      if (c == '\n') {
        end_line();
        continue;
      }
      if (skipping_) continue;
      if (partial_.size() >= limit_) {
        lines_.push_back({{}, "a line of more than " + std::to_string(limit_) +
                                  " bytes without a newline; it was dropped up to its newline"});
        partial_.clear();
        skipping_ = true;
        continue;
      }
      partial_.push_back(c);
    }
  }
  // End of input: what is left is a last line without a newline.
  void finish() {
    if (!partial_.empty() && !skipping_) end_line();
    partial_.clear();
  }
  bool next(Line& out) {
    if (lines_.empty()) return false;
    out = std::move(lines_.front());
    lines_.pop_front();
    return true;
  }
  std::size_t buffered() const { return partial_.size(); }

 private:
  void end_line() {
    if (!skipping_) {
      if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
      lines_.push_back({std::move(partial_), {}});
    }
    partial_.clear();
    skipping_ = false;
  }

  std::size_t limit_;
  std::string partial_;
  bool skipping_ = false;
  std::deque<Line> lines_;
};

}  // namespace mien::live
