// libFuzzer target for the HID report decoders (hal/hid/src/hid_protocol.cpp):
// output, input and feature reports; whatever is accepted re-encodes to its
// bytes. The body is shared with the deterministic gtest in tests/hal.
// Built in the host-clang preset (tests/fuzz/CMakeLists.txt); run with scripts/fuzz.
#include <cstddef>
#include <cstdint>

#include "hid_report_fuzz_body.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)mien::test::fuzz_one_report(data, size);
  return 0;
}
