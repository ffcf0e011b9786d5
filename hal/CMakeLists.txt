# HAL: small interfaces (include/mien/hal) and one folder per backend, chosen
# by the board: baremetal (semihosting) on bare-metal boards, file otherwise.
add_library(mien_hal INTERFACE)
# include/: the interfaces; core/include/: header-only helpers every backend
# shares (number text without printf; frames kept in memory, hosted only).
target_include_directories(mien_hal INTERFACE include core/include)
target_link_libraries(mien_hal INTERFACE mien_engine)

# The HID protocol v1's encoder/decoder: no I/O, no heap, so the host and
# the device firmware (firmware/target/hid_device) build the same one.
add_library(mien_hal_hid_protocol STATIC hid/src/hid_protocol.cpp)
target_include_directories(mien_hal_hid_protocol PUBLIC hid/include)
target_link_libraries(mien_hal_hid_protocol PRIVATE mien_warnings mien_freestanding)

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
  add_library(mien_hal_hid STATIC hid/src/hidapi_device.cpp)
  target_link_libraries(mien_hal_hid PUBLIC mien_hal mien_hal_hid_protocol PRIVATE mien_warnings PkgConfig::HIDAPI)
  add_library(mien_hal_hid_fake STATIC hid/fake/src/hid_emulator.cpp)
  target_include_directories(mien_hal_hid_fake PUBLIC hid/fake/include)
  target_link_libraries(mien_hal_hid_fake PUBLIC mien_hal mien_hal_hid_protocol mien_hid_device PRIVATE mien_warnings)
  add_library(mien_hal_gpiod STATIC gpiod/src/gpiod_lines.cpp)
  target_include_directories(mien_hal_gpiod PUBLIC gpiod/include)
  target_link_libraries(mien_hal_gpiod PUBLIC mien_hal PRIVATE mien_warnings PkgConfig::GPIOD)
  add_library(mien_hal_gpiod_fake STATIC gpiod/fake/src/fake_gpio_lines.cpp gpiod/fake/src/max7219_model.cpp)
  target_include_directories(mien_hal_gpiod_fake PUBLIC gpiod/fake/include)
  target_link_libraries(mien_hal_gpiod_fake PUBLIC mien_hal PRIVATE mien_warnings)

  # Serial ports (libserialport): the Pololu Maestro's command port. Beside
  # it: an in-memory port and a pseudo-terminal port, and the Maestro model.
  pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
  add_library(mien_hal_serial STATIC serial/src/libserialport_port.cpp)
  target_include_directories(mien_hal_serial PUBLIC serial/include)
  target_link_libraries(mien_hal_serial PUBLIC mien_hal PRIVATE mien_warnings PkgConfig::SERIALPORT)
  add_library(mien_hal_serial_fake STATIC serial/fake/src/memory_serial_port.cpp serial/fake/src/pty_serial_port.cpp
                                          serial/fake/src/maestro_model.cpp)
  target_include_directories(mien_hal_serial_fake PUBLIC serial/fake/include serial/include)
  target_link_libraries(mien_hal_serial_fake PUBLIC mien_hal PRIVATE mien_warnings util)  # util: openpty
  # I²C (Linux i2c-dev, I2C_RDWR) for the PCA9685; the fake bus and the PCA9685 model.
  add_library(mien_hal_i2c STATIC i2c/src/i2c_dev_bus.cpp)
  target_include_directories(mien_hal_i2c PUBLIC i2c/include)
  target_link_libraries(mien_hal_i2c PUBLIC mien_hal PRIVATE mien_warnings)
  add_library(mien_hal_i2c_fake STATIC i2c/fake/src/fake_i2c_bus.cpp i2c/fake/src/pca9685_model.cpp)
  target_include_directories(mien_hal_i2c_fake PUBLIC i2c/fake/include i2c/include)
  target_link_libraries(mien_hal_i2c_fake PUBLIC mien_hal PRIVATE mien_warnings)
  # SPI (Linux spidev, SPI_IOC_MESSAGE) and the recording fake.
  add_library(mien_hal_spi STATIC spi/src/spidev_bus.cpp spi/src/bitbang_spi_bus.cpp)
  target_include_directories(mien_hal_spi PUBLIC spi/include)
  target_link_libraries(mien_hal_spi PUBLIC mien_hal PRIVATE mien_warnings)
  add_library(mien_hal_spi_fake STATIC spi/fake/src/fake_spi_bus.cpp)
  target_include_directories(mien_hal_spi_fake PUBLIC spi/fake/include)
  target_link_libraries(mien_hal_spi_fake PUBLIC mien_hal PRIVATE mien_warnings)
endif()
