#pragma once
// Wakes the loop when a pose arrives (loop.trigger: pose), with the timer as watchdog: a futex the loop
// waits on with an absolute CLOCK_MONOTONIC deadline (FUTEX_WAIT_BITSET), bumped by the DDS callback.
// notify() is one atomic increment plus one system call; it never blocks and takes no lock.

#include <atomic>
#include <cstdint>

namespace cdik::node {

/// The processor's spin-wait hint (x86 PAUSE, Arm YIELD): a busy-poll iteration that yields the core's
/// resources (and tells a hypervisor) without leaving the thread.
inline void cpuRelax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

class LoopWakeup {
 public:
  /// Any thread: a new input is there.
  void notify() noexcept;

  /// The current notification count; pass it to waitUntil() to wait for the next one.
  std::uint32_t sequence() const noexcept { return word_.load(std::memory_order_acquire); }

  /// Waits until sequence() differs from `seen` or CLOCK_MONOTONIC reaches `deadline_ns`.
  /// True when woken by notify(), false on the deadline.
  bool waitUntil(std::uint32_t seen, std::int64_t deadline_ns) noexcept;

  /// As waitUntil() but busy-polling (no system call but the vDSO clock): the CPU never goes idle.
  bool spinUntil(std::uint32_t seen, std::int64_t deadline_ns) const noexcept;

 private:
  std::atomic<std::uint32_t> word_{0};
};

}  // namespace cdik::node
