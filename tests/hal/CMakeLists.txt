# HAL protocol models: the HID protocol, the HID device emulator
# and every fault, the report decoder fuzzed.
mien_add_test(mien_hal_tests PREFIX "hal."
  SOURCES hid_protocol_test.cpp hid_report_fuzz_test.cpp hid_emulator_test.cpp hid_faults_test.cpp
  LIBS mien_rig mien_hal_hid_fake mien_hal_host
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../support
  PROPERTIES TIMEOUT 120)

# The libFuzzer target fuzz_hid_report (same body as hid_report_fuzz_test.cpp) is in tests/fuzz.
