#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mien/speech/wav.hpp"
#include "file_io.hpp"
#include "mien/hal/whole_file.hpp"

namespace mien::speech {

namespace {

void put_u16(std::vector<std::uint8_t>& b, std::uint32_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFFu));
  b.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFFu));
}
void put_u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  put_u16(b, v & 0xFFFFu);
  put_u16(b, v >> 16);
}
void put_tag(std::vector<std::uint8_t>& b, const char* tag) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>(tag[k]));
}
std::uint32_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8);
}
std::uint32_t get_u32(const std::uint8_t* p) { return get_u16(p) | (get_u16(p + 2) << 16); }

Diagnostic wav_error(const std::string& name, const std::string& what) {
  return Diagnostic::unplaced(name + ": " + what);
}

// One sample, scaled to the int16 range as a double.
double sample_value(const std::uint8_t* p, unsigned bits, bool is_float) {
  if (is_float) {
    if (bits == 32) {
      float f;
      std::memcpy(&f, p, 4);  // little-endian host assumed (x86-64, aarch64)
      return static_cast<double>(f) * 32768.0;
    }
    double d;
    std::memcpy(&d, p, 8);
    return d * 32768.0;
  }
  switch (bits) {
    case 8: return (static_cast<double>(p[0]) - 128.0) * 256.0;
    case 16: {
      const auto u = static_cast<std::uint16_t>(get_u16(p));
      return static_cast<double>(static_cast<std::int16_t>(u));
    }
    case 24: {
      std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                        (static_cast<std::uint32_t>(p[2]) << 16);
      if (u & 0x800000u) u |= 0xFF000000u;
      return static_cast<double>(static_cast<std::int32_t>(u)) / 256.0;
    }
    default: {  // 32
      const std::uint32_t u = get_u32(p);
      return static_cast<double>(static_cast<std::int32_t>(u)) / 65536.0;
    }
  }
}

// Clipped to the int16 range; a NaN (a float file's corrupt sample, or +inf
// and -inf averaged across channels) is silence: converting it is undefined.
std::int16_t to_int16(double x) {
  if (std::isnan(x)) return 0;
  const double r = std::nearbyint(x);
  if (r > 32767.0) return 32767;
  if (r < -32768.0) return -32768;
  return static_cast<std::int16_t>(r);
}

}  // namespace

Expected<std::vector<std::uint8_t>> encode_wav(std::span<const std::int16_t> samples, int sample_rate) {
  if (sample_rate <= 0) return Diagnostic::unplaced("invalid sample rate " + std::to_string(sample_rate));
  const std::size_t data_bytes = samples.size() * 2;
  if (data_bytes > std::numeric_limits<std::uint32_t>::max() - 36u) {
    return Diagnostic::unplaced("too much audio for a WAV file (4 GiB limit)");
  }
  std::vector<std::uint8_t> b;
  b.reserve(44 + data_bytes);
  const auto rate = static_cast<std::uint32_t>(sample_rate);
  put_tag(b, "RIFF");
  put_u32(b, static_cast<std::uint32_t>(36 + data_bytes));
  put_tag(b, "WAVE");
  put_tag(b, "fmt ");
  put_u32(b, 16);
  put_u16(b, 1);         // PCM
  put_u16(b, 1);         // mono
  put_u32(b, rate);
  put_u32(b, rate * 2);  // byte rate
  put_u16(b, 2);         // block align
  put_u16(b, 16);        // bits per sample
  put_tag(b, "data");
  put_u32(b, static_cast<std::uint32_t>(data_bytes));
  for (std::int16_t s : samples) put_u16(b, static_cast<std::uint16_t>(s));
  return b;
}

Expected<void> write_wav(const std::string& path, std::span<const std::int16_t> samples, int sample_rate) {
  const Expected<std::vector<std::uint8_t>> bytes = encode_wav(samples, sample_rate);
  if (!bytes) return Diagnostic::unplaced("cannot write " + path + ": " + bytes.error().message);
  std::string why;
  if (!hal::write_file_whole(path, {reinterpret_cast<const char*>(bytes->data()), bytes->size()}, why))
    return Diagnostic::unplaced(why);
  return {};
}

Expected<Audio> parse_wav(std::span<const std::uint8_t> bytes, const std::string& name) {
  const std::uint8_t* d = bytes.data();
  const std::size_t size = bytes.size();
  if (size < 12 || std::memcmp(d, "RIFF", 4) != 0 || std::memcmp(d + 8, "WAVE", 4) != 0) {
    if (size >= 4 && std::memcmp(d, "RIFX", 4) == 0) {
      return wav_error(name, "big-endian WAV (RIFX) is not supported");
    }
    if (size >= 4 && std::memcmp(d, "RF64", 4) == 0) {
      return wav_error(name, "RF64 WAV is not supported");
    }
    return wav_error(name, "not a WAV file (no RIFF/WAVE header)");
  }
  bool have_fmt = false;
  unsigned format = 0, channels = 0, bits = 0, block_align = 0;
  std::uint32_t rate = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
  std::size_t pos = 12;
  while (pos + 8 <= size) {
    const std::uint8_t* chunk = d + pos;
    std::size_t len = get_u32(chunk + 4);
    const std::size_t body = pos + 8;
    if (len > size - body) {
      if (std::memcmp(chunk, "data", 4) == 0) {
        len = size - body;  // streamed / truncated file: take what is there
      } else {
        return wav_error(name, "truncated '" + std::string(reinterpret_cast<const char*>(chunk), 4) + "' chunk");
      }
    }
    if (std::memcmp(chunk, "fmt ", 4) == 0) {
      if (len < 16) return wav_error(name, "'fmt ' chunk too short");
      const std::uint8_t* f = d + body;
      format = get_u16(f);
      channels = get_u16(f + 2);
      rate = get_u32(f + 4);
      block_align = get_u16(f + 12);
      bits = get_u16(f + 14);
      if (format == 0xFFFEu) {  // WAVE_FORMAT_EXTENSIBLE: the sub-format GUID starts with the tag
        if (len < 40) return wav_error(name, "WAVE_FORMAT_EXTENSIBLE 'fmt ' chunk too short");
        format = get_u16(f + 24);
      }
      have_fmt = true;
    } else if (std::memcmp(chunk, "data", 4) == 0) {
      data = d + body;
      data_size = len;
      if (have_fmt) break;
    }
    pos = body + len + (len & 1u);  // chunks are word-aligned
  }
  if (!have_fmt) return wav_error(name, "no 'fmt ' chunk");
  if (data == nullptr) return wav_error(name, "no 'data' chunk");
  const bool is_float = format == 3;
  if (format != 1 && format != 3) {
    return wav_error(name, "unsupported WAV encoding (format tag " + std::to_string(format) +
                               "); only PCM integer and IEEE float are read");
  }
  if (is_float ? (bits != 32 && bits != 64) : (bits != 8 && bits != 16 && bits != 24 && bits != 32)) {
    return wav_error(name, "unsupported sample size " + std::to_string(bits) + " bits" +
                               (is_float ? " for float" : " (8, 16, 24 or 32 expected)"));
  }
  if (channels == 0) return wav_error(name, "zero channels");
  if (rate == 0 || rate > 1000000u) return wav_error(name, "invalid sample rate " + std::to_string(rate));
  const unsigned bytes_per_sample = bits / 8;
  if (block_align != channels * bytes_per_sample) {
    block_align = channels * bytes_per_sample;  // trust the sample format over a bad header field
  }
  Audio a;
  a.sample_rate = static_cast<int>(rate);
  const std::size_t frames = data_size / block_align;
  a.samples.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    const std::uint8_t* fr = data + k * block_align;
    double sum = 0.0;
    for (unsigned c = 0; c < channels; ++c) sum += sample_value(fr + c * bytes_per_sample, bits, is_float);
    a.samples[k] = to_int16(sum / channels);
  }
  return a;
}

Expected<Audio> read_wav(const std::string& path) {
  std::string bytes, why;
  if (!detail::read_whole_file(path, bytes, why)) return wav_error(path, why);
  return parse_wav(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
                   path);
}

}  // namespace mien::speech
