#include "mien/sim/video_pipe.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

extern char** environ;

namespace mien::sim {
namespace {

// ffmpeg's command line: raw rgb24 frames on stdin, then the options
// encode_video uses (libx264 veryfast, crf 23 by default, yuv420p, even
// sizes, -bitexact), so the same frames give the same file.
std::vector<std::string> ffmpeg_args(const VideoStream& s, const std::string& partial) {
  std::vector<std::string> args = {s.ffmpeg, "-y", "-nostdin", "-loglevel", "error", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-s", std::to_string(s.width) + "x" + std::to_string(s.height),
                                   "-framerate", std::to_string(s.fps), "-i", "pipe:0"};
  if (!s.audio.empty()) args.insert(args.end(), {"-i", s.audio});
  args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
                           "-pix_fmt", "yuv420p", "-bitexact"});
  if (!s.audio.empty()) args.insert(args.end(), {"-c:a", "aac", "-shortest"});
  args.insert(args.end(), {"-f", "mp4", partial});
  return args;
}

// All of data to fd; false on an error (EPIPE when the reader has gone).
bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

int wait_exit(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

VideoPipe::VideoPipe(std::size_t queue_limit) : limit_(std::max<std::size_t>(1, queue_limit)) {}

VideoPipe::~VideoPipe() { abandon(); }

bool VideoPipe::start(const VideoStream& stream, std::string& error) {
  partial_ = stream.output + ".partial";
  output_ = stream.output;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    error = std::string("cannot make a pipe for ffmpeg: ") + std::strerror(errno);
    return false;
  }
  // A bigger pipe (a frame or so; the default is 64 KiB) means fewer
  // switches between the writer and ffmpeg; the size is only a hint.
  ::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);  // dup2 clears close-on-exec
  std::vector<std::string> args = ffmpeg_args(stream, partial_);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int spawned = ::posix_spawn(&pid_, stream.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    pid_ = -1;
    error = "cannot run " + stream.ffmpeg + ": " + std::strerror(spawned);
    return false;
  }
  fd_ = fds[1];
  closing_ = false;
  broken_ = false;
  writer_ = std::thread([this] { feed(); });
  return true;
}

void VideoPipe::submit(Image image) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (fd_ < 0) return;
  room_.wait(lock, [&] { return queue_.size() < limit_ || broken_; });
  if (broken_) return;
  queue_.push_back(std::move(image));
  wake_.notify_one();
}

void VideoPipe::feed() {
  // A write to a pipe whose reader has exited raises SIGPIPE in the writing
  // thread: blocked here, the write fails with EPIPE instead.
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  for (;;) {
    Image frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing, nothing left
      frame = std::move(queue_.front());
      queue_.pop_front();
      room_.notify_one();
    }
    if (!write_all(fd_, frame.rgb.data(), frame.rgb.size())) {
      std::lock_guard<std::mutex> lock(mutex_);
      broken_ = true;
      queue_.clear();
      room_.notify_all();
      return;
    }
  }
}

void VideoPipe::stop_writer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (fd_ >= 0) ::close(fd_);  // end of the stream for ffmpeg
  fd_ = -1;
}

bool VideoPipe::finish(std::string& error) {
  if (pid_ < 0) {
    error = "ffmpeg was not started";
    return false;
  }
  stop_writer();
  const int exit = wait_exit(pid_);
  pid_ = -1;
  std::error_code ec;
  if (exit != 0 || broken_) {
    std::filesystem::remove(partial_, ec);
    error = exit != 0 ? "ffmpeg failed (exit status " + std::to_string(exit) + ")" : "ffmpeg stopped reading frames";
    return false;
  }
  std::filesystem::rename(partial_, output_, ec);
  if (ec) {
    std::filesystem::remove(partial_, ec);
    error = "cannot write " + output_ + ": " + ec.message();
    return false;
  }
  return true;
}

void VideoPipe::abandon() {
  if (pid_ < 0) return;
  ::kill(pid_, SIGTERM);
  stop_writer();
  wait_exit(pid_);
  pid_ = -1;
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
}

}  // namespace mien::sim
