// WAV writing and reading.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "mien/speech/wav.hpp"

using namespace mien::speech;
using mien::Expected;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mien_speech_" + name)).string();
}

void u16(std::vector<std::uint8_t>& b, unsigned v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
  b.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
}
void u32(std::vector<std::uint8_t>& b, unsigned v) {
  u16(b, v & 0xFFFF);
  u16(b, v >> 16);
}
void tag(std::vector<std::uint8_t>& b, const char* t) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>(t[k]));
}

// A WAV with the given fmt fields and raw data; `extra` chunks go before data.
std::vector<std::uint8_t> make_wav(unsigned format, unsigned channels, unsigned rate, unsigned bits,
                                   const std::vector<std::uint8_t>& data, bool odd_list_chunk = false,
                                   bool extensible = false) {
  std::vector<std::uint8_t> b;
  tag(b, "RIFF");
  u32(b, 0);  // patched below
  tag(b, "WAVE");
  tag(b, "fmt ");
  u32(b, extensible ? 40 : 16);
  u16(b, extensible ? 0xFFFE : format);
  u16(b, channels);
  u32(b, rate);
  u32(b, rate * channels * bits / 8);
  u16(b, channels * bits / 8);
  u16(b, bits);
  if (extensible) {
    u16(b, 22);
    u16(b, bits);
    u32(b, 0);
    u16(b, format);  // sub-format GUID starts with the format tag
    const std::uint8_t rest[14] = {0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71};
    for (std::uint8_t x : rest) b.push_back(x);
  }
  if (odd_list_chunk) {
    tag(b, "LIST");
    u32(b, 3);
    b.push_back('a');
    b.push_back('b');
    b.push_back('c');
    b.push_back(0);  // pad byte
  }
  tag(b, "data");
  u32(b, static_cast<unsigned>(data.size()));
  for (std::uint8_t x : data) b.push_back(x);
  const unsigned riff = static_cast<unsigned>(b.size() - 8);
  for (int k = 0; k < 4; ++k) b[4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(riff >> (8 * k));
  return b;
}

}  // namespace

TEST(Wav, RoundTrip16BitMono) {
  std::vector<std::int16_t> samples;
  for (int i = 0; i < 22050; ++i) {
    samples.push_back(static_cast<std::int16_t>(std::lround(20000.0 * std::sin(i * 0.05))));
  }
  samples.push_back(-32768);
  samples.push_back(32767);
  const std::string path = temp_path("roundtrip.wav");
  Expected<void> w = write_wav(path, samples, 22050);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(std::filesystem::file_size(path), 44u + 2u * samples.size());
  Expected<Audio> r = read_wav(path);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->sample_rate, 22050);
  EXPECT_EQ(r->samples, samples);
  EXPECT_NEAR(r->duration_s(), (22050.0 + 2) / 22050.0, 1e-12);
  std::filesystem::remove(path);
}

TEST(Wav, EmptyAudioRoundTrips) {
  const std::string path = temp_path("empty.wav");
  ASSERT_TRUE(write_wav(path, {}, 16000));
  Expected<Audio> r = read_wav(path);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->samples.empty());
  EXPECT_EQ(r->sample_rate, 16000);
  std::filesystem::remove(path);
}

TEST(Wav, FormatsAndStereoBecomeMonoInt16) {
  // 8-bit unsigned mono.
  {
    Expected<Audio> r = parse_wav(make_wav(1, 1, 8000, 8, {128, 255, 0}), "8bit");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->samples, (std::vector<std::int16_t>{0, 32512, -32768}));
    EXPECT_EQ(r->sample_rate, 8000);
  }
  // 16-bit stereo: channel average.
  {
    std::vector<std::uint8_t> d;
    u16(d, 1000);
    u16(d, 3000);
    u16(d, 0xFFFF);  // -1
    u16(d, 0xFFFD);  // -3
    Expected<Audio> r = parse_wav(make_wav(1, 2, 44100, 16, d), "stereo");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->samples, (std::vector<std::int16_t>{2000, -2}));
  }
  // 24-bit mono.
  {
    const std::vector<std::uint8_t> d = {0x00, 0x00, 0x40, 0x00, 0x00, 0xC0, 0x00, 0x01, 0x00};
    Expected<Audio> r = parse_wav(make_wav(1, 1, 48000, 24, d), "24bit");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->samples, (std::vector<std::int16_t>{16384, -16384, 1}));
  }
  // 32-bit integer stereo, in WAVE_FORMAT_EXTENSIBLE, with an odd-sized chunk before data.
  {
    std::vector<std::uint8_t> d;
    u32(d, 0x40000000u);
    u32(d, 0x40000000u);
    Expected<Audio> r = parse_wav(make_wav(1, 2, 22050, 32, d, true, true), "32bit");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->samples, (std::vector<std::int16_t>{16384}));
  }
  // 32-bit float mono, clipped.
  {
    std::vector<std::uint8_t> d;
    for (float f : {0.5f, -1.0f, 2.0f}) {
      std::uint32_t u;
      std::memcpy(&u, &f, 4);
      u32(d, u);
    }
    Expected<Audio> r = parse_wav(make_wav(3, 1, 22050, 32, d), "float");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->samples, (std::vector<std::int16_t>{16384, -32768, 32767}));
  }
}

// Found by fuzz_wav (tests/fuzz/regressions/wav): a NaN sample was converted
// to int16 (undefined behaviour). NaN is silence; infinities clip, and +inf
// and -inf on two channels average to NaN, so silence too.
TEST(Wav, FloatNaNAndInfinitySamplesAreSilenceOrClipped) {
  std::vector<std::uint8_t> d;
  const float inf = std::numeric_limits<float>::infinity();
  for (float f : {std::numeric_limits<float>::quiet_NaN(), 0.5f, inf, inf, -inf, -inf, inf, -inf}) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(d, u);
  }
  Expected<Audio> r = parse_wav(make_wav(3, 2, 22050, 32, d), "nan");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->samples, (std::vector<std::int16_t>{0, 32767, -32768, 0}));
}

TEST(Wav, DataChunkLongerThanTheFileIsClamped) {
  std::vector<std::uint8_t> d;
  u16(d, 7);
  u16(d, 8);
  std::vector<std::uint8_t> b = make_wav(1, 1, 22050, 16, d);
  // Streaming writers leave 0xFFFFFFFF in the data size.
  for (std::size_t k = b.size() - 8; k < b.size() - 4; ++k) b[k] = 0xFF;
  Expected<Audio> r = parse_wav(b, "stream");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->samples, (std::vector<std::int16_t>{7, 8}));
}

TEST(Wav, ClearErrors) {
  auto fails_with = [](const std::vector<std::uint8_t>& b, const std::string& part) {
    Expected<Audio> r = parse_wav(b, "x.wav");
    ASSERT_FALSE(r) << part;
    EXPECT_NE(r.error().message.find("x.wav: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(part), std::string::npos) << r.error().message;
  };
  fails_with({'h', 'e', 'l', 'l', 'o'}, "not a WAV file");
  fails_with({}, "not a WAV file");
  fails_with(make_wav(2, 1, 22050, 4, {0, 0}), "unsupported WAV encoding (format tag 2)");
  fails_with(make_wav(1, 1, 22050, 12, {0, 0}), "unsupported sample size 12 bits");
  fails_with(make_wav(3, 1, 22050, 16, {0, 0}), "unsupported sample size 16 bits for float");
  fails_with(make_wav(1, 0, 22050, 16, {0, 0}), "zero channels");
  {
    std::vector<std::uint8_t> b = make_wav(1, 1, 22050, 16, {0, 0});
    b.resize(12 + 8 + 16);  // fmt only
    fails_with(b, "no 'data' chunk");
  }
  {
    std::vector<std::uint8_t> b = {'R', 'I', 'F', 'F', 4, 0, 0, 0, 'W', 'A', 'V', 'E'};
    fails_with(b, "no 'fmt ' chunk");
  }
  {
    std::vector<std::uint8_t> b = make_wav(1, 1, 22050, 16, {0, 0});
    b.resize(12 + 8 + 10);  // fmt chunk cut short
    fails_with(b, "truncated 'fmt ' chunk");
  }
  Expected<Audio> missing = read_wav(temp_path("no-such-file.wav"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos) << missing.error().message;
  Expected<Audio> dir = read_wav(std::filesystem::temp_directory_path().string());
  ASSERT_FALSE(dir);
  EXPECT_NE(dir.error().message.find("directory"), std::string::npos) << dir.error().message;
  Expected<void> bad_dir = write_wav("/nonexistent-dir/x.wav", std::vector<std::int16_t>{1, 2}, 22050);
  ASSERT_FALSE(bad_dir);
  EXPECT_EQ(bad_dir.error().message, "cannot write /nonexistent-dir/x.wav");
}
