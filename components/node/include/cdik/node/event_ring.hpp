#pragma once
// A fixed-capacity single-producer single-consumer ring of plain records: how the loop tells the logging
// side what happened (state changes, overruns, late wake-ups) and hands its per-cycle timing records to the
// timing log, without formatting, allocating or locking. A full ring drops the new record and counts it.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace cdik::node {

template <typename T, std::size_t Capacity>
class EventRing {
  static_assert((Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");
  static_assert(std::is_trivially_copyable<T>::value, "records are copied as plain bytes");

 public:
  /// Producer. False (and counted in dropped()) when the consumer has fallen a whole ring behind.
  bool push(const T& record) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    records_[head & (Capacity - 1)] = record;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer. False when empty.
  bool pop(T& record) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    record = records_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, Capacity> records_{};
  std::atomic<std::uint64_t> head_{0};  // next record to write (producer)
  std::atomic<std::uint64_t> tail_{0};  // next record to read (consumer)
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace cdik::node
