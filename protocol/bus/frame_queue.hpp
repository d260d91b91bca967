#pragma once
// Received frames handed from a transport's I/O thread to its user.

#include "protocol/codec.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace pta::protocol {

class FrameQueue {
public:
  /// Frames beyond this are dropped (a node that stops reading must not grow without bound); counted.
  static constexpr std::size_t capacity = 65536;

  void push(const CanFrame& frame) {
    {
      const std::lock_guard lock(mutex_);
      if (frames_.size() >= capacity) {
        ++overflowed_;
        return;
      }
      frames_.push_back(frame);
    }
    ready_.notify_one();
  }
  void close(const std::string& why) {
    {
      const std::lock_guard lock(mutex_);
      if (error_.empty()) error_ = why;
      closed_ = true;
    }
    ready_.notify_all();
  }
  std::optional<CanFrame> pop(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    // No wait at all for a zero timeout: a timed wait that has already expired still sleeps for the timer slack
    // (50 us), which made an in-process run poll at 3 x 50 us per period.
    if (timeout > std::chrono::nanoseconds(0))
      ready_.wait_for(lock, timeout, [&] { return !frames_.empty() || closed_; });
    if (frames_.empty()) return std::nullopt;
    const CanFrame frame = frames_.front();
    frames_.pop_front();
    return frame;
  }
  [[nodiscard]] bool closed() const {
    const std::lock_guard lock(mutex_);
    return closed_;
  }
  [[nodiscard]] std::uint64_t overflowed() const {
    const std::lock_guard lock(mutex_);
    return overflowed_;
  }
  [[nodiscard]] std::string error() const {
    const std::lock_guard lock(mutex_);
    return error_;
  }

private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<CanFrame> frames_;
  bool closed_ = false;
  std::string error_;
  std::uint64_t overflowed_ = 0;
};

} // namespace pta::protocol
