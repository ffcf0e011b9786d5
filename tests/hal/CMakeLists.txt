# HAL protocol models: the HID protocol, the HID device emulator
# and every fault, the report decoder fuzzed.
mien_add_test(mien_hal_tests PREFIX "hal."
  SOURCES hid_protocol_test.cpp hid_report_fuzz_test.cpp hid_emulator_test.cpp hid_faults_test.cpp
          hid_reconnect_test.cpp
  LIBS mien_rig mien_hal_hid_fake mien_hal_hid mien_hal_host
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../support
  PROPERTIES TIMEOUT 120)

# The libFuzzer target fuzz_hid_report (same body as hid_report_fuzz_test.cpp) is in tests/fuzz.

# The serial, I²C and SPI backends: the Maestro and PCA9685 models written
# from the makers' documents, the in-memory and pty serial fakes, the fake
# I²C bus and spidev, and the real backends' verdicts on nodes that are not
# their devices (no hardware here).
mien_add_test(mien_hal_bus_tests PREFIX "hal."
  SOURCES maestro_test.cpp pca9685_test.cpp spi_test.cpp
  LIBS mien_hal_serial mien_hal_serial_fake mien_hal_i2c mien_hal_i2c_fake mien_hal_spi mien_hal_spi_fake
       mien_hal_gpiod_fake mien_hal_file
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../support)
