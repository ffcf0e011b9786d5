// The speech audio track: every utterance's samples at its time, resampled
// to one rate, as long as the frames.
#include <algorithm>
#include <cmath>

#include "mien/compose/detail/speech_parts.hpp"

namespace mien::compose::detail {

namespace {

constexpr int kDefaultSampleRate = 22050;  // Hz: espeak-ng's, for a track with no audio at all

}  // namespace

std::vector<std::int16_t> resample(const std::vector<std::int16_t>& in, int from, int to) {
  if (from == to || in.empty()) return in;
  const auto n = static_cast<std::size_t>(std::llround(static_cast<double>(in.size()) * to / from));
  std::vector<std::int16_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * from / to;
    const auto j = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(j);
    const double a = in[std::min(j, in.size() - 1)];
    const double b = in[std::min(j + 1, in.size() - 1)];
    out[i] = static_cast<std::int16_t>(std::lround(a + (b - a) * f));
  }
  return out;
}

SpeechTrack assemble_track(const std::vector<PendingUtterance>& pending, Tick last_tick, double tick_hz) {
  SpeechTrack track;
  int rate = 0;
  for (const PendingUtterance& p : pending)
    if (p.sample_rate > 0 && rate == 0) rate = p.sample_rate;
  track.sample_rate = rate > 0 ? rate : kDefaultSampleRate;
  const auto length = static_cast<std::size_t>(std::ceil((last_tick + 1) / tick_hz * track.sample_rate));
  track.samples.assign(length, 0);
  for (const PendingUtterance& p : pending) {
    if (p.samples.empty()) continue;
    const auto audio = resample(p.samples, p.sample_rate, track.sample_rate);
    // Synthesised audio and recordings both start at the utterance's time
    // (segment times count from their sample 0).
    const auto first = static_cast<std::size_t>(std::llround(p.spec->time * track.sample_rate));
    if (first + audio.size() > track.samples.size()) track.samples.resize(first + audio.size(), 0);
    std::copy(audio.begin(), audio.end(), track.samples.begin() + static_cast<std::ptrdiff_t>(first));
  }
  return track;
}

}  // namespace mien::compose::detail
