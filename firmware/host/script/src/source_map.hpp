// Byte offsets in a script to positions (line, column in characters), and
// the checks on a script's bytes before it is parsed.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mien/script/script.hpp"

namespace mien::script {

class SourceMap {
 public:
  explicit SourceMap(const std::string& text);
  // Offsets past the end map to the end.
  Position at(std::size_t offset) const;
  Diagnostic error(std::size_t offset, std::string message) const { return {at(offset), std::move(message)}; }
  const std::string& text() const { return text_; }

 private:
  const std::string& text_;
  std::vector<std::size_t> line_starts_;
};

// The first byte that makes the file not text: NUL, a control character
// other than tab/newline/return, or invalid UTF-8.
std::optional<std::size_t> find_binary(const std::string& s);


// “ ” ‘ ’ (as copied from the paper's PDF) become straight quotes; every byte
// offset stays where it was.
void straighten_quotes(std::string& s);

}  // namespace mien::script
