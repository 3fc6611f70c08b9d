#include "cdik/node/service_notify.hpp"

#include <systemd/sd-daemon.h>

#include <spdlog/spdlog.h>

#include <cstring>

#include "cdik/node/clock.hpp"

namespace cdik::node {
namespace {

void notify(const char* state) {
  // unset_environment 0: the environment stays as systemd set it (the status thread calls this too).
  const int result = sd_notify(0, state);
  if (result < 0) spdlog::warn("sd_notify({}) failed: {}", state, std::strerror(-result));
}

}  // namespace

ServiceNotifier::ServiceNotifier() {
  std::uint64_t interval_us = 0;
  if (sd_watchdog_enabled(0, &interval_us) > 0) watchdog_interval_us_ = interval_us;
}

void ServiceNotifier::ready() {
  notify("READY=1\nSTATUS=running");
}

void ServiceNotifier::stopping() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  notify("STOPPING=1\nSTATUS=stopping");
}

void ServiceNotifier::loopAlive() {
  if (watchdog_interval_us_ == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return;
  // systemd's advice is at least twice per interval; four leaves room for a late status thread.
  const std::int64_t now = monotonicNs();
  if (last_watchdog_ns_ != 0 && now - last_watchdog_ns_ < static_cast<std::int64_t>(watchdog_interval_us_) * 250) {
    return;
  }
  last_watchdog_ns_ = now;
  notify("WATCHDOG=1");
}

}  // namespace cdik::node
