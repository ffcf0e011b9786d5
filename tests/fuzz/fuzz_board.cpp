// libFuzzer target for board files (firmware/board/src/board_toml.cpp: TOML
// through toml++, then every key checked): any bytes give a board or
// diagnostics, never a crash. Findings beyond the sanitizers': a diagnostic
// without a line, column or message; a board accepted with a servo whose
// pulse range is empty or whose neutral lies outside it (the output stages
// trust the checked board).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mien/board/board.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::board::BoardConfig config;
  const auto errors =
      mien::board::parse_board("fuzz.toml", std::string(reinterpret_cast<const char*>(data), size), config);
  for (const auto& d : errors) {
    if (d.line < 1 || d.column < 1 || d.message.empty()) std::abort();
    (void)mien::board::format_board_diagnostic("fuzz.toml", d);
  }
  if (!errors.empty()) return 0;
  for (const auto& s : config.servos)
    if (s.pulse_min_us >= s.pulse_max_us || s.pulse_neutral_us < s.pulse_min_us ||
        s.pulse_neutral_us > s.pulse_max_us)
      std::abort();
  return 0;
}
