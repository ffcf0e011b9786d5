// What the backends of the synchronous servo heads (maestro_backend.cpp,
// pca9685_backend.cpp) share: the device or the capture in its place, the
// servo stage over the link, the failsafe at stop(), the summary line's
// counters and the opener that fails with --require-hardware.
#pragma once
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>

#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig_backend.hpp"
#include "mien/rig/servo_link.hpp"

namespace mien::rig {

// The capture stand-in when the run writes a capture, the real device
// otherwise: exactly one of the two exists.
template <class Device, class Capture, class Real>
class CaptureOrReal {
 public:
  explicit CaptureOrReal(std::FILE* capture)
      : captured_(capture != nullptr ? std::make_unique<Capture>(capture) : nullptr),
        real_(captured_ ? nullptr : std::make_unique<Real>()) {}
  Device& device() { return captured_ ? static_cast<Device&>(*captured_) : *real_; }
  bool captured() const { return captured_ != nullptr; }
  bool capture_failed() const { return captured_ != nullptr && captured_->failed(); }

 private:
  std::unique_ptr<Capture> captured_;
  std::unique_ptr<Real> real_;
};

// A RigBackend over a ServoLink. The derived backend owns the device and
// the link (built with log_, which this base constructs first) and calls
// attach() from its constructor.
class ServoLinkBackend : public RigBackend {
 public:
  // --require-hardware fails here, nothing sent.
  bool connect() { return link_->ensure_connected() || !link_->fatal(); }

  hal::FrameSink& sink() override { return *output_; }
  bool stop(Tick /*last_tick*/) override {
    failsafe_sent_ = link_->send_failsafe();
    link_->close();
    return !link_->fatal();
  }
  bool output_ok() const override { return true; }  // a failed write is a reconnect, a fatal link stop()'s
  const char* write_failure() const override { return write_failure_.c_str(); }
  // "streamed: N frames sent to the <device><sent>, D dropped, R reconnects<counters>;
  // failsafe <failsafe>sent" (or "not sent (not connected)").
  std::string summary(bool stopped, std::uint32_t /*frames*/) const override {
    std::ostringstream s;
    s << (stopped ? "stopped" : "streamed") << ": " << link_->frames_sent() << " frames sent to the " << device_;
    sent_detail(s);
    s << ", " << link_->frames_dropped() << " dropped, " << link_->reconnects() << " reconnects";
    counters_detail(s);
    s << "; failsafe ";
    failsafe_detail(s);
    s << (failsafe_sent_ ? "sent" : "not sent (not connected)");
    return s.str();
  }

 protected:
  ServoLinkBackend(const BackendContext& c, const char* device)
      : log_(c.err), device_(device), write_failure_(std::string(device) + " write failed") {}
  void attach(const BoardConfig& board, ServoLink& link) {
    link_ = &link;
    output_ = std::make_unique<LinkServoOutput>(board, link);
  }
  // The summary's transport-specific words, each "" by default.
  virtual void sent_detail(std::ostream& /*s*/) const {}
  virtual void counters_detail(std::ostream& /*s*/) const {}
  virtual void failsafe_detail(std::ostream& /*s*/) const {}

  LinkLog log_;

 private:
  const char* device_;
  std::string write_failure_;
  ServoLink* link_ = nullptr;
  std::unique_ptr<LinkServoOutput> output_;
  bool failsafe_sent_ = false;
};

// The opener of a ServoLinkBackend: nullptr (exit 1) when the first connect
// is fatal; the link said why.
template <class Backend>
std::unique_ptr<RigBackend> open_servo_link_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<Backend>(context);
  if (backend->connect()) return backend;
  exit_code = firmware::kExitFailure;
  return nullptr;
}

}  // namespace mien::rig
