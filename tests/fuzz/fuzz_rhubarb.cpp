// libFuzzer target for Rhubarb Lip Sync's mouth cues (firmware/host/speech/src/rhubarb.cpp):
// every input is read as JSON and as TSV. Findings beyond the sanitizers': an
// error without a line or message; accepted cues that are not finite,
// ordered intervals.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mien/speech/rhubarb.hpp"

namespace {

void check(const mien::Expected<std::vector<mien::speech::Segment>>& r) {
  if (!r) {
    if (r.error().message.empty() || r.error().at.line < 1) std::abort();
    return;
  }
  for (const auto& s : *r)
    if (!std::isfinite(s.start_s) || !std::isfinite(s.end_s) || s.end_s < s.start_s) std::abort();
  for (std::size_t i = 1; i < r->size(); ++i)
    if ((*r)[i].start_s < (*r)[i - 1].start_s) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check(mien::speech::parse_rhubarb(text, mien::speech::RhubarbFormat::json));
  check(mien::speech::parse_rhubarb(text, mien::speech::RhubarbFormat::tsv));
  return 0;
}
