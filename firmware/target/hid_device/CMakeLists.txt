# The device side of HID v1 (docs/hid-protocol.md): what a servo
# controller's firmware runs. Freestanding, on every board; the HID
# emulator (hal/hid/fake) is built on it, so the host's tests and a device
# share one copy of the device's behaviour.
add_library(mien_hid_device STATIC src/device_core.cpp)
target_include_directories(mien_hid_device PUBLIC include)
target_link_libraries(mien_hid_device PUBLIC mien_hal_hid_protocol PRIVATE mien_warnings mien_freestanding)
