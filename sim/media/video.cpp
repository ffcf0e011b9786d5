#include "mien/sim/video.hpp"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <vector>

extern char** environ;

namespace mien::sim {

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return {};
}

bool encode_video(const VideoJob& job, std::string& error) {
  const std::string partial = job.output + ".partial";
  std::vector<std::string> args = {job.ffmpeg, "-y", "-nostdin", "-loglevel", "error",
                                   "-framerate", std::to_string(job.fps), "-i", job.frame_pattern};
  if (!job.audio.empty()) {
    args.insert(args.end(), {"-i", job.audio});
  }
  // yuv420p needs even sizes: pad by one pixel when a side is odd.
  // libx264's veryfast preset, same quality setting (crf 23) as the default
  // (medium): ffmpeg alone on examples/minute.xml's 1,801 frames takes
  // 11.7 s of CPU instead of 17.1 s, and writes a smaller file here.
  args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
                           "-pix_fmt", "yuv420p", "-bitexact"});
  if (!job.audio.empty()) args.insert(args.end(), {"-c:a", "aac", "-shortest"});
  args.insert(args.end(), {"-f", "mp4", partial});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, job.ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    error = "cannot run " + job.ffmpeg + ": " + std::strerror(spawned);
    return false;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = "lost the ffmpeg process";
      return false;
    }
  }
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(partial, ec);
    error = "ffmpeg failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  std::filesystem::rename(partial, job.output, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    error = "cannot write " + job.output + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace mien::sim
