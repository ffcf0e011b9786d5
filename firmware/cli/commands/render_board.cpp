#include "commands/render_board.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <regex>
#include <system_error>
#include <vector>

#include "commands/internal_error.hpp"
#include "mien/compose/session.hpp"
#include "mien/firmware/rate_converter.hpp"
#include "mien/hal/fake_gpio_lines.hpp"
#include "mien/hal/max7219_model.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/rig/led_output.hpp"
#include "mien/rig/rig.hpp"
#include "mien/rig/servo_map.hpp"
#include "mien/sim/contact_sheet.hpp"
#include "mien/sim/led_preview.hpp"
#include "mien/sim/png.hpp"
#include "mien/sim/png_pool.hpp"
#include "mien/sim/servo_preview.hpp"
#include "mien/sim/video.hpp"
#include "mien/sim/video_pipe.hpp"
#include "mien/speech/wav.hpp"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;
using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

// Draws one presented frame.
using Painter = std::function<sim::Image(const Frame&)>;

// The LED face: the rig's LedOutput drives fake GPIO lines whose edges feed
// the MAX7219 chain model (an SPI board's as the pin changes its controller
// makes); the picture is what the model's modules show.
std::array<std::string, 3> led_pins(const rig::BoardConfig& b) {
  if (b.led.bus == rig::LedBus::spi) return rig::spi_pin_names(b.led.spi_device);
  return {b.led.din, b.led.clk, b.led.load};
}

class LedPainter {
 public:
  LedPainter(const rig::BoardConfig& board, int width, int height)
      : board_(board), lines_({led_pins(board)[0], led_pins(board)[1], led_pins(board)[2]}),
        chain_(board.led.chain.size(), hal::BitbangSpiBus::kMosi, hal::BitbangSpiBus::kSclk, hal::BitbangSpiBus::kCs),
        output_(board, lines_, led_pins(board)), width_(width), height_(height) {
    lines_.on_change([this](std::size_t line, bool high) { chain_.on_change(line, high); });
  }
  bool start(std::ostream& err) { return output_.start(err); }
  sim::Image operator()(const Frame& frame) {
    (void)output_.write(frame);
    std::vector<sim::LedModuleImage> modules(chain_.size());
    for (std::size_t m = 0; m < chain_.size(); ++m) {
      modules[m].place = static_cast<sim::LedPlace>(static_cast<unsigned>(board_.led.chain[m]));
      modules[m].chain_index = m;
      modules[m].rows = chain_.visible(m);
    }
    return sim::draw_led_face(modules, width_, height_);
  }

 private:
  const rig::BoardConfig& board_;
  hal::FakeGpioLines lines_;
  hal::Max7219Chain chain_;
  rig::LedOutput output_;
  int width_, height_;
};

// The servo head: the servo map's limited pulses, as ServoOutput sends them
// (armed from the failsafe position, as on the stream's first connect).
class ServoPainter {
 public:
  ServoPainter(const rig::BoardConfig& board, int width, int height)
      : mapper_(board.servos, board.tick_hz), width_(width), height_(height) {
    mapper_.rearm_from_failsafe();
    for (const rig::Servo& s : board.servos)
      gauges_.push_back({s.name, s.pulse_min_us, s.pulse_max_us, s.pulse_neutral_us, double(s.pulse_neutral_us)});
  }
  sim::Image operator()(const Frame& frame) {
    mapper_.map(frame, pulses_);
    for (std::size_t i = 0; i < gauges_.size(); ++i) gauges_[i].pulse_us = pulses_[i] / double(rig::kQusPerUs);
    return sim::draw_servo_gauges(gauges_, width_, height_);
  }

 private:
  rig::ServoMapper mapper_;
  std::vector<std::uint16_t> pulses_;
  std::vector<sim::ServoGauge> gauges_;
  int width_, height_;
};

std::string frame_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", index);
  return name;
}

void remove_old_frames(const fs::path& dir) {
  static const std::regex kFrame("frame_[0-9]{5}\\.png");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (std::regex_match(entry.path().filename().string(), kFrame)) fs::remove(entry.path(), ec);
}

// The frames `mien stream` presents (board tick k shows the engine frame
// at floor(k * script_hz / board_hz): the rig's rate converter).
bool presented_frames(const compose::LoadedScript& loaded, unsigned board_hz, std::vector<Frame>& frames,
                      std::ostream& err) {
  hal::MemoryFrameSink memory;
  firmware::RateConverter converter(memory, loaded.script.config.tick_hz, board_hz);
  const firmware::RunResult r = compose::play(loaded.script, converter);
  if (!ok(r.status)) {
    report_internal_error(r.status, err);
    return false;
  }
  frames = std::move(memory.frames);
  return true;
}

bool make_dir(const fs::path& dir, const std::string& name, std::ostream& err) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    err << "mien: cannot create " << name << ": " << (ec ? ec.message() : "not a directory") << '\n';
    return false;
  }
  return true;
}

// Paints each frame and hands it to the PNG pool (encoded and written on
// other threads) and, when ffmpeg runs, to the video pipe (encoded while
// the later frames are painted, as the 3D render does); keeps the contact
// sheet's thumbnails. false (reported) if a PNG could not be written.
bool paint_frames(const std::vector<Frame>& frames, const fs::path& dir, const BoardPreviewOptions& o,
                  unsigned tick_hz, const Painter& paint, sim::VideoPipe* video,
                  std::vector<sim::ContactFrame>& sheet, std::ostream& err) {
  const std::vector<std::size_t> sheet_at = sim::contact_indices(frames.size(), o.contact_frames);
  const int thumb = o.width >= 400 ? 3 : (o.width >= 200 ? 2 : 1);
  sim::PngPool pool(sim::PngPool::default_threads());
  for (std::size_t i = 0, next = 0; i < frames.size(); ++i) {
    sim::Image image = paint(frames[i]);
    if (next < sheet_at.size() && sheet_at[next] == i) {
      sheet.push_back({sim::downscale(image, thumb), double(frames[i].tick) / tick_hz});
      ++next;
    }
    if (video != nullptr) video->submit(image);
    if (!pool.submit((dir / frame_name(i)).string(), std::move(image))) break;  // finish() says why
  }
  std::string error;
  if (pool.finish(error)) return true;
  err << "mien: " << error << '\n';
  return false;
}

int write_preview(const BoardPreviewOptions& o, const compose::LoadedScript& loaded, unsigned board_hz,
                  const Painter& paint, std::ostream& out, std::ostream& err) {
  std::vector<Frame> frames;
  if (!presented_frames(loaded, board_hz, frames, err)) return kExitFailure;
  const fs::path dir(o.dir);
  if (!make_dir(dir, o.dir, err)) return kExitFailure;
  remove_old_frames(dir);
  std::error_code ec;
  fs::remove(dir / "video.mp4", ec);
  fs::remove(dir / "audio.wav", ec);
  const bool speaks = !loaded.speech.track.samples.empty();
  if (speaks && !speech::write_wav((dir / "audio.wav").string(), loaded.speech.track.samples,
                                   loaded.speech.track.sample_rate)) {
    err << "mien: cannot write " << (dir / "audio.wav").string() << '\n';
    return kExitFailure;
  }
  // ffmpeg reads the audio.wav written above and the raw frames as they are painted.
  const std::string ffmpeg = sim::find_on_path("ffmpeg");
  sim::VideoPipe video;
  std::string error;
  const bool video_started =
      !ffmpeg.empty() && video.start({ffmpeg, o.width, o.height, static_cast<int>(board_hz),
                                      speaks ? (dir / "audio.wav").string() : "", (dir / "video.mp4").string()},
                                     error);
  std::vector<sim::ContactFrame> sheet;
  if (!paint_frames(frames, dir, o, loaded.script.config.tick_hz, paint, video_started ? &video : nullptr, sheet,
                    err))
    return kExitFailure;
  return finish_render({dir, o.dir, frames.size(), board_hz, speaks, sheet, !ffmpeg.empty(), video_started, video, error},
                       out, err);
}

}  // namespace

int finish_render(const RenderEnd& r, std::ostream& out, std::ostream& err) {
  std::string error;
  if (!sim::write_png((r.dir / "contact.png").string(), sim::contact_sheet(r.thumbnails, 6), error)) {
    err << "mien: " << error << '\n';
    return kExitFailure;
  }
  out << r.name << ": " << r.frames << " frames (frame_00000.png ...) at " << r.fps << " fps, contact.png"
      << (r.speaks ? ", audio.wav" : "");
  if (!r.ffmpeg_found) {
    out << '\n';
    err << "mien: ffmpeg is not on PATH: no video.mp4 (frames, contact.png" << (r.speaks ? " and audio.wav" : "")
        << " are written)\n";
    return kExitOk;
  }
  if (!r.video_started || !r.video.finish(r.video_error)) {
    out << '\n';
    err << "mien: no video.mp4: " << r.video_error << '\n';
    return kExitFailure;
  }
  out << ", video.mp4\n";
  return kExitOk;
}

bool render_board_preview(const BoardPreviewOptions& o, std::ostream& out, std::ostream& err, int& code) {
  std::string path;
  rig::BoardConfig board;
  code = kExitBadInput;
  if (!rig::find_board(o.board, path, err) || !rig::load_board(path, board, err)) return false;
  if (board.transport == rig::Transport::sim) return true;
  if (board.transport != rig::Transport::led_gpio && !rig::drives_servos(board.transport)) {
    err << "mien: error: board '" << o.board << "' (transport " << rig::transport_name(board.transport)
        << ") has no preview; `mien render --board` draws sim, led-gpio and servo (hid, maestro, pca9685) boards\n";
    return false;
  }
  if (o.fps_given) {
    err << "mien: error: --fps does not apply to --board " << o.board << ": its frames are the board's "
        << board.tick_hz << " Hz ticks\n";
    return false;
  }
  compose::LoadedScript loaded;
  compose::SpeechOptions speech;
  speech.audio = true;
  if ((code = compose::load_for_run(o.file, speech, loaded, err)) != kExitOk) return false;
  if (rig::drives_servos(board.transport)) {
    ServoPainter servos(board, o.width, o.height);
    code = write_preview(o, loaded, board.tick_hz, std::ref(servos), out, err);
    return false;
  }
  auto led = std::make_unique<LedPainter>(board, o.width, o.height);
  if (!led->start(err)) {
    code = kExitFailure;
    return false;
  }
  code = write_preview(o, loaded, board.tick_hz, std::ref(*led), out, err);
  return false;
}

}  // namespace mien::cli
