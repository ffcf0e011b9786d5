#include "source_map.hpp"

#include <algorithm>

namespace mien::script {

SourceMap::SourceMap(const std::string& text) : text_(text) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(i + 1);
}

Position SourceMap::at(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const std::size_t line = static_cast<std::size_t>(it - line_starts_.begin());
  int column = 1;
  for (std::size_t i = line_starts_[line - 1]; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0u) != 0x80u) ++column;  // not a continuation byte
  return {static_cast<int>(line), column};
}

std::optional<std::size_t> find_binary(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return i;
      if (c == 0x7F) return i;
      ++i;
      continue;
    }
    std::size_t continuation = 0;
    if ((c & 0xE0u) == 0xC0u && c >= 0xC2u) continuation = 1;
    else if ((c & 0xF0u) == 0xE0u) continuation = 2;
    else if ((c & 0xF8u) == 0xF0u && c <= 0xF4u) continuation = 3;
    else return i;
    for (std::size_t k = 1; k <= continuation; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xC0u) != 0x80u) return i;
    }
    i += continuation + 1;
  }
  return std::nullopt;
}

// Each quote is three bytes; it becomes a straight quote padded with two
// spaces on the side outside the value.
void straighten_quotes(std::string& s) {
  static constexpr struct {
    const char* from;
    const char* to;
  } kMap[] = {{"\xE2\x80\x9C", "  \""}, {"\xE2\x80\x9D", "\"  "}, {"\xE2\x80\x98", "  '"}, {"\xE2\x80\x99", "'  "}};
  for (const auto& m : kMap) {
    for (std::size_t pos = s.find(m.from); pos != std::string::npos; pos = s.find(m.from, pos + 3))
      s.replace(pos, 3, m.to);
  }
}

}  // namespace mien::script
