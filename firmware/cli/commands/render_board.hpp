// `mien render FILE --board NAME -o DIR`: a preview of what a rig shows,
// from the same data `mien stream --board NAME` sends: the LED face's six
// MAX7219 modules as the chip model decodes the driver's GPIO edges, or one
// gauge per servo at the servo map's limited pulses. One picture per board
// tick (the frames the stream presents), as PNG frames, a contact sheet
// and a video (docs/simulator.md).
#pragma once
#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace mien::sim {
struct ContactFrame;
class VideoPipe;
}  // namespace mien::sim

namespace mien::cli {

struct BoardPreviewOptions {
  std::string board;  // a name, a folder or a board.toml (resolve_board)
  std::string file;   // the script
  std::string dir;
  int width = 640, height = 480;
  std::size_t contact_frames = 12;
  bool fps_given = false;  // --fps: frames are the board's ticks, so an error
};

// True when the board is the simulator (`mien render` draws the face as usual).
// Otherwise writes nothing when false is returned; code is the exit status.
bool render_board_preview(const BoardPreviewOptions& options, std::ostream& out, std::ostream& err, int& code);

// The end of a render, the face's (render.cpp) or a board's: DIR/contact.png
// from the thumbnails, the summary line on `out` (DIR: N frames ... at FPS
// fps, contact.png[, audio.wav][, video.mp4]) and the video closed. video
// was fed only when video_started; video_error holds why it did not start.
struct RenderEnd {
  const std::filesystem::path& dir;
  const std::string& name;  // DIR as the user wrote it
  std::size_t frames;
  unsigned fps;
  bool speaks;  // audio.wav was written
  const std::vector<sim::ContactFrame>& thumbnails;
  bool ffmpeg_found;
  bool video_started;
  sim::VideoPipe& video;
  std::string& video_error;
};
// The exit status: 0, or 1 when the contact sheet or the video failed.
int finish_render(const RenderEnd& end, std::ostream& out, std::ostream& err);

}  // namespace mien::cli
