#include "cdik/node/loop_wakeup.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <ctime>

#include "cdik/node/clock.hpp"

namespace cdik::node {
namespace {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t), "the futex word is the atomic itself");

std::uint32_t* futexWord(std::atomic<std::uint32_t>& word) {
  return reinterpret_cast<std::uint32_t*>(&word);
}

}  // namespace

void LoopWakeup::notify() noexcept {
  word_.fetch_add(1, std::memory_order_release);
  syscall(SYS_futex, futexWord(word_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

bool LoopWakeup::waitUntil(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  // FUTEX_WAIT_BITSET takes an absolute timeout on CLOCK_MONOTONIC (no FUTEX_CLOCK_REALTIME flag): the same
  // clock and the same absolute-deadline semantics as the timer mode's clock_nanosleep.
  const timespec deadline = toTimespec(deadline_ns);
  for (;;) {
    if (word_.load(std::memory_order_acquire) != seen) return true;
    const long result = syscall(SYS_futex, futexWord(word_), FUTEX_WAIT_BITSET_PRIVATE, seen, &deadline, nullptr,
                                FUTEX_BITSET_MATCH_ANY);
    if (result == 0) continue;         // woken (or spuriously): re-check the word
    if (errno == EAGAIN) return true;  // the word changed before we slept
    if (errno == ETIMEDOUT) return word_.load(std::memory_order_acquire) != seen;
    if (errno == EINTR) continue;
    // Anything else (should not happen): sleep to the deadline so the loop keeps its period as a timer.
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    return word_.load(std::memory_order_acquire) != seen;
  }
}

bool LoopWakeup::spinUntil(std::uint32_t seen, std::int64_t deadline_ns) const noexcept {
  for (;;) {
    if (word_.load(std::memory_order_acquire) != seen) return true;
    if (monotonicNs() >= deadline_ns) return false;
    cpuRelax();
  }
}

}  // namespace cdik::node
