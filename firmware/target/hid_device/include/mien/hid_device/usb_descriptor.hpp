// What a mien HID v1 device tells the USB host about itself: its ids and
// its HID report descriptor (docs/hid-protocol.md, "Report descriptor").
#pragma once
#include <cstdint>

namespace mien::hid_device {

// pid.codes' shared test id (VID 0x1209, PID 0x0001): free for development
// and testing, never for a product. A product gets its own PID (pid.codes
// gives them to open-hardware projects); 1209:4D49 belongs to someone else.
inline constexpr std::uint16_t kDevelopmentVendorId = 0x1209;
inline constexpr std::uint16_t kDevelopmentProductId = 0x0001;

// One vendor-defined application collection (usage page 0xFF00) with three
// 63-byte reports, each 64 bytes with its report ID on the wire: output
// 0x01 (frames), input 0x02 (status), feature 0x10 (device info). Opaque
// bytes to the OS, so no HID driver interprets them and hidraw passes them
// through unchanged.
inline constexpr std::uint8_t kReportDescriptor[] = {
    0x06, 0x00, 0xFF,  // Usage Page (Vendor Defined 0xFF00)
    0x09, 0x01,        // Usage (0x01)
    0xA1, 0x01,        // Collection (Application)
    0x15, 0x00,        //   Logical Minimum (0)
    0x26, 0xFF, 0x00,  //   Logical Maximum (255)
    0x75, 0x08,        //   Report Size (8 bits)
    0x85, 0x01,        //   Report ID (0x01)
    0x09, 0x01,        //   Usage (0x01)
    0x95, 0x3F,        //   Report Count (63)
    0x91, 0x02,        //   Output (Data, Variable, Absolute): a frame or a fragment
    0x85, 0x02,        //   Report ID (0x02)
    0x09, 0x02,        //   Usage (0x02)
    0x95, 0x3F,        //   Report Count (63)
    0x81, 0x02,        //   Input (Data, Variable, Absolute): device status
    0x85, 0x10,        //   Report ID (0x10)
    0x09, 0x10,        //   Usage (0x10)
    0x95, 0x3F,        //   Report Count (63)
    0xB1, 0x02,        //   Feature (Data, Variable, Absolute): device info
    0xC0,              // End Collection
};

}  // namespace mien::hid_device
