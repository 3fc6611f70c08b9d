#include "cdik/node/node.hpp"

#include <pthread.h>

#include <spdlog/spdlog.h>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <set>
#include <thread>

#include "cdik/core/scene_builder.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/node/command_relay.hpp"
#include "cdik/node/command_writer.hpp"
#include "cdik/node/config_mailbox.hpp"
#include "cdik/node/control_loop.hpp"
#include "cdik/node/dds_support.hpp"
#include "cdik/node/input_intake.hpp"
#include "cdik/node/input_rejections.hpp"
#include "cdik/node/joint_naming.hpp"
#include "cdik/node/realtime_setup.hpp"
#include "cdik/node/startup_settle.hpp"
#include "cdik/node/startup_state.hpp"
#include "cdik/node/status_publisher.hpp"
#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "cdik_msgs/msg/StatusPubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/Float64MultiArrayPubSubTypes.h"

namespace cdik::node {

namespace fdds = eprosima::fastdds::dds;

namespace {

/// Counts the command writer's offered-deadline misses and logs matches / incompatible QoS.
using WriterDiagnostics = ros_dds::WriterDiagnostics;

// The statuses the diagnostics listeners handle; map readers are taken on their own thread (no data_available).
const fdds::StatusMask kReaderMask = ros_dds::ReaderDiagnostics::mask(true);
const fdds::StatusMask kMapReaderMask = ros_dds::ReaderDiagnostics::mask(false);
const fdds::StatusMask kWriterMask = WriterDiagnostics::mask();

/// The internal state starts at the constrained equilibrium of the operator's first poses (startup_settle.hpp),
/// against the scene and the maps the pipeline holds now (the static ones, and a dynamic one if one came).
void settleStartFor(const core::SceneModel& model, const core::ControllerConfig& controller,
                    const std::vector<std::unique_ptr<PoseIntake>>& pose_intakes, ObstacleProvider& obstacles,
                    StartState& start) {
  std::array<core::ChainTarget, core::kMaxChains> targets{};
  for (std::size_t c = 0; c < pose_intakes.size() && c < targets.size(); ++c) {
    targets[c].valid = pose_intakes[c]->latestForStartup(targets[c].X_ST);
  }
  // The loop is not running yet: this thread is the provider's only consumer until it starts.
  const ObstacleView view = obstacles.acquire(monotonicNs(), 0.0);
  const std::int64_t t0 = monotonicNs();
  const SettleResult settled = settleStartState(model, controller, start.q, targets, view.source);
  start.q = settled.q;
  start.min_distance = std::min(settled.min_distance, settled.min_self_distance);
  const auto log = settled.settled ? spdlog::level::info : spdlog::level::warn;
  spdlog::log(log,
              "start state {} in {} offline cycles ({:.1f} ms): minimum distance {:.2f} mm (clearance {:.1f} mm), "
              "self {:.2f} mm, speed {:.1e} rad/s",
              settled.settled ? "settled" : "NOT settled", settled.cycles, nsToSeconds(monotonicNs() - t0) * 1e3,
              settled.min_distance * 1e3, controller.clearance * 1e3, settled.min_self_distance * 1e3,
              settled.max_speed);
}

core::ControllerConfig applyParameterOverrides(const NodeConfig& config, core::ControllerConfig controller) {
  for (const auto& [name, value] : config.parameters) {
    const core::ParameterSpec* spec = core::findParameterSpec(name);
    if (spec != nullptr) core::setParameterValue(controller, *spec, value);
  }
  try {
    controller.validate();
  } catch (const std::invalid_argument& error) {
    throw NodeConfigError(config.source + ": parameters (over the scene's): " + error.what());
  }
  return controller;
}

}  // namespace

struct CdikNode::Impl {
  NodeConfig config;
  core::SceneFile scene;
  core::SceneModel model;
  core::ControllerConfig controller;
  std::vector<std::string> joint_names;
  double deadline_s = 0.0;

  InputRejections rejections;
  std::unique_ptr<ObstaclePipeline> obstacles;
  std::unique_ptr<ConfigMailbox> mailbox;
  LoopInputs inputs;

  // DDS entities: the endpoints owned by `entities`, the participant deleted by teardown() after them.
  fdds::DomainParticipant* participant = nullptr;
  std::unique_ptr<ros_dds::DdsEntities> entities;
  // What peers send is decoded by the tolerant type supports: a payload that does not decode is an empty sample.
  fdds::TypeSupport pose_type{new ros_dds::TolerantPubSubType<geometry_msgs::msg::dds_::PoseStamped_PubSubType>()};
  fdds::TypeSupport joint_state_type{new ros_dds::TolerantPubSubType<sensor_msgs::msg::dds_::JointState_PubSubType>()};
  fdds::TypeSupport octomap_type{new ros_dds::TolerantPubSubType<octomap_msgs::msg::dds_::Octomap_PubSubType>()};
  fdds::TypeSupport status_type{new cdik_msgs::msg::dds_::Status_PubSubType()};
  fdds::TypeSupport multi_array_type{new std_msgs::msg::dds_::Float64MultiArray_PubSubType()};
  std::vector<fdds::DataReader*> readers;
  std::vector<fdds::DataWriter*> writers;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* controller_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  // Listeners outlive the entities: they are destroyed after deleteParticipant().
  std::vector<std::unique_ptr<PoseIntake>> pose_intakes;
  std::unique_ptr<JointStateIntake> joint_state_intake;
  std::vector<std::unique_ptr<ReaderDiagnostics>> map_diagnostics;
  std::unique_ptr<WriterDiagnostics> command_diagnostics;
  std::unique_ptr<WriterDiagnostics> controller_diagnostics;
  std::unique_ptr<WriterDiagnostics> status_diagnostics;

  std::unique_ptr<CommandWriter> command_sink;
  std::unique_ptr<CommandRelay> command_relay;  // the loop's sink when command.writer_thread
  std::unique_ptr<StatusPublisher> status;
  std::unique_ptr<VisualOutput> visual;  // visual.enabled: /robot_description, /tf, /tf_static, the markers
  std::unique_ptr<MapIntake> map_intake;
  std::unique_ptr<ControlLoop> loop;
  std::thread loop_thread;
  std::atomic<bool> loop_stop{false};
  std::atomic<int> loop_go{0};  // the loop thread waits for its scheduling policy: 1 run, -1 abandon
  bool started = false;
  bool stopped = false;

  VisualOutputFactory visual_factory;
  std::function<void()> loop_alive;

  void checkAgainstScene();
  void createEntities();
  void teardown();
};

void CdikNode::Impl::checkAgainstScene() {
  std::string chains;
  for (const core::ChainModel& chain : model.chains) chains += (chains.empty() ? "" : ", ") + chain.name;
  for (const auto& [chain, topic] : config.topics.target_pose_by_chain) {
    if (model.findChain(chain) == nullptr) {
      throw NodeConfigError(config.source + ": topics.chains." + chain + ": the scene " + scene.source +
                            " has no chain '" + chain + "'; its chains: " + chains);
    }
  }
  const double period = controller.loopPeriod();
  if (controller.hold_timeout < period) {
    throw NodeConfigError(config.source + ": parameters.hold_timeout = " + std::to_string(controller.hold_timeout) +
                          " s is shorter than the loop period " + std::to_string(period) +
                          " s: every cycle would hold; allowed: at least one period (default: period + " +
                          "qos.deadline_allowance)");
  }
  if (config.loop.trigger == LoopTrigger::kPose && config.qos.deadline_allowance >= period) {
    throw NodeConfigError(config.source +
                          ": qos.deadline_allowance = " + std::to_string(config.qos.deadline_allowance) +
                          " s must be shorter than the loop period " + std::to_string(period) + " s");
  }
  std::set<std::string> topics;
  auto unique = [&](const std::string& topic, const std::string& field) {
    if (!topics.insert(topic).second) {
      throw NodeConfigError(config.source + ": " + field + ": '" + topic + "' is already used by another topic");
    }
  };
  for (const core::ChainModel& chain : model.chains) unique(targetPoseTopic(config, chain.name), "topics.target_pose");
  unique(config.topics.joint_command, "topics.joint_command");
  unique(config.topics.status, "topics.status");
  if (config.controller_output.enabled) unique(config.controller_output.topic, "controller_output.topic");
  if (config.visual.enabled) {
    unique(config.visual.robot_description_topic, "visual.topics.robot_description");
    unique(config.visual.markers_topic, "visual.topics.markers");
    unique(config.visual.tf_topic, "visual.topics.tf");
    unique(config.visual.tf_static_topic, "visual.topics.tf_static");
  }
  try {
    joint_names = sceneJointNames(model, config.command.joint_name_prefix);
  } catch (const std::invalid_argument& error) {
    throw NodeConfigError(config.source + ": " + error.what());
  }
}

void CdikNode::Impl::createEntities() {
  const std::string qos_file = dds::resolveQosFile(config.dds.qos_file);
  dds::loadQosFile(qos_file);
  ros_dds::SecurityConfig security{config.security.enabled, config.security.keystore, config.security.enclave,
                                   config.security.enforce};
  security = ros_dds::applyRosSecurityEnvironment(security, [](const char* name) { return std::getenv(name); });
  try {
    participant =
        dds::createParticipant(config.dds.domain_id, config.dds.participant_profile, config.node.name, security);
  } catch (const ros_dds::SecurityError& error) {
    throw NodeConfigError(config.source + ": security: " + error.what());
  }
  entities = std::make_unique<ros_dds::DdsEntities>(participant, "cdik node " + config.node.name);
  // Every endpoint through one owner; the profile named in any failure.
  auto reader = [&](const std::string& topic, fdds::TypeSupport& type, const std::string& profile,
                    std::optional<double> deadline, fdds::DataReaderListener* listener, const fdds::StatusMask& mask) {
    try {
      fdds::DataReader* created = entities->createReaderOfType(
          dds::ddsTopicName(topic), type, entities->readerQos(profile, deadline), listener, true, mask);
      readers.push_back(created);
      return created;
    } catch (const std::runtime_error& error) {
      throw std::runtime_error(std::string(error.what()) + " (reader profile '" + profile + "')");
    }
  };
  auto writer = [&](const std::string& topic, fdds::TypeSupport& type, const fdds::DataWriterQos& qos,
                    const std::string& profile, fdds::DataWriterListener* listener) {
    try {
      fdds::DataWriter* created =
          entities->createWriterOfType(dds::ddsTopicName(topic), type, qos, listener, true, kWriterMask);
      writers.push_back(created);
      return created;
    } catch (const std::runtime_error& error) {
      throw std::runtime_error(std::string(error.what()) + " (writer profile '" + profile + "')");
    }
  };

  const PoseCheckLimits limits{config.input.quaternion_tolerance, config.input.max_pose_age};
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const std::string topic = targetPoseTopic(config, model.chains[c].name);
    pose_intakes.push_back(std::make_unique<PoseIntake>(topic, PoseValidator(scene, model, static_cast<int>(c), limits),
                                                        inputs.targets[c], inputs.wakeup, rejections,
                                                        config.input.operator_handover));
    PoseIntake* intake = pose_intakes.back().get();
    intake->setHasAnyPublisherReader(!config.qos.pose_reader_any.empty());
    intake->setDeadlineReader(reader(topic, pose_type, config.qos.pose_reader, deadline_s, intake, kReaderMask));
    if (!config.qos.pose_reader_any.empty()) {
      reader(topic, pose_type, config.qos.pose_reader_any, std::nullopt, intake, kReaderMask);
    }
  }
  if (config.state.source == StateSource::kJointStates) {
    joint_state_intake =
        std::make_unique<JointStateIntake>(config.topics.joint_states, joint_names, inputs.joint_state, rejections);
    reader(config.topics.joint_states, joint_state_type, config.qos.joint_states_reader, std::nullopt,
           joint_state_intake.get(), kReaderMask);
  }
  std::vector<std::pair<fdds::DataReader*, std::string>> map_readers;
  if (config.obstacles.enabled) {
    std::vector<std::string> map_topics{config.topics.octomap_binary};
    if (config.topics.octomap_full_enabled) map_topics.push_back(config.topics.octomap_full);
    for (const std::string& topic : map_topics) {
      map_diagnostics.push_back(std::make_unique<ReaderDiagnostics>(topic));
      map_readers.emplace_back(reader(topic, octomap_type, config.qos.obstacle_reader, std::nullopt,
                                      map_diagnostics.back().get(), kMapReaderMask),
                               topic);
    }
  }

  command_diagnostics = std::make_unique<WriterDiagnostics>(config.topics.joint_command);
  const fdds::DataWriterQos command_qos = entities->writerQos(config.qos.command_writer, deadline_s);
  if (command_qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS && !config.command.writer_thread) {
    throw NodeConfigError(config.source +
                          ": command.writer_thread = false with qos.command_writer = " + config.qos.command_writer +
                          ", a RELIABLE profile: Fast DDS's reliable write() allocates, which must not run on the "
                          "loop; allowed: writer_thread true, or a BEST_EFFORT profile such as cdik_command_writer");
  }
  command_writer = writer(config.topics.joint_command, joint_state_type, command_qos, config.qos.command_writer,
                          command_diagnostics.get());
  if (config.controller_output.enabled) {
    controller_diagnostics = std::make_unique<WriterDiagnostics>(config.controller_output.topic);
    controller_writer = writer(config.controller_output.topic, multi_array_type,
                               entities->writerQos(config.qos.controller_writer, deadline_s),
                               config.qos.controller_writer, controller_diagnostics.get());
  }
  status_diagnostics = std::make_unique<WriterDiagnostics>(config.topics.status);
  status_writer = writer(config.topics.status, status_type, entities->writerQos(config.qos.status_writer),
                         config.qos.status_writer, status_diagnostics.get());

  command_sink = std::make_unique<CommandWriter>(command_writer, controller_writer, joint_names,
                                                 config.controller_output.interface);
  if (config.command.writer_thread) {
    command_relay = std::make_unique<CommandRelay>(*command_sink, static_cast<Eigen::Index>(joint_names.size()));
    command_relay->setSlowGapThreshold(deadline_s);
  }
  StatusCounters counters;
  counters.pose_deadline_misses = [this] {
    std::uint64_t total = 0;
    for (const auto& intake : pose_intakes) total += intake->deadlineMisses();
    return total;
  };
  counters.command_deadline_misses = [this] { return command_diagnostics->deadlineMisses(); };
  if (command_relay) counters.command_write_timing = [this] { return command_relay->writeTiming(); };
  status = std::make_unique<StatusPublisher>(status_writer, model, scene.scene_frame, config.status.rate, rejections,
                                             counters, config.logging.timing_csv);
  if (loop_alive) status->setLoopAliveCallback(loop_alive);
  map_intake = std::make_unique<MapIntake>(std::move(map_readers), *obstacles, rejections);
  if (config.visual.enabled) {
    if (!visual_factory) {
      throw NodeConfigError(config.source + ": visual.enabled: this build of the node has no visual topics");
    }
    VisualContext context;
    context.scene = &scene;
    context.model = &model;
    context.config = &config;
    context.obstacles = obstacles.get();
    context.create_writer = [&](const std::string& topic, fdds::TypeSupport& type, const std::string& profile) {
      return writer(topic, type, entities->writerQos(profile), profile, nullptr);
    };
    visual = visual_factory(context);
  }
  spdlog::info(
      "DDS participant {} on domain {} (profile {}, QoS file {}); deadlines {:.1f} ms = period {:.1f} ms + "
      "allowance {:.1f} ms",
      dds::guidHex(participant->guid()), config.dds.domain_id, config.dds.participant_profile, qos_file,
      deadline_s * 1e3, controller.loopPeriod() * 1e3, config.qos.deadline_allowance * 1e3);
}

void CdikNode::Impl::teardown() {
  if (visual) visual->stop();
  if (map_intake) map_intake->stop();
  entities.reset();  // every endpoint, in reverse order of creation
  dds::deleteParticipant(participant);
  participant = nullptr;
}

CdikNode::CdikNode(NodeOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& n = *impl_;
  n.config = std::move(options.config);
  try {
    n.scene = core::loadSceneFile(n.config.scene);
    n.model = core::buildScene(n.scene.spec);
  } catch (const std::exception& error) {
    throw NodeConfigError(n.config.source + ": scene: " + error.what());
  }
  n.controller = applyParameterOverrides(n.config, n.scene.config);
  n.checkAgainstScene();
  n.deadline_s = dds::derivedDeadline(n.controller.loopPeriod(), n.config.qos.deadline_allowance);
  n.mailbox = std::make_unique<ConfigMailbox>(n.controller);
  const ObstaclePipelineContext context{&n.scene, &n.model, &n.rejections,
                                        static_cast<std::size_t>(n.config.obstacles.max_map_bytes)};
  n.obstacles = options.obstacle_pipeline ? options.obstacle_pipeline(context) : makeUnbuiltObstaclePipeline(context);
  n.visual_factory = std::move(options.visual_output);
  n.loop_alive = std::move(options.loop_alive);
  if (!n.obstacles) throw std::runtime_error("the obstacle pipeline factory returned nothing");
  try {
    const ScopedDdsThreadPolicy dds_threads(n.config.loop);  // Fast DDS's threads inherit it (loop.dds_priority)
    n.createEntities();
  } catch (...) {
    n.teardown();
    throw;
  }
  std::string names;
  for (const std::string& name : n.joint_names) names += (names.empty() ? "" : " ") + name;
  spdlog::info("scene {}: {} chain(s), {} joints [{}], loop {} at {:.0f} Hz (busy_wait {:.0f} us), state {}",
               n.scene.source, n.model.chains.size(), n.model.total_dof, names, toString(n.config.loop.trigger),
               n.controller.loop_rate, n.config.loop.busy_wait * 1e6, toString(n.config.state.source));
}

CdikNode::~CdikNode() {
  try {
    stop();
  } catch (...) {
  }
}

bool CdikNode::start(const std::atomic<bool>& stop_requested) {
  Impl& n = *impl_;
  if (n.started) return true;
  lockMemoryIfConfigured(n.config.loop);
  {
    // Both threads use the loop's participant (the status writer, the map readers' takes): at
    // loop.dds_priority, like Fast DDS's own threads, so that a lock one of them holds is never held
    // through a preemption by SCHED_OTHER work while the loop's command write waits for it.
    const ScopedDdsThreadPolicy dds_threads(n.config.loop);
    n.status->start();
    n.map_intake->start();
    if (n.visual) n.visual->start();
  }

  StartupInputs startup;
  startup.scene = &n.scene;
  startup.model = &n.model;
  startup.config = n.controller;
  startup.node_config = &n.config;
  startup.joint_states = n.joint_state_intake.get();
  for (const auto& intake : n.pose_intakes) startup.poses.push_back(intake.get());
  startup.stop = &stop_requested;
  startup.on_phase = [&n](const std::string& phase) { n.status->setStartupPhase(phase); };
  StartState start = chooseStartState(startup);
  if (stop_requested.load()) return false;
  spdlog::info("start state from {}: minimum distance {:.1f} mm", start.origin, start.min_distance * 1e3);
  if (start.min_distance < 0.0) {
    spdlog::warn("the start state overlaps an obstacle or itself by {:.1f} mm: the motion core pushes it out",
                 -start.min_distance * 1e3);
  }
  // Only a start state that is itself derived from the first poses may move before the first command: the
  // robot is assumed to be at initial_q or the default posture, and the loop pushes those out smoothly.
  if (n.config.state.source == StateSource::kInternal && start.from_first_pose_ik) {
    settleStartFor(n.model, n.mailbox->accepted(), n.pose_intakes, *n.obstacles, start);
  }

  ControlLoop::Settings settings;
  settings.trigger = n.config.loop.trigger;
  settings.state_source = n.config.state.source;
  settings.state_timeout_s = n.config.state.timeout;
  settings.on_stale = n.config.obstacles.on_stale;
  settings.command_stamp = n.config.command.stamp;
  settings.deadline_allowance_s = n.config.qos.deadline_allowance;
  settings.busy_wait_s = n.config.loop.busy_wait;
  CommandSink& sink = n.command_relay ? static_cast<CommandSink&>(*n.command_relay) : *n.command_sink;
  if (n.command_relay) n.command_relay->start(n.config.loop);
  n.loop = std::make_unique<ControlLoop>(n.model, settings, *n.mailbox, n.inputs, *n.obstacles, sink, start.q);
  n.status->attachLoop(n.loop.get());
  if (n.visual) n.visual->attachLoop(n.loop.get());

  // The thread waits for its scheduling policy before the first cycle.
  n.loop_thread = std::thread([&n] {
    while (n.loop_go.load(std::memory_order_acquire) == 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
    if (n.loop_go.load() < 0) return;
    pthread_setname_np(pthread_self(), "cdik-loop");  // per-thread CPU in /proc, ps -L, top -H
    prefaultStack(64 * 1024);
    n.loop->run(n.loop_stop);
  });
  try {
    applyLoopThreadPolicy(n.loop_thread, n.config.loop);
  } catch (...) {
    n.loop_go.store(-1, std::memory_order_release);
    n.loop_thread.join();
    throw;
  }
  n.loop_go.store(1, std::memory_order_release);
  n.started = true;
  return true;
}

void CdikNode::stop() {
  Impl& n = *impl_;
  if (n.stopped) return;
  n.stopped = true;
  if (n.loop_thread.joinable()) {
    n.loop_stop.store(true, std::memory_order_release);
    n.loop->requestWake();
    n.loop_thread.join();  // the loop writes the final zero-velocity command on its way out
    spdlog::info("final zero-velocity command written after {} cycles", n.loop->cycles());
  }
  if (n.command_relay) n.command_relay->stop();  // writes the final command if it is still waiting
  if (n.visual) n.visual->stop();
  if (n.status) n.status->stopAndPublishFinal(1.0);
  if (n.command_writer != nullptr) n.command_writer->wait_for_acknowledgments(dds::toDuration(0.5));
  n.teardown();
  spdlog::info("DDS entities deleted");
}

std::string CdikNode::requestConfig(const core::ControllerConfig& config) {
  return impl_->mailbox->request(config);
}
core::ControllerConfig CdikNode::currentConfig() const {
  return impl_->mailbox->accepted();
}

EndpointGuids CdikNode::endpointGuids() const {
  EndpointGuids guids;
  if (impl_->participant == nullptr) return guids;
  guids.participant = impl_->participant->guid();
  for (fdds::DataReader* reader : impl_->readers) guids.readers.push_back(reader->guid());
  for (fdds::DataWriter* writer : impl_->writers) guids.writers.push_back(writer->guid());
  return guids;
}

fdds::DomainParticipant* CdikNode::participant() const {
  return impl_->participant;
}
RejectionReporter& CdikNode::rejections() {
  return impl_->rejections;
}
const NodeConfig& CdikNode::config() const {
  return impl_->config;
}
const core::SceneFile& CdikNode::scene() const {
  return impl_->scene;
}
const core::SceneModel& CdikNode::model() const {
  return impl_->model;
}
const std::vector<std::string>& CdikNode::jointNames() const {
  return impl_->joint_names;
}
std::uint64_t CdikNode::cycles() const {
  return impl_->loop ? impl_->loop->cycles() : 0;
}

}  // namespace cdik::node
