#pragma once
// What cdik-operator, cdik-listener and cdik-latency-bench share: the DDS options (domain, QoS file,
// participant profile, the loop period and jitter allowance every deadline is derived from), a participant
// with a publisher and a subscriber that tears itself down, waiting for conditions, stop signals, and a
// minimal JSON writer for machine-readable summaries.

#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cdik/node/dds_support.hpp"

namespace cdik::apps {

struct DdsOptions {
  int domain_id = 0;
  std::string qos_file;
  std::string participant_profile = "cdik_participant";
  double loop_rate = 125.0;           ///< Hz: the node's loop rate (deadlines are derived from it)
  double deadline_allowance = 0.004;  ///< s, as the node's qos.deadline_allowance
  /// DDS Security (--keystore, --enclave, --security-strategy; ROS_SECURITY_* apply over them): off unless a
  /// keystore is given here or ROS_SECURITY_ENABLE=true.
  ros_dds::SecurityConfig security;

  double deadline() const { return node::dds::derivedDeadline(1.0 / loop_rate, deadline_allowance); }
};

void addDdsOptions(CLI::App& app, DdsOptions& options);

/// A participant with one publisher and one subscriber; deleted (with everything in it) on destruction.
class AppParticipant {
 public:
  AppParticipant(const DdsOptions& options, const std::string& name);
  ~AppParticipant();
  AppParticipant(const AppParticipant&) = delete;
  AppParticipant& operator=(const AppParticipant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
};

/// SIGINT / SIGTERM set the returned flag.
const std::atomic<bool>& installStopSignals();

/// Polls `condition` every 2 ms until true (returns true), `timeout_s` passes or a stop signal arrives.
bool waitUntil(const std::function<bool()>& condition, double timeout_s);

/// p in [0, 1] of `values` (sorted in place); 0 when empty.
double percentile(std::vector<double>& values, double p);

/// A flat JSON object, written in insertion order.
class JsonObject {
 public:
  void number(const std::string& key, double value);
  void integer(const std::string& key, long long value);
  void boolean(const std::string& key, bool value);
  void text(const std::string& key, const std::string& value);
  void texts(const std::string& key, const std::vector<std::string>& values);
  void object(const std::string& key, const JsonObject& value);
  std::string str() const;
  /// Writes str() to `path`; throws std::runtime_error when it cannot.
  void save(const std::string& path) const;

 private:
  std::vector<std::string> entries_;
};

}  // namespace cdik::apps
