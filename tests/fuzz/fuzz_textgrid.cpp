// libFuzzer target for the Praat TextGrid reader (firmware/host/speech/src/textgrid.cpp):
// any bytes (long or short text format, UTF-8 or UTF-16) give phones or an
// error, never a crash. Findings beyond the sanitizers': an error without a
// line or message; accepted segments that are not finite, ordered intervals.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mien/speech/textgrid.hpp"

namespace {

void check(const mien::Expected<mien::speech::TextGridPhones>& r) {
  if (!r) {
    if (r.error().message.empty() || (r.error().at.line < 1 && !r.error().in_request)) std::abort();
    return;
  }
  for (const auto& s : r->segments)
    if (!std::isfinite(s.start_s) || !std::isfinite(s.end_s) || s.end_s < s.start_s) std::abort();
  for (std::size_t i = 1; i < r->segments.size(); ++i)
    if (r->segments[i].start_s < r->segments[i - 1].start_s) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check(mien::speech::parse_textgrid(text));
  mien::speech::TextGridOptions named;  // a tier asked for by name (PHONEME tier=)
  named.tier = "phones";
  check(mien::speech::parse_textgrid(text, named));
  return 0;
}
