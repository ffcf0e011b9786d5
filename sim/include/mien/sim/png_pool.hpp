// PNG frames encoded and written off the rendering thread: render frame n+1
// while frame n is being compressed (PNG encoding costs several times the
// rendering of a 640x480 frame, docs/performance.md). Each file's bytes are
// what write_png writes, whatever the thread count, so renders stay
// byte-identical. The queue is bounded: submit() waits when the workers
// are behind, so memory stays at a few frames.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "mien/sim/image.hpp"

namespace mien::sim {

class PngPool {
 public:
  // threads: encoder threads (at least 1); queue_limit: frames waiting, at least 1.
  explicit PngPool(unsigned threads, std::size_t queue_limit = 4);
  ~PngPool();  // finishes what was submitted
  PngPool(const PngPool&) = delete;
  PngPool& operator=(const PngPool&) = delete;

  // false once a write has failed (error() says why); the frame is then dropped.
  bool submit(std::string path, Image image);
  // Waits for every submitted frame; false (with error) if any failed.
  bool finish(std::string& error);

  // The encoder threads for this machine: the hardware's cores less the
  // renderer's one, at least 1.
  static unsigned default_threads();

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable wake_, room_;
  std::deque<std::pair<std::string, Image>> queue_;
  std::size_t limit_;
  bool closing_ = false;
  std::string error_;
  std::vector<std::thread> threads_;
};

}  // namespace mien::sim
