// cdik_interop_stall_probe: a witness of host stalls for the interop scenarios. One thread per online CPU, pinned
// to it, SCHED_FIFO above every thread of the node and the Python peers (where the host allows it), wakes every
// millisecond on an absolute CLOCK_MONOTONIC timer and records each wake later than --threshold-ms. A wake that
// late at that priority is the host's doing (another VM's turn, the kernel, RT throttling): anything that
// delays the probe delays the node's loop at a lower priority in the same way. The scenario test explains a late
// command by a stall seen here at the same time, and counts the late commands no stall explains as cdik's.
// Runs until SIGINT / SIGTERM or --duration, then writes one JSON object to --out:
//   {"policy": "SCHED_FIFO 90" | "SCHED_OTHER (...)", "cpus": N, "period_ms": 1, "threshold_ms": T,
//    "wakes": W, "max_late_ms": M, "stalls": [{"cpu": c, "from": s, "to": s}, ...]}   (CLOCK_MONOTONIC, s)
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr std::size_t kMaxStallsPerCpu = 100'000;  // preallocated: a probe that allocates would stall itself

std::atomic<bool> g_stop{false};

void onSignal(int /*signal*/) {
  g_stop.store(true);
}

std::int64_t toNs(const timespec& time) {
  return static_cast<std::int64_t>(time.tv_sec) * 1'000'000'000 + time.tv_nsec;
}

timespec fromNs(std::int64_t ns) {
  timespec time{};
  time.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  time.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return time;
}

std::int64_t monotonicNs() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return toNs(now);
}

struct Stall {
  std::int64_t from_ns;  // the wake that was due
  std::int64_t to_ns;    // the wake that happened
};

struct CpuProbe {
  int cpu = 0;
  std::vector<Stall> stalls;
  std::int64_t max_late_ns = 0;
  std::uint64_t wakes = 0;
};

void probe(CpuProbe& state, std::int64_t threshold_ns, std::int64_t end_ns) {
  std::int64_t due = monotonicNs() + kPeriodNs;
  while (!g_stop.load(std::memory_order_relaxed) && due < end_ns) {
    const timespec wake = fromNs(due);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    const std::int64_t now = monotonicNs();
    const std::int64_t late = now - due;
    ++state.wakes;
    state.max_late_ns = std::max(state.max_late_ns, late);
    if (late > threshold_ns && state.stalls.size() < kMaxStallsPerCpu) state.stalls.push_back({due, now});
    due += kPeriodNs;
    if (due < now) due = now + kPeriodNs;  // after a stall, on from now (no burst of catch-up wakes)
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cdik_interop_stall_probe: records the host's stalls (wakes of a top-priority thread per CPU late "
      "by more than a threshold)"};
  std::string out;
  double duration_s = 600.0;
  double threshold_ms = 2.0;
  int priority = 90;
  app.add_option("--out", out, "the JSON file written at the end")->required();
  app.add_option("--duration", duration_s, "s to run at most (SIGINT / SIGTERM end it sooner)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threshold-ms", threshold_ms, "a wake later than this is a stall, ms")->check(CLI::PositiveNumber);
  app.add_option("--priority", priority, "SCHED_FIFO priority of the probe threads")->check(CLI::Range(1, 99));
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  const long cpu_count = sysconf(_SC_NPROCESSORS_ONLN);
  std::vector<CpuProbe> probes(static_cast<std::size_t>(std::max(1L, cpu_count)));
  for (std::size_t i = 0; i < probes.size(); ++i) {
    probes[i].cpu = static_cast<int>(i);
    probes[i].stalls.reserve(kMaxStallsPerCpu);
  }
  const std::int64_t threshold_ns = static_cast<std::int64_t>(threshold_ms * 1e6);
  const std::int64_t end_ns = monotonicNs() + static_cast<std::int64_t>(duration_s * 1e9);
  std::string policy = "SCHED_FIFO " + std::to_string(priority);
  std::vector<std::thread> threads;
  for (CpuProbe& state : probes) {
    threads.emplace_back([&state, threshold_ns, end_ns] { probe(state, threshold_ns, end_ns); });
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    CPU_SET(state.cpu, &cpus);
    pthread_setaffinity_np(threads.back().native_handle(), sizeof(cpus), &cpus);
    sched_param parameters{};
    parameters.sched_priority = priority;
    const int error = pthread_setschedparam(threads.back().native_handle(), SCHED_FIFO, &parameters);
    if (error != 0) policy = std::string("SCHED_OTHER (SCHED_FIFO refused: ") + std::strerror(error) + ")";
  }
  std::cout << "stall probe: " << probes.size() << " CPU(s), " << policy << ", threshold " << threshold_ms << " ms"
            << std::endl;
  for (std::thread& thread : threads) thread.join();

  std::ofstream json(out);
  json << std::setprecision(15) << "{\"policy\": \"" << policy << "\", \"cpus\": " << probes.size()
       << ", \"period_ms\": 1, \"threshold_ms\": " << threshold_ms;
  std::uint64_t wakes = 0;
  std::int64_t max_late_ns = 0;
  for (const CpuProbe& state : probes) {
    wakes += state.wakes;
    max_late_ns = std::max(max_late_ns, state.max_late_ns);
  }
  json << ", \"wakes\": " << wakes << ", \"max_late_ms\": " << static_cast<double>(max_late_ns) * 1e-6
       << ", \"stalls\": [";
  bool first = true;
  for (const CpuProbe& state : probes) {
    for (const Stall& stall : state.stalls) {
      json << (first ? "" : ", ") << "{\"cpu\": " << state.cpu
           << ", \"from\": " << static_cast<double>(stall.from_ns) * 1e-9
           << ", \"to\": " << static_cast<double>(stall.to_ns) * 1e-9 << "}";
      first = false;
    }
  }
  json << "]}\n";
  if (!json) {
    std::cerr << "stall probe: cannot write " << out << "\n";
    return 1;
  }
  std::cout << "stall probe: " << wakes << " wakes, longest late " << static_cast<double>(max_late_ns) * 1e-6
            << " ms -> " << out << std::endl;
  return 0;
}
