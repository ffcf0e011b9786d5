// Single-producer single-consumer ring buffer with fixed capacity (ETL
// pattern: APIs take RingBufferBase<T>&, RingBuffer<T, N> holds the storage).
//
// Policy, the same on every board:
//  * overrun: push() on a full ring refuses (returns false) and counts it;
//    nothing is overwritten. The engine therefore stalls rather than drop
//    frames: Engine::step() returns Status::ring_full before doing any work.
//  * underrun: pop() on an empty ring returns false and counts it; the output
//    stage decides what to show (the hosted loops never underrun: they
//    produce before they consume; a real-time sink repeats its last frame).
// Indices are free-running uint32 counters; the producer owns write_, the
// consumer read_, so an ISR may consume while the main loop produces.
#pragma once
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace mien {

template <typename T>
class RingBufferBase {
 public:
  RingBufferBase(const RingBufferBase&) = delete;
  RingBufferBase& operator=(const RingBufferBase&) = delete;

  std::size_t capacity() const { return capacity_; }
  std::size_t size() const {
    return write_.load(std::memory_order_acquire) - read_.load(std::memory_order_acquire);
  }
  bool empty() const { return size() == 0; }
  bool full() const { return size() >= capacity_; }

  bool push(const T& item) {
    const std::uint32_t w = write_.load(std::memory_order_relaxed);
    if (w - read_.load(std::memory_order_acquire) >= capacity_) {
      ++overruns_;
      return false;
    }
    storage_[w % capacity_] = item;
    write_.store(w + 1, std::memory_order_release);
    return true;
  }

  bool pop(T& out) {
    const std::uint32_t r = read_.load(std::memory_order_relaxed);
    if (write_.load(std::memory_order_acquire) == r) {
      ++underruns_;
      return false;
    }
    out = storage_[r % capacity_];
    read_.store(r + 1, std::memory_order_release);
    return true;
  }

  void clear() {
    read_.store(0, std::memory_order_relaxed);
    write_.store(0, std::memory_order_relaxed);
    overruns_ = 0;
    underruns_ = 0;
  }

  std::uint32_t overruns() const { return overruns_; }
  std::uint32_t underruns() const { return underruns_; }

 protected:
  RingBufferBase(T* storage, std::uint32_t capacity) : storage_(storage), capacity_(capacity) {}
  ~RingBufferBase() = default;

 private:
  T* storage_;
  std::uint32_t capacity_;
  std::atomic<std::uint32_t> write_{0};
  std::atomic<std::uint32_t> read_{0};
  std::uint32_t overruns_ = 0;   // counted by the producer side
  std::uint32_t underruns_ = 0;  // counted by the consumer side
};

namespace detail {
// Storage as a base constructed before RingBufferBase, so its address is
// taken from a live object.
template <typename T, std::size_t N>
struct RingStorage {
  std::array<T, N> items_{};
};
}  // namespace detail

template <typename T, std::size_t N>
class RingBuffer : private detail::RingStorage<T, N>, public RingBufferBase<T> {
  // A power of two, so the free-running uint32 indices stay consistent
  // when they wrap (after 2^32 frames: 497 days at 100 Hz).
  static_assert(N > 0 && (N & (N - 1)) == 0 && N <= (std::size_t{1} << 30), "ring capacity: a power of two");

 public:
  RingBuffer() : RingBufferBase<T>(this->items_.data(), static_cast<std::uint32_t>(N)) {}
};

}  // namespace mien
