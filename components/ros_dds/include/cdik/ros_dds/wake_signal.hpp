#pragma once
// Wakes a worker thread from DDS listener threads. The listeners only signal: all work (taking samples,
// calling the owner's callbacks, writing) happens on the worker, so a slow callback never stalls Fast DDS's
// receive threads, and a reply waiting for its reader to match never blocks discovery.

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace cdik::ros_dds {

class WakeSignal {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    condition_.notify_all();
  }

  /// Returns when notified (since the last wait) or after `timeout`; true if notified.
  bool waitFor(std::chrono::steady_clock::duration timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool notified = condition_.wait_for(lock, timeout, [this] { return pending_; });
    pending_ = false;
    return notified;
  }

 private:
  std::mutex mutex_;
  std::condition_variable condition_;
  bool pending_ = false;
};

}  // namespace cdik::ros_dds
