#include "cdik/node/input_intake.hpp"

#include <pthread.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "cdik/node/clock.hpp"
#include "cdik/node/dds_support.hpp"
#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "octomap_msgs/msg/Octomap.h"
#include "sensor_msgs/msg/JointState.h"

namespace cdik::node {

namespace fdds = eprosima::fastdds::dds;

namespace {

/// A sample whose payload did not decode (TolerantPubSubType handed over an empty message): refused with the size.
bool refuseUndecodable(const std::string& topic, const char* type, RejectionReporter& rejections) {
  const std::size_t bytes = ros_dds::undecodedPayloadBytes();
  if (bytes == 0) return false;
  rejections.reportRejection(
      topic, "not decodable: the " + std::to_string(bytes) + "-byte payload is not a " + type + " in CDR");
  return true;
}

}  // namespace

PoseIntake::PoseIntake(std::string topic, PoseValidator validator, SharedLatestValueSlot<TargetSample>& slot,
                       LoopWakeup& wakeup, RejectionReporter& rejections, double operator_handover_s)
    : ReaderDiagnostics(std::move(topic)),
      validator_(std::move(validator)),
      ownership_(operator_handover_s),
      slot_(slot),
      wakeup_(wakeup),
      rejections_(rejections) {}

void PoseIntake::on_subscription_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& status) {
  if (reader == deadline_reader_.load()) {
    deadline_writers_.update(eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle),
                             status.current_count_change);
  }
  ReaderDiagnostics::on_subscription_matched(reader, status);
}

void PoseIntake::on_requested_incompatible_qos(fdds::DataReader* reader,
                                               const fdds::RequestedIncompatibleQosStatus& status) {
  if (reader == deadline_reader_.load() && has_any_reader_.load() &&
      status.last_policy_id == fdds::DEADLINE_QOS_POLICY_ID) {
    spdlog::debug("{}: a publisher offering no (or a longer) deadline: read by the reader without one, not monitored",
                  topic());
    return;
  }
  ReaderDiagnostics::on_requested_incompatible_qos(reader, status);
}

void PoseIntake::on_data_available(fdds::DataReader* reader) {
  geometry_msgs::msg::dds_::PoseStamped_ sample;
  fdds::SampleInfo info;
  bool any_accepted = false;
  const fdds::DataReader* deadline_reader = deadline_reader_.load();
  const bool from_any_reader = deadline_reader != nullptr && reader != deadline_reader;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (refuseUndecodable(topic(), "geometry_msgs/PoseStamped", rejections_)) continue;
    // The deadline reader has this writer too: the pose is taken there (once).
    if (from_any_reader && deadline_writers_.contains(info.sample_identity.writer_guid())) continue;
    PoseInput pose = poseInputOf(sample);
    if (pose.stamp_ns == 0) {
      // `ros2 topic pub` (and many scripts) leave header.stamp at 0: such a pose is taken as stamped on receipt.
      pose.stamp_ns = realtimeNs();
      if (!zero_stamp_logged_.exchange(true)) {
        spdlog::info(
            "{}: a pose stamped 0 (as `ros2 topic pub` sends) is taken as stamped on receipt; later ones "
            "are not logged",
            topic());
      }
    }
    Eigen::Isometry3d X_ST;
    PoseRejection kind = PoseRejection::kNone;
    std::string reason;
    if (!validator_.check(pose, realtimeNs(), X_ST, kind, reason)) {
      rejections_.reportRejection(topic(), std::string(toString(kind)) + ": " + reason);
      continue;
    }
    const std::int64_t received = monotonicNs();
    if (!ownership_.admit(info.sample_identity.writer_guid(), received, reason)) {
      rejections_.reportRejection(topic(), std::string(toString(PoseRejection::kSecondPublisher)) + ": " + reason);
      continue;
    }
    const std::uint64_t sequence = accepted_.fetch_add(1, std::memory_order_relaxed) + 1;
    slot_.publishWith([&](TargetSample& target) {
      target.X_ST = X_ST;
      target.received_ns = received;
      target.stamp_ns = pose.stamp_ns;
      target.sequence = sequence;
    });
    {
      std::lock_guard<std::mutex> lock(startup_mutex_);
      startup_target_ = X_ST;
    }
    any_accepted = true;
  }
  if (any_accepted) wakeup_.notify();
}

bool PoseIntake::latestForStartup(Eigen::Isometry3d& X_ST) {
  if (!anyAccepted()) return false;
  std::lock_guard<std::mutex> lock(startup_mutex_);
  X_ST = startup_target_;
  return true;
}

JointStateIntake::JointStateIntake(std::string topic, const std::vector<std::string>& scene_joint_names,
                                   SharedLatestValueSlot<JointStateSample>& slot, RejectionReporter& rejections)
    : ReaderDiagnostics(std::move(topic)), slot_(slot), rejections_(rejections), assembler_(scene_joint_names) {}

void JointStateIntake::on_data_available(fdds::DataReader* reader) {
  sensor_msgs::msg::dds_::JointState_ sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (refuseUndecodable(topic(), "sensor_msgs/JointState", rejections_)) continue;
    const std::string refusal = checkJointState(sample.name(), sample.position(), sample.velocity());
    if (!refusal.empty()) {
      rejections_.reportRejection(topic(), refusal);
      continue;
    }
    const std::int64_t now = monotonicNs();
    std::lock_guard<std::mutex> lock(accumulator_mutex_);
    assembler_.merge(sample.name(), sample.position(), sample.velocity(), now);
    slot_.publish(assembler_.state());
  }
}

bool JointStateIntake::completeState(core::SceneVector& q) {
  std::lock_guard<std::mutex> lock(accumulator_mutex_);
  if (!assembler_.state().complete) return false;
  q = assembler_.state().q;
  return true;
}

MapIntake::MapIntake(std::vector<std::pair<fdds::DataReader*, std::string>> readers, ObstacleSink& sink,
                     RejectionReporter& rejections)
    : readers_(std::move(readers)), sink_(sink), rejections_(rejections) {
  for (auto& [reader, topic] : readers_) {
    fdds::StatusCondition& condition = reader->get_statuscondition();
    condition.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(condition);
  }
  waitset_.attach_condition(stop_condition_);
}

MapIntake::~MapIntake() {
  stop();
}

void MapIntake::start() {
  if (readers_.empty() || thread_.joinable()) return;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "cdik-map-intake");
    run();
  });
}

void MapIntake::stop() {
  stopping_.store(true);
  stop_condition_.set_trigger_value(true);
  if (thread_.joinable()) thread_.join();
  // Detach before the readers are deleted (their status conditions die with them).
  for (auto& entry : readers_) waitset_.detach_condition(entry.first->get_statuscondition());
  readers_.clear();
  waitset_.detach_condition(stop_condition_);
}

void MapIntake::run() {
  octomap_msgs::msg::dds_::Octomap_ sample;
  fdds::SampleInfo info;
  fdds::ConditionSeq active;
  while (!stopping_.load()) {
    // A finite wait so a lost wake-up can never keep the thread from stopping.
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 200'000'000));
    if (stopping_.load()) break;
    for (auto& [reader, topic] : readers_) {
      while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        received_.fetch_add(1, std::memory_order_relaxed);
        if (const std::size_t bad = ros_dds::undecodedPayloadBytes(); bad > 0) {
          rejections_.reportRejection(topic, "not decodable: the " + std::to_string(bad) +
                                                 "-byte payload is not an octomap_msgs/Octomap in CDR; the previous "
                                                 "map stays in use");
          continue;
        }
        ObstacleMapSample map;
        map.topic = topic;
        map.frame_id = sample.header().frame_id();
        map.stamp_ns = rosTimeToNs(sample.header().stamp().sec(), sample.header().stamp().nanosec());
        map.received_ns = monotonicNs();
        map.binary = sample.binary();
        map.id = sample.id();
        map.resolution = sample.resolution();
        map.data = std::move(sample.data());
        sample.data().clear();
        const std::size_t bytes = map.data.size();
        ObstacleAcceptance acceptance;
        try {
          acceptance = sink_.submit(std::move(map));
        } catch (const std::exception& error) {
          acceptance = {false, std::string("the obstacle sink threw: ") + error.what()};
        }
        if (!acceptance.accepted) {
          rejections_.reportRejection(topic, acceptance.reason + " (" + std::to_string(bytes) + "-byte map)");
        }
      }
    }
  }
}

}  // namespace cdik::node
