// sim and file boards (transports "sim", "file"): the frames as CSV at the
// board's rate, on stdout or into the capture (the sim renderer is wired to
// its board by the simulator's own commands).
#include <cstdio>
#include <memory>
#include <string>

#include "mien/hal/file_sinks.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig_backend.hpp"

namespace mien::rig {
namespace {

class CsvBackend final : public RigBackend {
 public:
  explicit CsvBackend(const BackendContext& c)
      : out_(c.capture != nullptr ? c.capture : stdout), csv_(out_, c.engine_hz) {}

  bool start() { return csv_.write_header(); }
  hal::FrameSink& sink() override { return csv_; }
  bool stop(Tick /*last_tick*/) override {
    flushed_ = std::fflush(out_) == 0;
    return true;
  }
  bool output_ok() const override { return flushed_; }
  const char* write_failure() const override { return "cannot write the frames"; }
  std::string summary(bool /*stopped*/, std::uint32_t /*frames*/) const override { return ""; }

 private:
  std::FILE* out_;
  hal::CsvFrameSink csv_;
  bool flushed_ = false;
};

}  // namespace

std::unique_ptr<RigBackend> open_csv_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<CsvBackend>(context);
  if (backend->start()) return backend;
  context.err << "mien: cannot write the frames\n";
  exit_code = firmware::kExitFailure;
  return nullptr;
}

}  // namespace mien::rig
