# HAL protocol models and the hardware output stages (issue 9): the HID
find_package(Threads REQUIRED)
# protocol, the HID device emulator and every fault, servo mapping on a fake
# clock, the LED face decoded from GPIO edges, the report decoder fuzzed.
mien_add_test(mien_hal_tests PREFIX "hal."
  SOURCES hid_protocol_test.cpp hid_report_fuzz_test.cpp hid_emulator_test.cpp hid_faults_test.cpp
          servo_map_test.cpp led_face_test.cpp
  LIBS mien_output mien_hal_hid_fake mien_hal_gpiod_fake mien_hal_host Threads::Threads
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_SOURCE_DIR}/firmware/src/cli
  PROPERTIES TIMEOUT 120)

# libFuzzer target for the report decoder: only with clang (libFuzzer is clang's).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # The decoder compiled into the target (not linked from the library) so libFuzzer instruments it.
  add_executable(fuzz_hid_report fuzz_hid_report.cpp ${CMAKE_SOURCE_DIR}/hal/hid/src/hid_protocol.cpp)
  target_include_directories(fuzz_hid_report PRIVATE ${CMAKE_SOURCE_DIR}/hal/hid/include)
  target_link_libraries(fuzz_hid_report PRIVATE mien_warnings)
  target_compile_options(fuzz_hid_report PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_hid_report PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# Not a test: the latency figure of docs/performance.md (real time, ~5 s).
add_executable(mien_hid_latency hid_latency.cpp)
target_include_directories(mien_hid_latency PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_SOURCE_DIR}/firmware/src/cli)
target_link_libraries(mien_hid_latency PRIVATE mien_warnings mien_test_fatal_hook mien_output mien_hal_hid_fake mien_hal_host Threads::Threads)
