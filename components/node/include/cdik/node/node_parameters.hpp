#pragma once
// The node's runtime parameters: a ParameterServer (components/parameters) and a NodeGraphAnnouncer on the
// node's own participant, so that the node is `/cdik` in `ros2 node list`, answers the six ROS 2 parameter
// services, reads the vendor-neutral parameter topic and publishes /parameter_events.
//
// Declared: every controller tunable (controllerParameterDeclarations(), from the one declaration
// cdik::core::controllerParameterSpecs(); loop_rate read-only) with the values the node started with, and the
// read-only string arrays `robots` (the scene's chain names) and `topics` (the node's ROS topics).
//
// An accepted set goes to CdikNode::requestConfig() (wait-free; the loop adopts it at its next cycle
// boundary and reports how many cycles after the receipt on /cdik/status). A refused one (by the table: type,
// range, read-only, NaN, unknown name; or by the node) is reported to the node's RejectionReporter: the
// status topic's last rejected input ("parameter <name> (<service>)") and the log.
//
// Threading: every callback runs on the server's one worker thread; nothing here touches the loop.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cdik/node/node.hpp"

namespace cdik::node {

struct NodeParametersOptions {
  /// Wait up to this long in start() for a /parameter_events reader before the start-up event is written
  /// (the topic is VOLATILE, as in ROS: only readers already matched see it). 0: do not wait.
  std::chrono::milliseconds await_event_reader{0};
};

class NodeParameters {
 public:
  /// Creates the announcer and the server on node.participant() (throws std::runtime_error naming an entity
  /// that cannot be created). Nothing is served before start(). `node` must outlive this object, and this
  /// object must be destroyed before node.stop() deletes the participant.
  NodeParameters(CdikNode& node, NodeParametersOptions options = {});
  ~NodeParameters();
  NodeParameters(const NodeParameters&) = delete;
  NodeParameters& operator=(const NodeParameters&) = delete;

  /// Publishes the start-up ParameterEvent (every parameter as new) and starts serving.
  void start();
  /// Stops serving (idempotent; the destructor calls it).
  void stop();

  /// The node's topics as reported by the read-only parameter `topics`.
  static std::vector<std::string> nodeTopics(const CdikNode& node);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::node
