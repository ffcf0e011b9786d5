# Rigs: board files as data (TOML), the servo map, the LED face, the HID link
# and writer, and open_rig: everything that turns a board file into a frame
# sink, one backend per transport (*_backend.cpp, docs/boards.md "Adding a
# transport").
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
add_library(mien_rig STATIC
  src/board_toml.cpp src/board_toml_servo.cpp src/board_toml_led.cpp src/servo_map.cpp src/hid_link.cpp src/hid_writer.cpp
  src/servo_output.cpp src/led_face.cpp src/max7219_driver.cpp src/led_output.cpp
  src/rig.cpp src/hid_backend.cpp src/led_backend.cpp src/csv_backend.cpp
  src/servo_link.cpp src/maestro_link.cpp src/maestro_backend.cpp src/pca9685_link.cpp src/pca9685_backend.cpp)
target_include_directories(mien_rig PUBLIC include)
target_link_libraries(mien_rig PUBLIC mien_engine mien_base mien_hal mien_hal_hid_protocol mien_firmware mien_hal_host
                               PRIVATE mien_warnings mien_hal_file mien_hal_hid mien_hal_gpiod mien_hal_serial mien_hal_i2c
                                       PkgConfig::TOMLPP
                       PUBLIC mien_hal_spi)  # LedOutput over spidev or bit-banged GPIO
target_compile_definitions(mien_rig PRIVATE MIEN_BOARDS_DIR="${CMAKE_SOURCE_DIR}/boards")
