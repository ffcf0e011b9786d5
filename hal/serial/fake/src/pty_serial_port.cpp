#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>

#include "mien/hal/fake_serial_ports.hpp"
#include "mien/hal/serial_errno.hpp"

namespace mien::hal {
namespace {

// poll() on one descriptor; true when it is ready for `events`.
bool wait_for(int fd, short events, unsigned timeout_ms) {
  pollfd p{fd, events, 0};
  int r = 0;
  do {
    r = ::poll(&p, 1, static_cast<int>(timeout_ms));
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & events) != 0;
}

speed_t speed_for(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 230400: return B230400;
    default: return B115200;
  }
}

}  // namespace

PtySerialPort::PtySerialPort(SerialDeviceModel& device) : device_(device) {
  std::array<char, 128> name{};
  if (::openpty(&master_, &slave_keepalive_, name.data(), nullptr, nullptr) != 0) {
    master_ = slave_keepalive_ = -1;
    return;
  }
  slave_path_ = name.data();
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
}

PtySerialPort::~PtySerialPort() {
  close();
  hang_up();
}

SerialError PtySerialPort::open(const char* path, std::uint32_t baud) {
  close();
  const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return serial_error_from_errno(errno, serial_path_exists(path));
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return serial_error_from_errno(e, true);
  }
  // What a serial port is set to for a binary protocol: no line editing,
  // echo or CR/LF translation, 8 data bits, no parity, one stop bit, no
  // RTS/CTS, ignore modem lines; reads return what has arrived.
  ::cfmakeraw(&t);
  t.c_cflag = static_cast<tcflag_t>((t.c_cflag & ~(PARENB | CSTOPB | CSIZE | CRTSCTS)) | CS8 | CLOCAL | CREAD);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetspeed(&t, speed_for(baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return serial_error_from_errno(e, true);
  }
  fd_ = fd;
  if (slave_keepalive_ >= 0) {
    ::close(slave_keepalive_);
    slave_keepalive_ = -1;
  }
  return SerialError::none;
}

void PtySerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void PtySerialPort::hang_up() {
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (master_ >= 0) ::close(master_);
  slave_keepalive_ = master_ = -1;
}

bool PtySerialPort::line_is_raw_8n1() const {
  termios t{};
  if (fd_ < 0 || ::tcgetattr(fd_, &t) != 0) return false;
  return (t.c_lflag & (ICANON | ECHO | ISIG)) == 0 && (t.c_oflag & OPOST) == 0 &&
         (t.c_iflag & (ICRNL | IXON | IXOFF)) == 0 && (t.c_cflag & CSIZE) == CS8 &&
         (t.c_cflag & (PARENB | CSTOPB | CRTSCTS)) == 0;
}

SerialError PtySerialPort::failure() const {
  return serial_error_from_errno(errno, serial_path_exists(slave_path_.c_str()));
}

SerialResult PtySerialPort::write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) {
  if (fd_ < 0) return {0, SerialError::absent};
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return {done, failure()};
    if (!wait_for(fd_, POLLOUT, timeout_ms)) return {done, SerialError::timeout};
  }
  pump(done, timeout_ms == 0 ? 1000 : timeout_ms);
  return {done, SerialError::none};
}

SerialResult PtySerialPort::read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) {
  if (fd_ < 0) return {0, SerialError::absent};
  pump(0, 0);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd_, buffer + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    // 0 from a tty in non-blocking raw mode with VMIN 0 is "nothing yet",
    // unless the other side hung up, which only the node's absence tells.
    if (n == 0 && !serial_path_exists(slave_path_.c_str())) return {done, SerialError::absent};
    if (n < 0 && errno != EAGAIN && errno != EINTR) return {done, failure()};
    if (!wait_for(fd_, POLLIN, timeout_ms)) return {done, SerialError::timeout};
  }
  return {done, SerialError::none};
}

void PtySerialPort::pump(std::size_t expect, unsigned timeout_ms) {
  if (master_ < 0) return;
  std::array<std::uint8_t, 256> chunk{};
  std::size_t got = 0;
  for (;;) {
    const ssize_t n = ::read(master_, chunk.data(), chunk.size());
    if (n > 0) {
      device_.receive(chunk.data(), static_cast<std::size_t>(n));
      got += static_cast<std::size_t>(n);
      continue;
    }
    if (got >= expect || !wait_for(master_, POLLIN, timeout_ms)) break;
  }
  for (std::size_t n = device_.transmit(chunk.data(), chunk.size()); n > 0;
       n = device_.transmit(chunk.data(), chunk.size())) {
    // The master's buffer holds kilobytes; a model answers a few bytes.
    if (::write(master_, chunk.data(), n) < 0) break;
  }
}

}  // namespace mien::hal
