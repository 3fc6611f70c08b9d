#pragma once
// A ROS 2 parameter server on a plain Fast DDS participant:
//  - the six rcl_interfaces services on rq/<node>/<srv>Request / rr/<node>/<srv>Reply, as rmw_fastrtps puts
//    them on the wire, so `ros2 param list|get|set|describe /cdik` works from a ROS 2 machine on Fast DDS;
//  - /parameter_events (rt/parameter_events): new_parameters = all at start(), changed_parameters on every
//    accepted change;
//  - the parameter topic for peers of any DDS vendor: rcl_interfaces/msg/Parameter samples on
//    rt/<node>/parameter_updates, each answered by a cdik_msgs/msg/ParameterUpdateResult on
//    rt/<node>/parameter_update_results (see README.md, "Parameter topic").
//
// Threading: the server owns one worker thread. Every request and update is handled there, one at a time,
// and every callback (apply, on_rejected, on_changed) runs there, never concurrently with another. DDS
// listener threads only wake the worker. The callbacks must not block for long (the node's apply hands the
// new configuration to its loop wait-free). The value getters may be called from any thread.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cdik/parameters/parameter_declaration.hpp"
#include "cdik/parameters/parameter_store.hpp"
#include "cdik/parameters/parameter_value.hpp"

namespace cdik::ros_dds {
class NodeGraphAnnouncer;
}  // namespace cdik::ros_dds

namespace cdik::parameters {

/// Where a set came from, for the node's status topic and log.
enum class UpdateSource { kSetParameters, kSetParametersAtomically, kParameterTopic };
const char* updateSourceName(UpdateSource source);

struct ParameterRejection {
  std::string name;
  std::string reason;
  UpdateSource source;
};

struct ParameterServerCallbacks {
  /// Required. Validates a batch the table has accepted and applies all of it, or refuses all of it.
  ApplyBatch apply;
  /// Optional: every refused parameter (by the table or by apply), e.g. for the node's status topic. When set,
  /// the callback reports it (the server logs a refusal only without one, so that it is logged once).
  std::function<void(const ParameterRejection&)> on_rejected;
  /// Optional: every accepted batch, after the stored values changed.
  std::function<void(const std::vector<NamedValue>&, UpdateSource)> on_changed;
};

struct ParameterServerOptions {
  std::string node_namespace = "/";
  std::string node_name = "cdik";
  /// How long a reply waits for its client's reply reader to match before it is written anyway.
  std::chrono::milliseconds reply_match_timeout{2000};
  /// The vendor-neutral parameter topic; off leaves only the services.
  bool parameter_topic = true;
};

class ParameterServer {
 public:
  /// Creates every endpoint (throws std::runtime_error naming the one that failed) and, when `announcer` is
  /// given, adds their GUIDs to the node's ros_discovery_info entry. Nothing is served before start().
  /// `initial_values` override the declared defaults (e.g. a scene file's parameters, the loop rate);
  /// throws std::invalid_argument for a bad table or value.
  ParameterServer(eprosima::fastdds::dds::DomainParticipant* participant, ParameterServerOptions options,
                  std::vector<ParameterDeclaration> declarations, std::map<std::string, ParameterValue> initial_values,
                  ParameterServerCallbacks callbacks, ros_dds::NodeGraphAnnouncer* announcer = nullptr);
  /// Stops the worker and deletes the endpoints (and removes them from the announcer, which must outlive
  /// the server).
  ~ParameterServer();
  ParameterServer(const ParameterServer&) = delete;
  ParameterServer& operator=(const ParameterServer&) = delete;

  /// Publishes the start-up ParameterEvent (every parameter as new) and starts the worker. Call once.
  void start();
  /// Stops serving (idempotent); the destructor calls it.
  void stop();

  const std::string& nodeFullyQualifiedName() const;
  std::optional<ParameterValue> value(const std::string& name) const;
  std::vector<NamedValue> values() const;

  /// The server's own endpoints (what it registered with the announcer).
  std::vector<eprosima::fastrtps::rtps::GUID_t> readerGuids() const;
  std::vector<eprosima::fastrtps::rtps::GUID_t> writerGuids() const;

  /// Readers matched with the /parameter_events writer; a test may wait for one before start() so that it
  /// sees the start-up event (the topic is VOLATILE, as in ROS).
  std::size_t parameterEventReaderCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::parameters
