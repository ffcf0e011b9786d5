#include "mien/hal/semihosting.hpp"

#include <cstddef>
#include <cstdint>

namespace mien::hal::semihosting {
namespace {

// Operation numbers and reason codes from Arm's "Semihosting for AArch32 and
// AArch64" (v2.0).
enum class Op : std::uint32_t {
  open = 0x01,
  close = 0x02,
  write = 0x05,
  read = 0x06,
  get_cmdline = 0x15,
  exit = 0x18,
  exit_extended = 0x20
};
constexpr std::uint32_t kOpenModeReadBinary = 1;  // "rb"
constexpr std::uint32_t kApplicationExit = 0x20026;      // ADP_Stopped_ApplicationExit
constexpr std::uint32_t kRunTimeErrorUnknown = 0x20023;  // ADP_Stopped_RunTimeErrorUnknown
// SYS_OPEN modes for ":tt": "w" is the host's stdout, "a" its stderr.
constexpr std::uint32_t kOpenModeWrite = 4;
constexpr std::uint32_t kOpenModeAppend = 8;

// r0 = operation, r1 = argument (a value or the address of a parameter
// block), result in r0. Moves inside the asm instead of register variables,
// which ISO C++17 dropped.
std::uint32_t call(Op op, std::uintptr_t argument) {
  std::uint32_t result = 0;
  asm volatile(
      "mov r0, %[op]\n\t"
      "mov r1, %[arg]\n\t"
      "bkpt 0xAB\n\t"
      "mov %[result], r0"
      : [result] "=r"(result)
      : [op] "r"(static_cast<std::uint32_t>(op)), [arg] "r"(argument)
      : "r0", "r1", "memory");
  return result;
}

std::uintptr_t address(const void* block) { return reinterpret_cast<std::uintptr_t>(block); }

// qemu 7.2 pre-opens no handles for Arm-compatible semihosting: handle 1 is
// refused until ":tt" has been opened, so each stream is opened on first use.
// -1 means "not open yet" (SYS_OPEN's own failure value).
constexpr std::int32_t kNotOpen = -1;
std::int32_t stream_handles[2] = {kNotOpen, kNotOpen};

std::int32_t handle_for(Stream stream) {
  const auto index = static_cast<std::size_t>(stream);
  if (stream_handles[index] == kNotOpen) {
    static constexpr char kConsole[] = ":tt";
    const std::uint32_t block[3] = {static_cast<std::uint32_t>(address(kConsole)),
                                    stream == Stream::out ? kOpenModeWrite : kOpenModeAppend,
                                    sizeof kConsole - 1};
    stream_handles[index] = static_cast<std::int32_t>(call(Op::open, address(block)));
  }
  return stream_handles[index];
}

}  // namespace

void write(std::string_view text, Stream stream) {
  const std::int32_t handle = handle_for(stream);
  if (handle == kNotOpen) return;
  while (!text.empty()) {
    const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                    static_cast<std::uint32_t>(address(text.data())),
                                    static_cast<std::uint32_t>(text.size())};
    // SYS_WRITE returns the number of bytes it did NOT write.
    const std::uint32_t unwritten = call(Op::write, address(block));
    if (unwritten >= text.size()) return;  // host error: give up rather than spin
    text.remove_prefix(text.size() - unwritten);
  }
}

std::int32_t open_for_reading(const char* path) {
  std::size_t length = 0;
  while (path[length] != '\0') ++length;
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(address(path)), kOpenModeReadBinary,
                                  static_cast<std::uint32_t>(length)};
  return static_cast<std::int32_t>(call(Op::open, address(block)));
}

std::size_t read(std::int32_t handle, std::uint8_t* buffer, std::size_t size) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), static_cast<std::uint32_t>(address(buffer)),
                                  static_cast<std::uint32_t>(size)};
  // SYS_READ returns the number of bytes it did NOT read.
  const std::uint32_t unread = call(Op::read, address(block));
  return unread >= size ? 0 : size - unread;
}

void close(std::int32_t handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  call(Op::close, address(block));
}

std::size_t command_line(char* buffer, std::size_t size) {
  if (size == 0) return 0;
  // Block {buffer, size}; the host writes the string and its length back.
  std::uint32_t block[2] = {static_cast<std::uint32_t>(address(buffer)), static_cast<std::uint32_t>(size)};
  if (call(Op::get_cmdline, address(block)) != 0) {
    buffer[0] = '\0';
    return 0;
  }
  return block[1] < size ? block[1] : size - 1;
}

void exit(int code) {
  if (code == 0) {
    // On AArch32 SYS_EXIT takes the reason itself in r1, not a block; qemu
    // exits 0 for ApplicationExit and 1 for any other reason.
    call(Op::exit, kApplicationExit);
  } else {
    auto status = static_cast<std::uint32_t>(code);
    if ((status & 0xFFU) == 0U) status = 1U;  // the host keeps only the low 8 bits
    // SYS_EXIT_EXTENDED: block {reason, subcode}; qemu exits with the subcode.
    const std::uint32_t block[2] = {kApplicationExit, status};
    call(Op::exit_extended, address(block));
    // A host without SYS_EXIT_EXTENDED returns here: still report failure.
    call(Op::exit, kRunTimeErrorUnknown);
  }
  // No host took the exit: park the core.
  for (;;) asm volatile("wfi");
}

}  // namespace mien::hal::semihosting
