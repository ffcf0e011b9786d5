#include "mien/live/speech_audio.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mien::live {

void AudioSchedule::add(AudioClip clip) {
  if (clip.samples.empty()) return;
  const auto loud = std::find_if(clip.samples.begin(), clip.samples.end(), [](std::int16_t v) { return v != 0; });
  const auto first_loud = static_cast<std::int64_t>(loud - clip.samples.begin());
  std::lock_guard lock(mutex_);
  clips_.push_back({std::move(clip), -1, first_loud});
}

void AudioSchedule::silence(std::uint32_t first_request) {
  std::lock_guard lock(mutex_);
  for (Playing& p : clips_)
    if (p.clip.request >= first_request) p.cut = true;
}

AudioStats AudioSchedule::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

// One clip into out (added, saturated by fill's caller). A clip's samples
// are int16; the sum of two overlapping clips is clamped.
void AudioSchedule::mix(Playing& p, std::int16_t* out, std::size_t n, double at_tick, std::int64_t heard_ns) {
  const auto heard = [&](std::size_t i) { return heard_ns + static_cast<std::int64_t>(i) * 1000000000 / rate_; };
  const auto& s = p.clip.samples;
  const auto size = static_cast<std::int64_t>(s.size());
  std::size_t i = 0;
  if (p.position < 0) {
    // The clip's sample under out[0]: (at_tick − tick) ticks of rate / hz samples.
    const auto offset = static_cast<std::int64_t>(std::llround((at_tick - p.clip.tick) * rate_ / hz_));
    if (offset + static_cast<std::int64_t>(n) <= 0) return;  // starts in a later buffer
    if (offset < 0) {
      i = static_cast<std::size_t>(-offset);
      p.position = 0;
    } else {
      p.position = std::min(offset, size);
      if (offset > 0) ++stats_.late;
    }
    // A say's later clause continues its request's clip: "last" keeps the
    // first clause's start and first sound, and stops with the last clause.
    const bool continues = stats_.clips > 0 && p.clip.request == stats_.last_request;
    ++stats_.clips;
    if (!continues) {
      stats_.last_request = p.clip.request;
      stats_.last_tick = p.clip.tick;
      stats_.last_start = static_cast<std::int64_t>(stats_.samples + i) - p.position;
      stats_.last_sound_ns = 0;
    }
    stats_.last_stop = -1;
    stats_.last_silent_ns = 0;
  }
  const std::size_t ramp = p.cut ? std::min(kCutRampSamples, n) : n;
  for (std::size_t r = 0; i < n && p.position < size; ++i, ++p.position, ++r) {
    if (r >= ramp) break;
    if (p.position == p.first_loud && p.clip.request == stats_.last_request && stats_.last_sound_ns == 0)
      stats_.last_sound_ns = heard(i);
    std::int32_t v = s[static_cast<std::size_t>(p.position)];
    if (p.cut) v = static_cast<std::int32_t>(v * static_cast<std::int64_t>(ramp - r) / static_cast<std::int64_t>(ramp + 1));
    out[i] = static_cast<std::int16_t>(std::clamp<std::int32_t>(out[i] + v, -32768, 32767));
  }
  if (p.cut || p.position >= size) {
    if (p.cut && p.position < size) ++stats_.cut;
    if (p.clip.request == stats_.last_request) {
      stats_.last_stop = static_cast<std::int64_t>(stats_.samples + i);
      stats_.last_silent_ns = heard(i);
    }
    p.position = size;
  }
}

void AudioSchedule::fill(std::int16_t* out, std::size_t n, double at_tick, std::int64_t heard_ns) {
  std::fill(out, out + n, std::int16_t{0});
  std::lock_guard lock(mutex_);
  for (Playing& p : clips_) {
    if (p.cut && p.position < 0) {  // cut before it was heard
      p.position = static_cast<std::int64_t>(p.clip.samples.size());
      continue;
    }
    mix(p, out, n, at_tick, heard_ns);
  }
  std::erase_if(clips_, [](const Playing& p) { return p.position >= static_cast<std::int64_t>(p.clip.samples.size()); });
  stats_.samples += n;
}

}  // namespace mien::live
