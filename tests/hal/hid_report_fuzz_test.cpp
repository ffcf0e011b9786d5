// Deterministic fuzzing of the report decoders (the libFuzzer target
// tests/fuzz/fuzz_hid_report.cpp does the same with coverage guidance under clang): any
// bytes must decode without crashing, and whatever is accepted must be the
// canonical encoding of what was decoded.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "hid_report_fuzz_body.hpp"

namespace {

TEST(HidReportFuzz, RandomAndMutatedReports) {
  std::mt19937 rng(20261216);  // fixed seed: the same cases every run
  std::uniform_int_distribution<int> byte(0, 255);
  std::size_t accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::uint8_t data[80];
    std::size_t size = 64;
    if (i % 3 == 0) {
      for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
      size = static_cast<std::size_t>(byte(rng)) % sizeof data;
    } else {
      // A valid report with a few bytes changed (and resealed half the time).
      mien::hal::hidp::OutputFragment f;
      f.flags = static_cast<std::uint8_t>(byte(rng) & 7);
      f.count = static_cast<std::uint8_t>(byte(rng) % 25);
      f.first_channel = static_cast<std::uint8_t>(byte(rng) % 200);
      for (auto& v : f.values) v = static_cast<std::uint16_t>(byte(rng) * 40);
      const auto r = mien::hal::hidp::encode_output(f);
      std::memcpy(data, r.data(), r.size());
      for (int k = byte(rng) % 4; k > 0; --k) data[byte(rng) % 64] = static_cast<std::uint8_t>(byte(rng));
      if ((i & 1) != 0) {
        const std::uint16_t c = mien::hal::hidp::crc16_ccitt_false(data + 1, 61);
        data[62] = static_cast<std::uint8_t>(c & 0xFF);
        data[63] = static_cast<std::uint8_t>(c >> 8);
      }
    }
    if (mien::test::fuzz_one_report(data, size)) ++accepted;
  }
  EXPECT_GT(accepted, 1000u);  // the mutations also produce valid reports, so both paths run
}

}  // namespace
