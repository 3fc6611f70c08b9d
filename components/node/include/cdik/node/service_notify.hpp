#pragma once
// systemd's notify protocol for deploy/systemd/cdik.service (Type=notify, WatchdogSec): READY=1 once the loop
// runs, WATCHDOG=1 while it is making cycles, STOPPING=1 when a stop begins. Without $NOTIFY_SOCKET (not under
// systemd) every call does nothing. Never called from the loop: a datagram to systemd is I/O.

#include <cstdint>
#include <mutex>

namespace cdik::node {

class ServiceNotifier {
 public:
  /// Reads $NOTIFY_SOCKET and $WATCHDOG_USEC (libsystemd's sd_watchdog_enabled) once.
  ServiceNotifier();

  void ready();
  /// From then on loopAlive() sends nothing: the loop still cycles while the stop winds down.
  void stopping();
  /// The loop made cycles since the last call (the status thread, at status.rate): sends WATCHDOG=1, at most
  /// four times per watchdog interval; nothing when the unit has no WatchdogSec.
  void loopAlive();

  /// The watchdog interval systemd asked for, in µs; 0: none.
  std::uint64_t watchdogIntervalUs() const { return watchdog_interval_us_; }

 private:
  std::uint64_t watchdog_interval_us_ = 0;
  // One lock for the check and the send: no WATCHDOG=1 can follow STOPPING=1.
  std::mutex mutex_;
  bool stopping_ = false;
  std::int64_t last_watchdog_ns_ = 0;
};

}  // namespace cdik::node
