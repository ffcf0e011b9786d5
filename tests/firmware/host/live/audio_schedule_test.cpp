// The mixer of mien serve's own audio (speech_audio.hpp), with the device
// replaced by calls that say when each buffer is heard: a clip's sample 0
// falls on its tick, a late clip keeps sync, an interrupt is silent within
// the next buffer after a short ramp, an interrupt of later requests leaves
// an earlier one playing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "mien/live/speech_audio.hpp"

namespace mien::live {
namespace {

constexpr int kRate = 22050, kHz = 100;
constexpr std::size_t kN = kBufferSamples;

// A clip of `size` samples of 1000 (0 for the first `lead`).
AudioClip clip(std::uint32_t request, Tick tick, std::size_t size, std::size_t lead = 0) {
  AudioClip c{request, tick, std::vector<std::int16_t>(size, 1000)};
  for (std::size_t i = 0; i < lead; ++i) c.samples[i] = 0;
  return c;
}

// Device buffers from device sample 0 heard at tick 0, `count` of them.
std::vector<std::int16_t> play(AudioSchedule& s, std::size_t count, std::size_t from_buffer = 0,
                               double offset_ticks = 0) {
  std::vector<std::int16_t> out(count * kN);
  for (std::size_t b = 0; b < count; ++b)
    s.fill(out.data() + b * kN, kN, static_cast<double>((from_buffer + b) * kN) * kHz / kRate + offset_ticks);
  return out;
}

std::size_t first_loud(const std::vector<std::int16_t>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] != 0) return i;
  return v.size();
}

TEST(AudioSchedule, SampleZeroFallsOnTheClipsTick) {
  AudioSchedule s(kRate, kHz);
  s.add(clip(1, 10, 3000));  // tick 10 = 0.1 s = sample 2205
  const auto out = play(s, (2205 + 3000) / kN + 2);
  EXPECT_EQ(first_loud(out), 2205u);
  const AudioStats st = s.stats();
  EXPECT_EQ(st.clips, 1u);
  EXPECT_EQ(st.late, 0u);
  EXPECT_EQ(st.last_start, 2205);
  EXPECT_EQ(st.last_stop, 2205 + 3000);
  EXPECT_EQ(out[2205 + 2999], 1000);
  EXPECT_EQ(out[2205 + 3000], 0);
}

TEST(AudioSchedule, ALateClipSkipsWhatIsPastAndStaysInSync) {
  AudioSchedule s(kRate, kHz);
  AudioClip c = clip(1, 0, 5000);
  for (std::size_t i = 0; i < c.samples.size(); ++i) c.samples[i] = static_cast<std::int16_t>(i % 1000 + 1);
  s.add(c);
  std::vector<std::int16_t> out(kN);
  s.fill(out.data(), kN, 1.0);  // out[0] heard at tick 1: sample 220.5 -> 221 (rounded) of the clip
  EXPECT_EQ(out[0], 221 % 1000 + 1);
  EXPECT_EQ(s.stats().late, 1u);
}

TEST(AudioSchedule, AnInterruptIsSilentWithinTheNextBuffer) {
  AudioSchedule s(kRate, kHz);
  s.add(clip(1, 0, 100000));
  const auto before = play(s, 4);
  EXPECT_EQ(before.back(), 1000);
  s.silence(1);
  const auto after = play(s, 2, 4);
  // A ramp down over kCutRampSamples, then zeros, all within this buffer.
  EXPECT_GT(after[0], 900);
  EXPECT_LT(after[kCutRampSamples - 1], 100);
  for (std::size_t i = kCutRampSamples; i < after.size(); ++i) ASSERT_EQ(after[i], 0) << i;
  for (std::size_t i = 1; i < kCutRampSamples; ++i) ASSERT_LE(std::abs(after[i] - after[i - 1]), 1000 / 60) << i;
  const AudioStats st = s.stats();
  EXPECT_EQ(st.cut, 1u);
  EXPECT_EQ(st.last_stop, static_cast<std::int64_t>(4 * kN + kCutRampSamples));
}

TEST(AudioSchedule, AnInterruptAfterARequestKeepsIt) {
  AudioSchedule s(kRate, kHz);
  s.add(clip(1, 0, 100000));
  s.add(clip(2, 1000, 1000));  // far ahead
  play(s, 2);
  s.silence(2);
  const auto out = play(s, 2, 2);
  EXPECT_EQ(out.back(), 1000);
  EXPECT_EQ(s.stats().cut, 0u);
}

TEST(AudioSchedule, FirstSoundAndSilenceAreTimed) {
  AudioSchedule s(kRate, kHz);
  s.add(clip(1, 0, 2000, 300));  // 300 silent samples first
  std::vector<std::int16_t> out(kN);
  const std::int64_t heard0 = 1'000'000'000;
  for (std::size_t b = 0; b < 2000 / kN + 2; ++b)
    s.fill(out.data(), kN, static_cast<double>(b * kN) * kHz / kRate,
           heard0 + static_cast<std::int64_t>(b * kN) * 1'000'000'000 / kRate);
  const AudioStats st = s.stats();
  EXPECT_NEAR(static_cast<double>(st.last_sound_ns - heard0), 300e9 / kRate, 1e5);
  EXPECT_NEAR(static_cast<double>(st.last_silent_ns - heard0), 2000e9 / kRate, 1e5);
}

}  // namespace
}  // namespace mien::live
