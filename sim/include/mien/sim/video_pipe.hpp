// MP4 video through the `ffmpeg` program while the frames are being
// rendered: raw RGB frames on its stdin (a pipe, no shell), so encoding
// overlaps the rendering and ffmpeg decodes no PNGs. ffmpeg turns the same
// pixels into the same yuv420p, so the file's bytes equal those of
// encode_video on the PNGs of the same frames (checked with -bitexact).
// A writer thread feeds the pipe from a bounded queue: submit() waits only
// when ffmpeg is several frames behind.
#pragma once
#include <sys/types.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "mien/sim/image.hpp"

namespace mien::sim {

struct VideoStream {
  std::string ffmpeg;  // path of the ffmpeg program
  int width = 0, height = 0;
  int fps = 30;
  std::string audio;   // a WAV to mux in (already written), or ""
  std::string output;  // the .mp4; written via output + ".partial"
};

class VideoPipe {
 public:
  explicit VideoPipe(std::size_t queue_limit = 4);
  ~VideoPipe();  // abandons a stream not finished: no output, no .partial
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;

  // Runs ffmpeg; false (with error) when it cannot be started.
  bool start(const VideoStream& stream, std::string& error);
  // Queues one frame (stream.width × stream.height). Once ffmpeg has stopped
  // reading, frames are dropped; finish() then reports the failure.
  void submit(Image image);
  // Ends the stream and waits for ffmpeg; false (with error) if it failed.
  bool finish(std::string& error);
  // Stops ffmpeg and removes its partial output.
  void abandon();

 private:
  void feed();
  void stop_writer();

  std::mutex mutex_;
  std::condition_variable wake_, room_;
  std::deque<Image> queue_;
  std::size_t limit_;
  bool closing_ = false;
  bool broken_ = false;  // a write failed: ffmpeg stopped reading
  int fd_ = -1;          // the pipe's write end
  pid_t pid_ = -1;
  std::string partial_, output_;
  std::thread writer_;
};

}  // namespace mien::sim
