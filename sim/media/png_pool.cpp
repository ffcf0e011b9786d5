#include "mien/sim/png_pool.hpp"

#include <algorithm>

#include "mien/sim/png.hpp"

namespace mien::sim {

PngPool::PngPool(unsigned threads, std::size_t queue_limit) : limit_(std::max<std::size_t>(1, queue_limit)) {
  for (unsigned i = 0; i < std::max(1u, threads); ++i) threads_.emplace_back([this] { work(); });
}

PngPool::~PngPool() {
  std::string ignored;
  finish(ignored);
}

unsigned PngPool::default_threads() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 1 ? cores - 1 : 1;
}

bool PngPool::submit(std::string path, Image image) {
  std::unique_lock<std::mutex> lock(mutex_);
  room_.wait(lock, [&] { return queue_.size() < limit_ || !error_.empty(); });
  if (!error_.empty() || closing_) return false;
  queue_.emplace_back(std::move(path), std::move(image));
  wake_.notify_one();
  return true;
}

bool PngPool::finish(std::string& error) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  error = error_;
  return error_.empty();
}

void PngPool::work() {
  for (;;) {
    std::pair<std::string, Image> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
      room_.notify_one();
    }
    std::string error;
    if (!write_png(job.first, job.second, error)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_.empty()) error_ = error;
      room_.notify_all();
    }
  }
}

}  // namespace mien::sim
