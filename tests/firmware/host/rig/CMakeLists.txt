# Rigs (firmware/host/rig): the shipped board files, every error at its line
# and column; servo mapping on a fake clock; the LED face decoded from GPIO
# edges (the hardware commands end to end: tests/firmware/cli, cli.hardware).
find_package(Threads REQUIRED)
mien_add_test(mien_board_tests PREFIX "board." SOURCES board_file_test.cpp LIBS mien_rig
              DEFINITIONS MIEN_BOARDS_DIR="${CMAKE_SOURCE_DIR}/boards")
mien_add_test(mien_rig_tests PREFIX "rig." SOURCES servo_map_test.cpp led_face_test.cpp rig_test.cpp
  LIBS mien_rig mien_firmware mien_hal_hid_fake mien_hal_gpiod_fake mien_hal_spi_fake mien_hal_host Threads::Threads
  INCLUDES ${CMAKE_SOURCE_DIR}/tests/support ${CMAKE_SOURCE_DIR}/tests/hal ${CMAKE_SOURCE_DIR}/tests/engine
  DEFINITIONS MIEN_BOARDS_DIR="${CMAKE_SOURCE_DIR}/boards"
  PROPERTIES TIMEOUT 120)

# The Maestro and PCA9685 backends against the makers' protocol models
# (tests/hal's, in hal/*/fake): a pty Maestro, the fake I²C bus.
mien_add_test(mien_servo_link_tests PREFIX "rig." SOURCES maestro_link_test.cpp pca9685_link_test.cpp
  LIBS mien_rig mien_hal_serial_fake mien_hal_i2c_fake mien_hal_gpiod_fake mien_hal_file
  INCLUDES ${CMAKE_SOURCE_DIR}/tests/support
  PROPERTIES TIMEOUT 60)

# Not a test: the latency figure of docs/performance.md (real time, ~5 s).
add_executable(mien_hid_latency hid_latency.cpp)
target_include_directories(mien_hid_latency PRIVATE ${CMAKE_SOURCE_DIR}/tests/support ${CMAKE_SOURCE_DIR}/tests/hal ${CMAKE_SOURCE_DIR}/tests/engine)
target_link_libraries(mien_hid_latency PRIVATE mien_warnings mien_test_fatal_hook mien_rig mien_firmware mien_hal_hid_fake mien_hal_host Threads::Threads)
