// How a failed open, read or write on a serial port is told apart: a USB
// serial device that was unplugged makes the kernel fail I/O with EIO (or
// ENODEV/ENXIO) and removes its /dev node, while a transient error leaves the
// node in place. Shared by the libserialport backend and the pty fake, so the
// fake's verdicts are the real backend's.
#pragma once
#include <sys/stat.h>

#include <cerrno>

#include "mien/hal/serial_port.hpp"

namespace mien::hal {

inline bool serial_path_exists(const char* path) {
  struct stat st{};
  return path != nullptr && ::stat(path, &st) == 0;
}

// e: errno of the failed call; path_exists: whether the port's node is still there.
inline SerialError serial_error_from_errno(int e, bool path_exists) {
  switch (e) {
    case ENOENT:
    case ENODEV:
    case ENXIO: return SerialError::absent;
    case EACCES:
    case EPERM: return SerialError::permission_denied;
    case EBUSY: return SerialError::busy;
    case EAGAIN:
    case ETIMEDOUT: return SerialError::timeout;
    default: return path_exists ? SerialError::transient : SerialError::absent;
  }
}

}  // namespace mien::hal
