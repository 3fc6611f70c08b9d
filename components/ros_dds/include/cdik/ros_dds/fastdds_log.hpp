#pragma once
// Fast DDS's own log (its EPROSIMA_LOG_* entries: a transport that cannot open, a security plugin refusing a
// participant or one of its endpoints) routed to spdlog, so that it reaches the process's log with its format
// and level rather than Fast DDS's stdout consumer. Fast DDS calls consumers on its own logging thread, never on
// the thread that called the DDS API, so a slow log sink cannot delay a write.
//
// Entries of the SECURITY category are what an operator of a secured system looks for ("who was refused, and
// why"): they are logged as warnings starting "DDS security refused:". So is Fast DDS's discovery error for a
// remote endpoint its security manager refused ("Security manager returns an error for reader <local GUID>"),
// with the topic of the local endpoint it was refused for, which Fast DDS leaves out.

#include <fastdds/rtps/common/Guid.h>

#include <string>

namespace cdik::ros_dds {

/// Remembers the topic of a local reader or writer, for the log lines that name only its GUID (entities.cpp
/// calls it for every endpoint it creates). Thread-safe.
void nameLocalEndpoint(const eprosima::fastrtps::rtps::GUID_t& guid, const std::string& topic);
void forgetLocalEndpoint(const eprosima::fastrtps::rtps::GUID_t& guid);

/// Replaces Fast DDS's log consumers with one that writes to spdlog's default logger, at Fast DDS's verbosity
/// (errors by default: its warnings are mostly a peer's unknown vendor parameters). Idempotent.
void routeFastDdsLogToSpdlog();

}  // namespace cdik::ros_dds
