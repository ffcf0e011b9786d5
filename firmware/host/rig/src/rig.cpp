// open_rig: what every transport shares (rig.hpp); the transports are in
// *_backend.cpp.
#include "mien/rig/rig.hpp"

#include <csignal>
#include <cstdlib>
#include <filesystem>

#include "mien/firmware/exit_codes.hpp"

#ifndef MIEN_BOARDS_DIR
#define MIEN_BOARDS_DIR "boards"
#endif

namespace mien::rig {

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitInterrupted;
using firmware::kExitOk;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) { g_stop.store(true); }

std::string boards_dir() {
  const char* env = std::getenv("MIEN_BOARDS_DIR");
  return env != nullptr && env[0] != '\0' ? env : MIEN_BOARDS_DIR;
}

// Each transport's backend.
BackendOpener opener_of(Transport t) {
  switch (t) {
    case Transport::hid: return open_hid_backend;
    case Transport::led_gpio: return open_led_backend;
    case Transport::maestro: return open_maestro_backend;
    case Transport::pca9685: return open_pca9685_backend;
    case Transport::sim:
    case Transport::file: return open_csv_backend;
    case Transport::semihosting: return nullptr;
  }
  return nullptr;
}

}  // namespace

bool find_board(const std::string& b, std::string& path, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(b, ec)) {
    path = b;
    return true;
  }
  if (fs::is_regular_file(fs::path(b) / "board.toml", ec)) {
    path = (fs::path(b) / "board.toml").string();
    return true;
  }
  const fs::path homes[] = {fs::path(boards_dir()), fs::path(boards_dir()) / "rigs"};
  for (const fs::path& home : homes) {
    const fs::path named = home / b / "board.toml";
    if (fs::is_regular_file(named, ec)) {
      path = named.string();
      return true;
    }
  }
  std::string known;
  for (const fs::path& home : homes)
    for (const auto& e : fs::directory_iterator(home, ec))
      if (fs::is_regular_file(e.path() / "board.toml", ec))
        known += (known.empty() ? "" : ", ") + e.path().filename().string();
  err << "mien: error: no board '" << b << "' (not a board.toml, nor a folder of " << boards_dir() << " or "
      << (homes[1]).string() << "); boards: " << (known.empty() ? "none found" : known) << '\n';
  return false;
}

bool load_board(const std::string& path, BoardConfig& config, std::ostream& err) {
  auto board = read_board(path);
  if (!board) {
    for (const Diagnostic& d : board.error()) err << format_diagnostic(path, d) << '\n';
    return false;
  }
  config = std::move(board).value();
  return true;
}

// OUT.partial, renamed to OUT when the run succeeded.
class CaptureFile {
 public:
  explicit CaptureFile(std::string out) : out_(std::move(out)), partial_(out_ + ".partial") {}
  ~CaptureFile() { discard(); }
  CaptureFile(const CaptureFile&) = delete;
  CaptureFile& operator=(const CaptureFile&) = delete;
  bool open(std::ostream& err) {
    file_ = std::fopen(partial_.c_str(), "wb");
    if (file_ == nullptr) err << "mien: cannot write " << out_ << '\n';
    return file_ != nullptr;
  }
  std::FILE* get() const { return file_; }
  bool commit(std::ostream& err) {
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    std::error_code ec;
    if (ok) std::filesystem::rename(partial_, out_, ec);
    if (!ok || ec) {
      err << "mien: cannot write " << out_ << '\n';
      discard();
      return false;
    }
    committed_ = true;
    return true;
  }
  void discard() {
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    if (!committed_) std::filesystem::remove(partial_, ec);
  }

 private:
  std::string out_, partial_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

Rig::Rig(const BoardConfig& board, const RigOptions& options, std::ostream& err) : err_(err) {
  open_status_ = open(board, options);
}

Rig::~Rig() {
  backend_.reset();  // the hardware released before the signal handlers are restored
  if (previous_int_ != nullptr || previous_term_ != nullptr) {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
}

int Rig::open(const BoardConfig& board, const RigOptions& options) {
  if (!options.capture.empty()) {
    capture_ = std::make_unique<CaptureFile>(options.capture);
    if (!capture_->open(err_)) return kExitFailure;
  }
  // A capture runs on simulated time unless realtime: the file is the same either way.
  clock_ = capture_ != nullptr && !options.realtime ? static_cast<hal::Clock*>(&simulated_) : &steady_;
  g_stop.store(false);
  previous_int_ = std::signal(SIGINT, on_interrupt);
  previous_term_ = std::signal(SIGTERM, on_interrupt);
  const BackendOpener opener = opener_of(board.transport);
  if (opener == nullptr) {
    err_ << "mien: board " << board.name << " runs bare metal and plays a cue from its flash; build its image with "
         << "the cortex-m4 preset (docs/cue-format.md), there is nothing to stream to\n";
    return kExitBadInput;
  }
  const BackendContext context{board, *clock_, options.engine_hz, capture_ ? capture_->get() : nullptr,
                               options.require_hardware, err_};
  int status = kExitFailure;
  backend_ = opener(context, status);
  if (backend_ == nullptr) return status;
  converter_ = std::make_unique<firmware::RateConverter>(backend_->sink(), options.engine_hz, board.tick_hz);
  return kExitOk;
}

bool Rig::stopped() const { return g_stop.load(); }

bool Rig::write(const Frame& frame) { return !stopped() && converter_->write(frame); }

int Rig::finish(const firmware::RunResult& run, Tick last_tick) {
  if (!backend_->stop(last_tick)) return kExitFailure;
  const bool stop = stopped();
  if (!ok(run.status)) {
    err_ << "mien: internal error: " << status_name(run.status) << " after validation\n";
    return kExitFailure;
  }
  if ((run.sink_failed && !stop) || !backend_->output_ok()) {
    err_ << "mien: " << backend_->write_failure() << '\n';
    return kExitFailure;
  }
  const std::string summary = backend_->summary(stop, converter_->forwarded());
  if (!summary.empty()) err_ << "mien: " << summary << '\n';
  if (backend_->stuck()) {
    // A write still blocked in the kernel (~5 s timeout) uses the device:
    // leave without destroying it.
    err_ << std::flush;
    std::_Exit(stop ? kExitInterrupted : kExitFailure);
  }
  if (capture_ != nullptr && (backend_->capture_failed() || !capture_->commit(err_))) return kExitFailure;
  return stop ? kExitInterrupted : kExitOk;
}

OpenedRig open_rig(const BoardConfig& board, const RigOptions& options, std::ostream& err) {
  OpenedRig opened;
  opened.rig = std::make_unique<Rig>(board, options, err);
  opened.exit_code = opened.rig->open_status();
  if (opened.exit_code != kExitOk) opened.rig.reset();
  return opened;
}

}  // namespace mien::rig
