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

# The libFuzzer target fuzz_hid_report (same body as hid_report_fuzz_test.cpp) is in tests/fuzz.

# Not a test: the latency figure of docs/performance.md (real time, ~5 s).
add_executable(mien_hid_latency hid_latency.cpp)
target_include_directories(mien_hid_latency PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_SOURCE_DIR}/firmware/src/cli)
target_link_libraries(mien_hid_latency PRIVATE mien_warnings mien_test_fatal_hook mien_output mien_hal_hid_fake mien_hal_host Threads::Threads)

# The serial, I²C and SPI backends: the Maestro and PCA9685 models written
# from the makers' documents, the in-memory and pty serial fakes, the fake
# I²C bus and spidev, and the real backends' verdicts on nodes that are not
# their devices (no hardware here).
mien_add_test(mien_hal_bus_tests PREFIX "hal."
  SOURCES maestro_test.cpp pca9685_test.cpp spi_test.cpp
  LIBS mien_hal_serial mien_hal_serial_fake mien_hal_i2c mien_hal_i2c_fake mien_hal_spi mien_hal_spi_fake
       mien_hal_gpiod_fake mien_hal_file)
