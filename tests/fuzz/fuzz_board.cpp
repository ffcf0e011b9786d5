// libFuzzer target for board files (firmware/host/rig/src/board_toml.cpp: TOML
// through toml++, then every key checked): any bytes give a board or
// diagnostics, never a crash. Findings beyond the sanitizers': a diagnostic
// without a line, column or message; a board accepted with a servo whose
// pulse range is empty or whose neutral lies outside it (the output stages
// trust the checked board).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mien/rig/board.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto board = mien::rig::parse_board("fuzz.toml", std::string(reinterpret_cast<const char*>(data), size));
  if (!board) {
    if (board.error().empty()) std::abort();
    for (const auto& d : board.error()) {
      if (d.at.line < 1 || d.at.column < 1 || d.message.empty()) std::abort();
      (void)mien::format_diagnostic("fuzz.toml", d);
    }
    return 0;
  }
  for (const auto& s : board->servos)
    if (s.pulse_min_us >= s.pulse_max_us || s.pulse_neutral_us < s.pulse_min_us ||
        s.pulse_neutral_us > s.pulse_max_us)
      std::abort();
  return 0;
}
