// Arm semihosting (bkpt 0xAB, Thumb) for bare-metal test images: text to the
// host's stdout or stderr and an exit status for the host process. Under
// `qemu-system-arm -semihosting-config enable=on,target=native` the text lands
// on qemu's own stdout/stderr and exit(code) becomes qemu's exit status.
// No heap, no exceptions, no newlib stdio.
#pragma once
#include <cstddef>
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

// Reading a host file, for test images fed a capture or a script: a
// handle >= 0, or -1 when the host cannot open path (relative to qemu's
// working directory).
std::int32_t open_for_reading(const char* path);
// Up to size bytes into buffer; returns how many were read (0 at the end).
std::size_t read(std::int32_t handle, std::uint8_t* buffer, std::size_t size);
void close(std::int32_t handle);

// The image's command line (qemu: `-semihosting-config ...,arg=A,arg=B`
// gives "A B"), NUL-terminated into buffer; its length, 0 if none.
std::size_t command_line(char* buffer, std::size_t size);

// Ends the program; the host sees `code` as its exit status (qemu 7.2: 0 via
// SYS_EXIT ApplicationExit, anything else via SYS_EXIT_EXTENDED). The host
// keeps 8 bits, so a non-zero code whose low byte is 0 is reported as 1 rather
// than as success.
[[noreturn]] void exit(int code);

}  // namespace mien::hal::semihosting
