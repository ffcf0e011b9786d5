// `mien render FILE -o DIR [--size WxH] [--fps N]`: DIR/frame_NNNNN.png per
// frame, DIR/contact.png (frames labelled with their times), DIR/audio.wav
// when the script speaks, DIR/video.mp4 through ffmpeg when it is on PATH
// (fed the raw frames while they are rendered, the WAV written first).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <system_error>
#include <unordered_set>

#include "mien/sim/contact_sheet.hpp"
#include "mien/sim/face_renderer.hpp"
#include "mien/sim/png.hpp"
#include "mien/sim/png_pool.hpp"
#include "mien/sim/video.hpp"
#include "mien/sim/video_pipe.hpp"
#include "mien/speech/wav.hpp"
#include "commands/render_board.hpp"
#include "commands/render_stills.hpp"
#include "commands/sim.hpp"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;

std::string frame_name(std::uint32_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05u.png", index);
  return name;
}

// Renders each frame the sim backend shows and hands it to the PNG pool
// (encoded and written on other threads) and, when there is one, to the
// video pipe; keeps the thumbnails the contact sheet needs.
class PngDisplay final : public hal::SimDisplay {
 public:
  PngDisplay(const fs::path& dir, int width, int height, std::uint32_t total, std::vector<std::size_t> sheet,
             sim::VideoPipe* video, std::ostream& err)
      : dir_(dir), face_(width, height), total_(total), err_(err), progress_(::isatty(STDERR_FILENO) == 1),
        video_(video) {
    sheet_.insert(sheet.begin(), sheet.end());
    thumb_factor_ = width >= 400 ? 3 : (width >= 200 ? 2 : 1);
  }

  bool show(const hal::SimFrame& frame) override {
    sim::Params params;
    for (std::size_t p = 0; p < params.size(); ++p) params[p] = frame.value[p];
    const sim::Image& image = face_.render(params);
    if (!pool_.submit((dir_ / frame_name(frame.index)).string(), image)) return false;  // finish() says why
    if (video_ != nullptr) video_->submit(image);
    if (sheet_.count(frame.index) != 0) thumbs_.push_back({sim::downscale(image, thumb_factor_), frame.time_s});
    ++written_;
    if (progress_) draw_progress();
    return true;
  }

  // Waits for the PNGs; false (reported on err) if one could not be written.
  bool finish() {
    if (progress_) err_ << '\n';
    std::string error;
    if (pool_.finish(error)) return true;
    err_ << "mien: " << error << '\n';
    return false;
  }
  const std::vector<sim::ContactFrame>& thumbnails() const { return thumbs_; }
  std::uint32_t written() const { return written_; }

 private:
  void draw_progress() {
    constexpr int kBar = 30;
    const int filled = total_ == 0 ? kBar : static_cast<int>(static_cast<long>(written_) * kBar / total_);
    err_ << "\rrender [" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(kBar - filled), '.') << "] " << written_ << '/' << total_ << std::flush;
  }

  fs::path dir_;
  sim::FaceRenderer face_;
  std::uint32_t total_;
  std::ostream& err_;
  bool progress_;
  sim::VideoPipe* video_;  // or nullptr: no video
  int thumb_factor_ = 1;
  std::unordered_set<std::size_t> sheet_;
  std::vector<sim::ContactFrame> thumbs_;
  std::uint32_t written_ = 0;
  sim::PngPool pool_{sim::PngPool::default_threads()};
};

// Frames of an earlier render would join this one's video: remove them.
void remove_old_frames(const fs::path& dir) {
  static const std::regex kFrame("frame_[0-9]{5}\\.png");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (std::regex_match(entry.path().filename().string(), kFrame)) fs::remove(entry.path(), ec);
  }
}

bool write_audio(const fs::path& path, const compose::SpeechTrack& track, std::ostream& err) {
  if (const auto st = speech::write_wav(path.string(), track.samples, track.sample_rate); !st) {
    err << "mien: " << st.error().message << '\n';
    return false;
  }
  return true;
}

}  // namespace

int run_render(const RenderOptions& o, std::ostream& out, std::ostream& err) {
  SimDefaults defaults;  // the sim board's [sim]; flags override
  if (!sim_defaults(defaults, err)) return firmware::kExitBadInput;
  int width = defaults.width, height = defaults.height;
  if (o.size_given && !parse_size(o.size, width, height, err)) return firmware::kExitBadInput;
  if (!o.board.empty()) {
    int code = 0;
    if (!render_board_preview({o.board, o.file, o.dir, width, height, o.contact_frames, o.fps != 0}, out, err, code))
      return code;
  }
  if (o.stills) return render_stills({o.file, o.dir, width, height}, out, err);
  compose::LoadedScript loaded;
  compose::SpeechOptions options;
  options.audio = true;
  if (const int code = compose::load_for_run(o.file, options, loaded, err); code != firmware::kExitOk) return code;
  const script::Script& script = loaded.script;
  const unsigned fps = o.fps != 0 ? o.fps : defaults.fps != 0 ? defaults.fps : script.config.tick_hz;

  const fs::path dir(o.dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    err << "mien: cannot create " << o.dir << ": " << (ec ? ec.message() : "not a directory") << '\n';
    return firmware::kExitFailure;
  }
  remove_old_frames(dir);

  const bool speaks = !loaded.speech.track.samples.empty();
  fs::remove(dir / "audio.wav", ec);
  fs::remove(dir / "video.mp4", ec);
  if (speaks && !write_audio(dir / "audio.wav", loaded.speech.track, err)) return firmware::kExitFailure;
  // The video is encoded while the frames are rendered (ffmpeg reads the
  // audio.wav written above).
  const std::string ffmpeg = sim::find_on_path("ffmpeg");
  sim::VideoPipe video;
  std::string video_error;
  const bool video_started =
      !ffmpeg.empty() &&
      video.start({ffmpeg, width, height, static_cast<int>(fps), speaks ? (dir / "audio.wav").string() : "",
                   (dir / "video.mp4").string()},
                  video_error);

  std::uint32_t total = 0;
  while (hal::SimFrameSink::tick_of(total, script.config.tick_hz, fps) <= script.last_tick) ++total;
  PngDisplay display(dir, width, height, total, sim::contact_indices(total, o.contact_frames),
                     video_started ? &video : nullptr, err);
  hal::SimFrameSink sink(script.config.tick_hz, fps, display);
  const firmware::RunResult r = compose::play(script, sink);
  if (!display.finish() || r.sink_failed) return firmware::kExitFailure;
  if (!ok(r.status)) {
    err << "mien: internal error: the engine rejected a rehearsed plan\n";
    return firmware::kExitFailure;
  }

  return finish_render({dir, o.dir, display.written(), fps, speaks, display.thumbnails(), !ffmpeg.empty(), video_started,
                        video, video_error},
                       out, err);
}

}  // namespace mien::cli
