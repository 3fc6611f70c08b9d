#pragma once
// spdlog, asynchronous: log calls format and enqueue; one background thread writes to stderr. The queue
// overwrites its oldest entries when full, so a burst of log lines never blocks the thread that logs. The
// loop itself never logs: it hands plain event records to the status thread, which logs them (event_ring.hpp).

#include <string>

namespace cdik::node {

/// Installs the asynchronous default logger named `name` at `level` (trace .. off). Idempotent.
void setupAsyncLogging(const std::string& name, const std::string& level);

/// Flushes and stops the logging thread (call last, after every thread that logs has stopped).
void shutdownLogging();

}  // namespace cdik::node
