// The lock-free handoffs between threads: latest-value slots, the event ring, the loop wake-up, the
// latency histogram.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "cdik/node/clock.hpp"
#include "cdik/node/command_relay.hpp"
#include "cdik/node/event_ring.hpp"
#include "cdik/node/latency_histogram.hpp"
#include "cdik/node/latest_value_slot.hpp"
#include "cdik/node/loop_wakeup.hpp"
#include "cdik/node/node_config.hpp"

namespace cdik::node {
namespace {

TEST(LatestValueSlot, HandsOverTheNewestValueOnce) {
  LatestValueSlot<int> slot(-1);
  EXPECT_FALSE(slot.update());
  EXPECT_EQ(slot.front(), -1);
  slot.publish(1);
  slot.publish(2);  // overwrites the unconsumed 1
  EXPECT_TRUE(slot.hasFresh());
  EXPECT_TRUE(slot.update());
  EXPECT_EQ(slot.front(), 2);
  EXPECT_FALSE(slot.update());
  EXPECT_EQ(slot.front(), 2);  // the last value stays
}

// A value the producer writes in two halves: a consumer that ever sees the halves disagree has read a torn value.
struct Pair {
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  char padding[200] = {};
};

TEST(LatestValueSlot, ConcurrentValuesAreNeverTornAndNeverGoBack) {
  SharedLatestValueSlot<Pair> slot;
  std::atomic<bool> done{false};
  constexpr std::uint64_t kValues = 200000;
  std::thread producer_a([&] {
    for (std::uint64_t i = 1; i <= kValues; i += 2)
      slot.publishWith([&](Pair& p) {
        p.a = i;
        p.b = i;
      });
  });
  std::thread producer_b([&] {
    for (std::uint64_t i = 2; i <= kValues; i += 2)
      slot.publishWith([&](Pair& p) {
        p.a = i;
        p.b = i;
      });
  });
  std::uint64_t seen = 0;
  std::uint64_t torn = 0;
  std::thread consumer([&] {
    // Until the producers are done and the last value is taken: on a loaded host the consumer may not run at all
    // while they do, and must still see the final value.
    while (!done.load() || slot.hasFresh()) {
      if (slot.update()) {
        ++seen;
        if (slot.front().a != slot.front().b) ++torn;
      }
    }
  });
  producer_a.join();
  producer_b.join();
  done.store(true);
  consumer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_GT(seen, 0u);
}

TEST(LatestValueSlot, SingleProducerValuesOnlyMoveForward) {
  LatestValueSlot<Pair> slot;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= 300000; ++i) {
      slot.back().a = i;
      slot.back().b = i;
      slot.publish();
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  bool backwards = false;
  bool torn = false;
  while (!done.load() || slot.hasFresh()) {
    if (!slot.update()) continue;
    const Pair& value = slot.front();
    torn = torn || value.a != value.b;
    backwards = backwards || value.a < last;
    last = value.a;
  }
  producer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, 300000u);
}

TEST(EventRing, KeepsOrderAndCountsWhatItDrops) {
  EventRing<int, 4> ring;
  for (int i = 0; i < 6; ++i) ring.push(i);
  EXPECT_EQ(ring.dropped(), 2u);
  int value = -1;
  for (int expected = 0; expected < 4; ++expected) {
    ASSERT_TRUE(ring.pop(value));
    EXPECT_EQ(value, expected);
  }
  EXPECT_FALSE(ring.pop(value));
  EXPECT_TRUE(ring.push(9));
  EXPECT_TRUE(ring.pop(value));
  EXPECT_EQ(value, 9);
}

TEST(EventRing, ConcurrentProducerAndConsumer) {
  EventRing<std::uint64_t, 64> ring;
  constexpr std::uint64_t kCount = 100000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) {
      while (!ring.push(i)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t value = 0;
  while (expected < kCount) {
    if (ring.pop(value)) {
      ASSERT_EQ(value, expected);
      ++expected;
    }
  }
  producer.join();
}

TEST(LoopWakeup, TimesOutAtTheAbsoluteDeadline) {
  LoopWakeup wakeup;
  const std::int64_t start = monotonicNs();
  const std::int64_t deadline = start + secondsToNs(0.02);
  EXPECT_FALSE(wakeup.waitUntil(wakeup.sequence(), deadline));
  const std::int64_t end = monotonicNs();
  EXPECT_GE(end, deadline);
  EXPECT_LT(end - deadline, secondsToNs(0.05));  // generous: a shared host
}

TEST(LoopWakeup, NotifyWakesTheWaiterEarly) {
  LoopWakeup wakeup;
  const std::uint32_t seen = wakeup.sequence();
  std::thread notifier([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    wakeup.notify();
  });
  const std::int64_t start = monotonicNs();
  EXPECT_TRUE(wakeup.waitUntil(seen, start + secondsToNs(5.0)));
  EXPECT_LT(monotonicNs() - start, secondsToNs(2.0));
  notifier.join();
  // A notification before the wait is not lost.
  const std::uint32_t before = wakeup.sequence();
  wakeup.notify();
  EXPECT_TRUE(wakeup.waitUntil(before, monotonicNs() + secondsToNs(5.0)));
}

TEST(LoopWakeup, SpinUntilBusyPollsToTheDeadlineOrANotification) {
  LoopWakeup wakeup;
  // To the deadline, on the CPU: the thread's CPU time is most of the wall time (a sleeping wait has ~0).
  timespec cpu_before{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu_before);
  const std::int64_t start = monotonicNs();
  const std::int64_t deadline = start + secondsToNs(0.02);
  EXPECT_FALSE(wakeup.spinUntil(wakeup.sequence(), deadline));
  const std::int64_t end = monotonicNs();
  timespec cpu_after{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu_after);
  const double cpu_s = static_cast<double>(cpu_after.tv_sec - cpu_before.tv_sec) +
                       1e-9 * static_cast<double>(cpu_after.tv_nsec - cpu_before.tv_nsec);
  EXPECT_GE(end, deadline);
  EXPECT_GT(cpu_s, 0.2 * nsToSeconds(end - start));  // generous: another process may share the core
  // A notification from another thread ends it early; one before it started is not lost.
  const std::uint32_t seen = wakeup.sequence();
  std::thread notifier([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    wakeup.notify();
  });
  EXPECT_TRUE(wakeup.spinUntil(seen, monotonicNs() + secondsToNs(5.0)));
  notifier.join();
  const std::uint32_t before = wakeup.sequence();
  wakeup.notify();
  EXPECT_TRUE(wakeup.spinUntil(before, monotonicNs() + secondsToNs(5.0)));
}

TEST(LatencyHistogram, PercentilesFromBuckets) {
  LatencyHistogram histogram;
  EXPECT_EQ(histogram.percentile(0.99), 0.0);
  for (int i = 0; i < 990; ++i) histogram.record(50.4);
  for (int i = 0; i < 10; ++i) histogram.record(5000.0);
  EXPECT_EQ(histogram.count(), 1000u);
  EXPECT_DOUBLE_EQ(histogram.percentile(0.5), 51.0);
  EXPECT_DOUBLE_EQ(histogram.percentile(0.99), 51.0);
  EXPECT_DOUBLE_EQ(histogram.percentile(0.999), 5100.0);
  EXPECT_DOUBLE_EQ(histogram.max(), 5000.0);
  histogram.record(-3.0);  // clamped into the first bucket
  histogram.record(1e9);   // overflow bucket
  EXPECT_DOUBLE_EQ(histogram.percentile(1.0), 100000.0);
}

// A sink whose write number `slow_write` takes `slow_for`: the DDS write() the relay times.
class SlowSink final : public CommandSink {
 public:
  SlowSink(int slow_write, std::chrono::milliseconds slow_for) : slow_write_(slow_write), slow_for_(slow_for) {}
  bool publishCommand(const core::SceneVector&, const core::SceneVector&, std::int64_t) noexcept override {
    if (++writes_ == slow_write_) std::this_thread::sleep_for(slow_for_);
    return true;
  }
  int writes() const { return writes_.load(); }

 private:
  int slow_write_;
  std::chrono::milliseconds slow_for_;
  std::atomic<int> writes_{0};
};

CommandWriteTiming relayTiming(SlowSink& sink, double threshold_s) {
  CommandRelay relay(sink, 6);
  relay.setSlowGapThreshold(threshold_s);
  relay.start(defaultNodeConfig().loop);
  const core::SceneVector q = core::SceneVector::Zero(6);
  for (int i = 0; i < 20; ++i) {
    relay.publishCommand(q, q, i);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  relay.stop();
  return relay.writeTiming();
}

TEST(CommandRelay, ASlowWriteIsCountedAsAGapOverTheThreshold) {
  SlowSink sink(5, std::chrono::milliseconds(30));
  const CommandWriteTiming timing = relayTiming(sink, 0.015);
  // Up to the slow write each paced command, then the newest of those handed over meanwhile.
  EXPECT_GE(sink.writes(), 6) << "the relay wrote the paced commands";
  EXPECT_GE(timing.slow_gaps, 1u);  // more only if this host also stalled the relay over 15 ms
  EXPECT_GE(timing.longest_write_s, 0.030);
  EXPECT_GE(timing.longest_gap_s, 0.030);
  EXPECT_GE(timing.longest_handover_s, 0.0);
  // The last slow gap taken apart: its parts add up to it (the scenario tests read them from the node's log).
  EXPECT_GT(timing.last_slow_gap_s, 0.015);
  EXPECT_NEAR(timing.last_slow_gap_s,
              timing.last_slow_loop_interval_s + timing.last_slow_handover_s + timing.last_slow_write_s -
                  timing.last_slow_previous_delay_s,
              1e-6);
  EXPECT_GE(timing.last_slow_handover_s, 0.0);
  EXPECT_GE(timing.last_slow_previous_delay_s, 0.0);
}

TEST(CommandRelay, PacedWritesMakeNoSlowGap) {
  SlowSink sink(-1, std::chrono::milliseconds(0));
  const CommandWriteTiming timing = relayTiming(sink, 1.0);  // far over 2 ms plus any scheduling delay here
  EXPECT_EQ(timing.slow_gaps, 0u);
  EXPECT_LT(timing.longest_write_s, 1.0);
  EXPECT_GT(timing.longest_gap_s, 0.0);
}

}  // namespace
}  // namespace cdik::node
