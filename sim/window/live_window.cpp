#include "mien/sim/live_window.hpp"

#include <SDL.h>

#include <cstdio>

#include "mien/sim/face_renderer.hpp"

namespace mien::sim {
namespace {

// Owns the SDL objects; destroys them in reverse order.
struct SdlSession {
  SDL_Window* window = nullptr;
  SDL_Renderer* renderer = nullptr;
  SDL_Texture* texture = nullptr;
  SDL_AudioDeviceID audio = 0;
  bool audio_subsystem = false;
  ~SdlSession() {
    if (audio != 0) SDL_CloseAudioDevice(audio);
    if (audio_subsystem) SDL_QuitSubSystem(SDL_INIT_AUDIO);
    if (texture != nullptr) SDL_DestroyTexture(texture);
    if (renderer != nullptr) SDL_DestroyRenderer(renderer);
    if (window != nullptr) SDL_DestroyWindow(window);
    SDL_Quit();
  }
};

double wall_seconds() {
  return static_cast<double>(SDL_GetPerformanceCounter()) / static_cast<double>(SDL_GetPerformanceFrequency());
}

// Script time: the audio device's play position while it plays, the wall
// clock (continuing from the last audio time) otherwise; while paused it stands.
class ScriptClock {
 public:
  ScriptClock(SDL_AudioDeviceID audio, const LiveAudio& track) : audio_(audio), track_(track) {}

  void restart() {
    if (audio_ != 0) {
      SDL_ClearQueuedAudio(audio_);
      queued_bytes_ = static_cast<Uint32>(track_.samples.size() * sizeof(std::int16_t));
      SDL_QueueAudio(audio_, track_.samples.data(), queued_bytes_);
      SDL_PauseAudioDevice(audio_, paused_ ? 1 : 0);
    }
    base_t_ = 0;
    base_wall_ = wall_seconds();
  }

  void set_paused(bool paused) {
    if (paused == paused_) return;
    base_t_ = now();
    base_wall_ = wall_seconds();
    paused_ = paused;
    if (audio_ != 0) SDL_PauseAudioDevice(audio_, paused ? 1 : 0);
  }
  bool paused() const { return paused_; }

  double now() {
    if (paused_) return base_t_;
    if (audio_ != 0) {
      const Uint32 left = SDL_GetQueuedAudioSize(audio_);
      if (left > 0) {
        const double played = static_cast<double>(queued_bytes_ - left) / sizeof(std::int16_t);
        base_t_ = played / track_.sample_rate;
        base_wall_ = wall_seconds();
        return base_t_;
      }
    }
    return base_t_ + (wall_seconds() - base_wall_);
  }

 private:
  SDL_AudioDeviceID audio_;
  const LiveAudio& track_;
  Uint32 queued_bytes_ = 0;
  double base_t_ = 0, base_wall_ = 0;
  bool paused_ = false;
};

SDL_AudioDeviceID open_audio(SdlSession& sdl, const LiveAudio& script, std::string& driver) {
  if (script.samples.empty()) return 0;
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) return 0;
  sdl.audio_subsystem = true;
  SDL_AudioSpec want{};
  want.freq = script.sample_rate;
  want.format = AUDIO_S16SYS;
  want.channels = 1;
  want.samples = 1024;
  SDL_AudioSpec have{};
  sdl.audio = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (sdl.audio != 0) driver = SDL_GetCurrentAudioDriver() != nullptr ? SDL_GetCurrentAudioDriver() : "?";
  return sdl.audio;
}

std::uint32_t to_us(double seconds) { return static_cast<std::uint32_t>(static_cast<std::uint64_t>(seconds * 1e6)); }

}  // namespace

struct LiveWindow::State final : hal::Clock {
  LiveWindowOptions options;
  LiveAudio audio;
  double duration_s = 0;
  unsigned fps = 1;
  LiveWindowReport report;
  SdlSession sdl;
  std::unique_ptr<FaceRenderer> face;
  std::unique_ptr<ScriptClock> script_clock;
  double opened_wall = 0;
  bool quit = false, restart = false;
  std::uint32_t skip_us = 0;  // after quit or restart: the clock jumps to each deadline so the run ends at once
  hal::SimFrame last;         // the newest frame shown to the window, drawn or not
  bool last_drawn = true;

  bool stopping() const { return quit || restart; }

  // Keys and the quit-after timer.
  void poll_events() {
    SDL_Event e;
    while (SDL_PollEvent(&e) != 0) {
      if (e.type == SDL_QUIT) quit = true;
      if (e.type != SDL_KEYDOWN) continue;
      switch (e.key.keysym.sym) {
        case SDLK_q:
        case SDLK_ESCAPE: quit = true; break;
        case SDLK_SPACE: script_clock->set_paused(!script_clock->paused()); break;
        case SDLK_r: restart = true; break;
        default: break;
      }
    }
    // Not before the first frame is up: on a loaded machine opening the
    // window and drawing may take longer than the time asked for.
    if (options.quit_after_s > 0 && report.frames_presented > 0 && wall_seconds() - opened_wall >= options.quit_after_s)
      quit = true;
  }

  std::uint32_t now_us() override { return stopping() ? skip_us : to_us(script_clock->now()); }
  void wait_until_us(std::uint32_t deadline_us) override {
    for (;;) {
      poll_events();
      if (stopping()) {
        if (static_cast<std::int32_t>(deadline_us - skip_us) > 0) skip_us = deadline_us;
        return;
      }
      const std::uint32_t now = to_us(script_clock->now());
      if (static_cast<std::int32_t>(deadline_us - now) <= 0) return;
      skip_us = now;
      SDL_Delay(1);
    }
  }

  void present(const hal::SimFrame& frame) {
    Params p;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = frame.value[i];
    const Image& image = face->render(p);
    SDL_UpdateTexture(sdl.texture, nullptr, image.rgb.data(), image.width * 3);
    SDL_RenderClear(sdl.renderer);
    SDL_RenderCopy(sdl.renderer, sdl.texture, nullptr, nullptr);
    SDL_RenderPresent(sdl.renderer);
    ++report.frames_presented;
    char title[96];
    std::snprintf(title, sizeof title, "mien  %.2f s / %.2f s%s  (space pause, r restart, q quit)", frame.time_s,
                  duration_s, script_clock->paused() ? "  paused" : "");
    SDL_SetWindowTitle(sdl.window, title);
  }
};

LiveWindow::LiveWindow() : state_(std::make_unique<State>()) {}
LiveWindow::~LiveWindow() = default;

bool LiveWindow::open(const LiveWindowOptions& options, LiveAudio audio, double duration_s, unsigned fps,
                      std::string& error) {
  State& s = *state_;
  s.options = options;
  s.audio = std::move(audio);
  s.duration_s = duration_s;
  s.fps = fps == 0 ? 1 : fps;
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_EVENTS) != 0) {
    error = std::string("cannot open a window: ") + SDL_GetError();
    return false;
  }
  SdlSession& sdl = s.sdl;
  sdl.window = SDL_CreateWindow("mien", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options.width, options.height,
                                SDL_WINDOW_SHOWN);
  if (sdl.window != nullptr) sdl.renderer = SDL_CreateRenderer(sdl.window, -1, 0);
  if (sdl.renderer != nullptr)
    sdl.texture = SDL_CreateTexture(sdl.renderer, SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING, options.width,
                                    options.height);
  if (sdl.texture == nullptr) {
    error = std::string("cannot open a window: ") + SDL_GetError();
    return false;
  }
  std::string driver;
  const SDL_AudioDeviceID device = open_audio(sdl, s.audio, driver);
  s.report.clock = device != 0 ? "audio (" + driver + ")" : "wall";
  SDL_GetWindowSize(sdl.window, &s.report.width, &s.report.height);
  s.face = std::make_unique<FaceRenderer>(options.width, options.height);
  s.script_clock = std::make_unique<ScriptClock>(device, s.audio);
  s.opened_wall = wall_seconds();
  return true;
}

hal::Clock& LiveWindow::clock() { return *state_; }

void LiveWindow::start() {
  state_->restart = false;
  state_->skip_us = 0;
  state_->script_clock->restart();
}

bool LiveWindow::show(const hal::SimFrame& frame) {
  State& s = *state_;
  if (s.stopping()) return false;
  s.last = frame;
  s.last_drawn = s.script_clock->now() < static_cast<double>(frame.index + 1) / s.fps;
  if (!s.last_drawn) return true;
  s.present(frame);
  // Events once per frame drawn, not per frame skipped: pumping the X
  // server can take longer than a tick, and would make every next frame late.
  s.poll_events();
  return !s.stopping();
}

bool LiveWindow::hold() {
  State& s = *state_;
  if (!s.last_drawn) s.present(s.last);
  s.last_drawn = true;
  if (s.options.exit_at_end) s.quit = true;
  while (!s.stopping()) {
    s.poll_events();
    SDL_Delay(5);
  }
  return !s.quit;
}

bool LiveWindow::restart_requested() const { return state_->restart && !state_->quit; }
bool LiveWindow::closing() const { return state_->quit; }
const LiveWindowReport& LiveWindow::report() const { return state_->report; }

}  // namespace mien::sim
