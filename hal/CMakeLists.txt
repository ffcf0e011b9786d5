# HAL: small interfaces (include/mien/hal) and one folder per backend, chosen
# by the board: baremetal (semihosting) on bare-metal boards, file otherwise.
add_library(mien_hal INTERFACE)
# include/: the interfaces; core/include/: header-only helpers every backend
# shares (number text without printf; frames kept in memory, hosted only).
target_include_directories(mien_hal INTERFACE include core/include)
target_link_libraries(mien_hal INTERFACE mien_engine)

if(MIEN_BAREMETAL)
  add_subdirectory(baremetal)
else()
  add_library(mien_hal_file STATIC file/src/file_sinks.cpp file/src/capture.cpp file/src/whole_file.cpp)
  target_include_directories(mien_hal_file PUBLIC file/include)
  target_link_libraries(mien_hal_file PUBLIC mien_hal PRIVATE mien_warnings)

  # The hosted clock (std::chrono::steady_clock).
  add_library(mien_hal_host STATIC host/src/steady_clock.cpp)
  target_include_directories(mien_hal_host PUBLIC host/include)
  target_link_libraries(mien_hal_host PUBLIC mien_hal PRIVATE mien_warnings)

  # The simulator backend: frames to the face renderer (sim/).
  add_library(mien_hal_sim STATIC sim/src/sim_sink.cpp)
  target_include_directories(mien_hal_sim PUBLIC sim/include)
  target_link_libraries(mien_hal_sim PUBLIC mien_hal PRIVATE mien_warnings)

  # Hardware outputs: the HID protocol (no I/O), hidapi, libgpiod,
  # and the fakes beside them (the HID device emulator, the MAX7219 model).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
  pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
  add_library(mien_hal_hid_protocol STATIC hid/src/hid_protocol.cpp)
  target_include_directories(mien_hal_hid_protocol PUBLIC hid/include)
  target_link_libraries(mien_hal_hid_protocol PRIVATE mien_warnings)
  add_library(mien_hal_hid STATIC hid/src/hidapi_device.cpp)
  target_link_libraries(mien_hal_hid PUBLIC mien_hal mien_hal_hid_protocol PRIVATE mien_warnings PkgConfig::HIDAPI)
  add_library(mien_hal_hid_fake STATIC hid/fake/src/hid_emulator.cpp)
  target_include_directories(mien_hal_hid_fake PUBLIC hid/fake/include)
  target_link_libraries(mien_hal_hid_fake PUBLIC mien_hal mien_hal_hid_protocol PRIVATE mien_warnings)
  add_library(mien_hal_gpiod STATIC gpiod/src/gpiod_lines.cpp)
  target_include_directories(mien_hal_gpiod PUBLIC gpiod/include)
  target_link_libraries(mien_hal_gpiod PUBLIC mien_hal PRIVATE mien_warnings PkgConfig::GPIOD)
  add_library(mien_hal_gpiod_fake STATIC gpiod/fake/src/fake_gpio_lines.cpp gpiod/fake/src/max7219_model.cpp)
  target_include_directories(mien_hal_gpiod_fake PUBLIC gpiod/fake/include)
  target_link_libraries(mien_hal_gpiod_fake PUBLIC mien_hal PRIVATE mien_warnings)
endif()
