// libFuzzer target for phones="MNEMONIC:MS ..." strings (firmware/host/speech/src/phones.cpp).
// Findings beyond the sanitizers': an error without a message or with an
// offset past the text; accepted segments that do not follow each other
// from 0, or a phoneme longer than the parser's bound (a minute).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mien/speech/phones.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = mien::speech::parse_phones(text);
  if (!r) {
    // Line 1, column 1 + the code-point offset: at most the byte count + 1.
    const auto& at = r.error().at;
    if (r.error().message.empty() || at.line != 1 || at.column < 1 || static_cast<std::size_t>(at.column) > size + 1)
      std::abort();
    return 0;
  }
  double at = 0;
  for (const auto& s : *r) {
    // Not end > start: a positive duration far below the running time's
    // resolution (h:80 @:1e-20) adds nothing; the speech plan drops such.
    if (!std::isfinite(s.end_s) || s.start_s != at || s.end_s < s.start_s) std::abort();
    if (s.end_s - s.start_s > 60.0 + 1e-6) std::abort();
    at = s.end_s;
  }
  return 0;
}
