#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mien/speech/phones.hpp"
#include "utf8.hpp"

namespace mien::speech {

namespace {

// The longest phoneme or pause: a minute. Longer is a typo or seconds read as
// milliseconds, and durations near 10^16 ms would swallow the ones after them
// in the running sum (t_ms + 60 == t_ms): segments of no length.
constexpr double kMaxPhoneMs = 60000.0;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// At line 1 of the phones string, column = 1 + the code-point offset.
Diagnostic error_at(std::string_view text, std::size_t byte_offset, std::string message) {
  return Diagnostic{{1, 1 + static_cast<int>(detail::code_point_offset(text, byte_offset))}, std::move(message)};
}

}  // namespace

Expected<std::vector<Segment>> parse_phones(std::string_view text) {
  std::vector<Segment> out;
  std::vector<PhoneKind> kinds;
  double t_ms = 0.0;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size()) break;
    const std::size_t item_start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    const std::string_view item = text.substr(item_start, i - item_start);

    const std::size_t colon = item.rfind(':');
    if (colon == std::string_view::npos) {
      return error_at(text, item_start,
                      "expected PHONEME:MILLISECONDS, got '" + std::string(item) + "'");
    }
    std::string_view name = item.substr(0, colon);
    const std::string_view dur = item.substr(colon + 1);
    const std::size_t dur_offset = item_start + colon + 1;
    if (name.empty()) {
      return error_at(text, item_start, "missing phoneme before ':' in '" + std::string(item) + "'");
    }
    if (dur.empty()) {
      return error_at(text, dur_offset,
                      "missing duration (milliseconds) after '" + std::string(name) + ":'");
    }
    double ms = 0.0;
    const char* first = dur.data();
    const char* last = dur.data() + dur.size();
    const auto [ptr, ec] = std::from_chars(first, last, ms, std::chars_format::fixed);
    if (ec != std::errc() || ptr != last || !std::isfinite(ms)) {
      return error_at(text, dur_offset, "bad duration '" + std::string(dur) + "' (milliseconds expected)");
    }
    if (ms <= 0.0) {
      return error_at(text, dur_offset,
                      "duration must be > 0 ms, got '" + std::string(dur) + "'");
    }
    if (ms < 1.0) {  // seconds where milliseconds go: no phone is shorter than 1 ms
      char meant[32];
      std::snprintf(meant, sizeof meant, "%g", ms * 1000.0);
      return error_at(text, dur_offset,
                      "durations are in milliseconds, and " + std::string(dur) + " ms is shorter than any sound: did you mean '" +
                          std::string(name) + ":" + meant + "'?");
    }
    if (ms > kMaxPhoneMs) {
      return error_at(text, dur_offset,
                      "duration '" + std::string(dur) + "' ms is longer than a minute (60000 ms); durations are in milliseconds");
    }
    // Strip leading stress marks.
    std::size_t stress = 0;
    while (stress < name.size() && (name[stress] == '\'' || name[stress] == ',')) ++stress;
    name.remove_prefix(stress);
    const MnemonicInfo* info = find_english_mnemonic(name);
    if (info == nullptr) {
      return error_at(text, item_start,
                      "unknown espeak-ng English phoneme '" + std::string(name) + "'");
    }
    Segment s;
    s.start_s = t_ms / 1000.0;
    t_ms += ms;
    s.end_s = t_ms / 1000.0;
    const bool pause = info->visemes.kind == PhoneKind::pause;
    s.phoneme = pause ? "_" : std::string(info->mnemonic);
    s.ipa = pause ? "_" : std::string(info->ipa);
    s.viseme = info->visemes.first;
    s.second_half = info->visemes.second;
    s.reduced = info->visemes.reduced;
    out.push_back(std::move(s));
    kinds.push_back(info->visemes.kind);
  }
  if (out.empty()) {
    return error_at(text, 0, "no phonemes (expected e.g. \"h:80 @:60 l:70 oU:250 _:100\")");
  }
  resolve_neighbours(out, kinds);
  return out;
}

}  // namespace mien::speech
