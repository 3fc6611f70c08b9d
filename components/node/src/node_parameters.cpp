#include "cdik/node/node_parameters.hpp"

#include <spdlog/spdlog.h>

#include <thread>

#include "cdik/node/realtime_setup.hpp"
#include "cdik/parameters/controller_parameters.hpp"
#include "cdik/parameters/parameter_server.hpp"
#include "cdik/ros_dds/node_graph.hpp"

namespace cdik::node {

namespace params = cdik::parameters;

struct NodeParameters::Impl {
  Impl(CdikNode& node_in, NodeParametersOptions options_in)
      : node(node_in),
        options(options_in),
        pending(node.currentConfig()),
        announcer(node.participant(), node.config().node.ros_namespace, node.config().node.name,
                  node.config().node.ros_distro) {
    const EndpointGuids guids = node.endpointGuids();
    announcer.addEntities(guids.readers, guids.writers);

    std::vector<params::ParameterDeclaration> declarations = params::controllerParameterDeclarations();
    std::vector<std::string> robots;
    for (const core::ChainModel& chain : node.model().chains) robots.push_back(chain.name);
    declarations.push_back(params::readOnlyParameter("robots", robots, "the robots' chain names (the scene's)"));
    declarations.push_back(
        params::readOnlyParameter("topics", nodeTopics(node), "the node's ROS topics (fixed at start-up)"));

    params::ParameterServerCallbacks callbacks;
    callbacks.apply = [this](const std::vector<params::NamedValue>& batch) { return apply(batch); };
    callbacks.on_rejected = [this](const params::ParameterRejection& rejection) {
      this->node.rejections().reportRejection(
          "parameter " + rejection.name + " (" + params::updateSourceName(rejection.source) + ")", rejection.reason);
    };
    params::ParameterServerOptions server_options;
    server_options.node_namespace = node.config().node.ros_namespace;
    server_options.node_name = node.config().node.name;
    server = std::make_unique<params::ParameterServer>(node.participant(), server_options, std::move(declarations),
                                                       params::controllerParameterValues(pending), std::move(callbacks),
                                                       &announcer);
  }

  // Worker thread only. All or nothing: the table has checked the batch; the controller config checks the
  // combination (validate()), the node its own rules (read-only fields, hold_timeout >= one period); only
  // when all agree does `pending` change, so it always equals what the loop runs or is about to run.
  params::SetOutcome apply(const std::vector<params::NamedValue>& batch) {
    core::ControllerConfig next = pending;
    params::SetOutcome outcome = params::applyToControllerConfig(next, batch);
    if (!outcome.successful) return outcome;
    const std::string why = node.requestConfig(next);
    if (!why.empty()) return params::SetOutcome::rejected(why);
    pending = next;
    return params::SetOutcome::accepted();
  }

  CdikNode& node;
  NodeParametersOptions options;
  core::ControllerConfig pending;         // touched only by the constructor and the server's worker
  ros_dds::NodeGraphAnnouncer announcer;  // outlives the server (declared before it)
  std::unique_ptr<params::ParameterServer> server;
};

NodeParameters::NodeParameters(CdikNode& node, NodeParametersOptions options)
    : impl_(std::make_unique<Impl>(node, options)) {}

NodeParameters::~NodeParameters() {
  stop();
}

void NodeParameters::start() {
  if (impl_->options.await_event_reader.count() > 0) {
    const auto deadline = std::chrono::steady_clock::now() + impl_->options.await_event_reader;
    while (impl_->server->parameterEventReaderCount() == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (impl_->server->parameterEventReaderCount() == 0) {
      spdlog::warn("no /parameter_events reader within {} ms; writing the start-up event anyway",
                   impl_->options.await_event_reader.count());
    }
  }
  // The server's worker writes replies and /parameter_events on the loop's participant: at loop.dds_priority,
  // like Fast DDS's threads, so that it never holds a participant lock while preempted by SCHED_OTHER work.
  const ScopedDdsThreadPolicy dds_threads(impl_->node.config().loop);
  impl_->server->start();
}

void NodeParameters::stop() {
  if (impl_->server) impl_->server->stop();
}

std::vector<std::string> NodeParameters::nodeTopics(const CdikNode& node) {
  const NodeConfig& config = node.config();
  std::vector<std::string> topics;
  for (const core::ChainModel& chain : node.model().chains) topics.push_back(targetPoseTopic(config, chain.name));
  if (config.state.source == StateSource::kJointStates) topics.push_back(config.topics.joint_states);
  if (config.obstacles.enabled) {
    topics.push_back(config.topics.octomap_binary);
    if (config.topics.octomap_full_enabled) topics.push_back(config.topics.octomap_full);
  }
  topics.push_back(config.topics.joint_command);
  if (config.controller_output.enabled) topics.push_back(config.controller_output.topic);
  topics.push_back(config.topics.status);
  return topics;
}

}  // namespace cdik::node
