// Arm semihosting (bkpt 0xAB, Thumb) for bare-metal test images: text to the
// host's stdout or stderr and an exit status for the host process. Under
// `qemu-system-arm -semihosting-config enable=on,target=native` the text lands
// on qemu's own stdout/stderr and exit(code) becomes qemu's exit status.
// No heap, no exceptions, no newlib stdio.
#pragma once
#include <cstdint>
#include <string_view>

#include "mien/hal/number_text.hpp"

namespace mien::hal::semihosting {

enum class Stream : std::uint8_t { out, err };

// Writes all of text (stops early only if the host reports an error).
void write(std::string_view text, Stream stream = Stream::out);

inline void write(const NumberText& number, Stream stream = Stream::out) {
  write(number.view(), stream);
}

// Ends the program; the host sees `code` as its exit status (qemu 7.2: 0 via
// SYS_EXIT ApplicationExit, anything else via SYS_EXIT_EXTENDED). The host
// keeps 8 bits, so a non-zero code whose low byte is 0 is reported as 1 rather
// than as success.
[[noreturn]] void exit(int code);

}  // namespace mien::hal::semihosting
