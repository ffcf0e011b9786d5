# The device side of HID v1 (firmware/target/hid_device). Hosted: its unit
# tests, and the HID emulator (built on it) replaying a capture of
# `mien stream --board hid-servo-head` against the expected text. Cortex-M4:
# the bare core replaying the same capture under qemu against the same
# text, so the board and the emulator behave byte for byte alike. The
# flipped run flips bit 5219 (report 10, byte 12: a value byte) on the way in.
set(capture ${CMAKE_CURRENT_SOURCE_DIR}/capture.hid)
set(flip_bit 5219)

if(MIEN_BAREMETAL)
  mien_add_m4_image(mien_hid_device_m4 SOURCES replay_m4.cpp LIBS mien_hid_device mien_hal_baremetal
    STACK_SIZE 8192 RAM_BUDGET 262144)
  target_include_directories(mien_hid_device_m4 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  mien_add_qemu_test(hid_device.m4_matches_emulator mien_hid_device_m4
    ARGS mien_hid_device_m4 ${capture}
    EXPECTED_FILE ${CMAKE_CURRENT_SOURCE_DIR}/replay.expected)
  mien_add_qemu_test(hid_device.m4_flipped_bit_matches_emulator mien_hid_device_m4
    ARGS mien_hid_device_m4 ${capture} ${flip_bit}
    EXPECTED_FILE ${CMAKE_CURRENT_SOURCE_DIR}/replay-flipped.expected)
  return()
endif()

mien_add_test(mien_hid_device_tests PREFIX "hid_device." SOURCES device_core_test.cpp LIBS mien_hid_device)

add_executable(mien_hid_device_replay replay_host.cpp)
target_include_directories(mien_hid_device_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(mien_hid_device_replay PRIVATE mien_warnings mien_hal_hid_fake)
# Byte for byte (cmp), as the qemu runner compares the image's output; the
# replay runs under the cross build's emulator where there is one.
add_test(NAME hid_device.emulator_replay_matches_expected
  COMMAND bash -c "expected=\$1; shift; \"\$@\" | cmp - \"\$expected\"" replay
          ${CMAKE_CURRENT_SOURCE_DIR}/replay.expected ${MIEN_EMULATOR} $<TARGET_FILE:mien_hid_device_replay> ${capture})
add_test(NAME hid_device.emulator_flipped_bit_matches_expected
  COMMAND bash -c "expected=\$1; shift; \"\$@\" | cmp - \"\$expected\"" replay
          ${CMAKE_CURRENT_SOURCE_DIR}/replay-flipped.expected ${MIEN_EMULATOR} $<TARGET_FILE:mien_hid_device_replay>
          ${capture} ${flip_bit})
# The flipped run's last status line says exactly one CRC error.
add_test(NAME hid_device.flipped_bit_is_one_crc_error
  COMMAND bash -c "\"\$@\" | tail -n 2 | grep -q ' crc 1 '" replay
          ${MIEN_EMULATOR} $<TARGET_FILE:mien_hid_device_replay> ${capture} ${flip_bit})
