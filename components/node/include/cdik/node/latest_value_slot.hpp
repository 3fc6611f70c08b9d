#pragma once
// Latest-value slots: how a DDS callback hands the newest sample to the loop without either side ever
// waiting. A triple buffer: the producer fills its private back buffer and swaps it with the shared middle
// one in a single atomic exchange; the consumer swaps the middle one into its private front buffer when the
// "fresh" bit says there is something new. Both sides are wait-free and copy T by assignment only (T must
// not allocate when assigned: fixed-size and max-size Eigen types, PODs). Older values are overwritten:
// this is a latest-value handoff, not a queue.

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

namespace cdik::node {

/// One producer thread, one consumer thread.
template <typename T>
class LatestValueSlot {
 public:
  LatestValueSlot() = default;
  explicit LatestValueSlot(const T& initial) { buffers_.fill(initial); }
  LatestValueSlot(const LatestValueSlot&) = delete;
  LatestValueSlot& operator=(const LatestValueSlot&) = delete;

  /// Producer: the buffer to fill before publish(). Not seen by the consumer until published.
  T& back() noexcept { return buffers_[back_]; }

  /// Producer: makes back() the latest value (overwriting an unconsumed older one).
  void publish() noexcept {
    back_ = static_cast<std::uint8_t>(
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel) & kIndexMask);
  }

  /// Producer: copy + publish in one call.
  void publish(const T& value) noexcept {
    back() = value;
    publish();
  }

  /// Consumer: takes the latest published value into front() if there is a new one. True when it did.
  bool update() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = static_cast<std::uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask);
    return true;
  }

  /// Consumer: the value taken by the last successful update() (or the initial value).
  const T& front() const noexcept { return buffers_[front_]; }

  /// Either side: whether a value is waiting for the consumer (a hint; it may change right after).
  bool hasFresh() const noexcept { return (middle_.load(std::memory_order_relaxed) & kFresh) != 0; }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> buffers_{};
  std::uint8_t back_ = 0;                // producer-owned index
  std::atomic<std::uint8_t> middle_{1};  // shared index + fresh bit
  std::uint8_t front_ = 2;               // consumer-owned index
};

/// Several producer threads (e.g. DDS receive threads of different transports), one consumer. The producers
/// are serialised by a mutex; the consumer side is the wait-free one of LatestValueSlot and never touches it.
template <typename T>
class SharedLatestValueSlot {
 public:
  SharedLatestValueSlot() = default;
  explicit SharedLatestValueSlot(const T& initial) : slot_(initial) {}

  /// Producer: `fill(T&)` writes the new value in place, under the producer lock.
  template <typename Fill>
  void publishWith(Fill&& fill) {
    std::lock_guard<std::mutex> lock(producer_mutex_);
    fill(slot_.back());
    slot_.publish();
  }

  void publish(const T& value) {
    publishWith([&](T& back) { back = value; });
  }

  bool update() noexcept { return slot_.update(); }
  const T& front() const noexcept { return slot_.front(); }
  bool hasFresh() const noexcept { return slot_.hasFresh(); }

 private:
  std::mutex producer_mutex_;
  LatestValueSlot<T> slot_;
};

}  // namespace cdik::node
