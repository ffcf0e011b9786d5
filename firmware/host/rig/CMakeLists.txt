# Rigs: board files as data (TOML), the servo map, the LED face, the HID link
# and writer: everything that turns a board file into a frame sink.
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
add_library(mien_rig STATIC
  src/board_toml.cpp src/servo_map.cpp src/hid_link.cpp src/hid_writer.cpp
  src/servo_output.cpp src/led_face.cpp src/max7219_driver.cpp src/led_output.cpp)
target_include_directories(mien_rig PUBLIC include)
target_link_libraries(mien_rig PUBLIC mien_engine mien_base mien_hal mien_hal_hid_protocol
                               PRIVATE mien_warnings mien_firmware mien_hal_file PkgConfig::TOMLPP)
