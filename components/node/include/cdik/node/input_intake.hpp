#pragma once
// Where samples enter the node. Poses and joint states are taken in their readers' listener callbacks (on the
// DDS receive thread: the shortest path to the loop, no extra thread switch), checked, and handed to the loop
// through latest-value slots; an accepted pose also wakes a pose-triggered loop. OctoMaps (up to MiBs) are
// taken on a thread of their own waiting on a WaitSet, so deserialising a map never delays a pose, and handed
// to the ObstacleSink.

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cdik/node/control_loop.hpp"
#include "cdik/node/input_rejections.hpp"
#include "cdik/node/joint_state_validation.hpp"
#include "cdik/node/obstacle_seam.hpp"
#include "cdik/node/pose_ownership.hpp"
#include "cdik/node/pose_validation.hpp"
#include "cdik/ros_dds/diagnostics.hpp"

namespace cdik::node {

/// Logs matches and incompatible QoS of a reader, counts its deadline misses (cdik_ros_dds's account of it).
using ReaderDiagnostics = ros_dds::ReaderDiagnostics;

/// /<chain>/target_pose: checks each pose (pose_validation.hpp), hands accepted ones to the loop.
///
/// One intake serves the chain's two readers: the deadline reader (qos.pose_reader, 12 ms: DDS monitors a
/// publisher that offers the deadline) and the any-publisher reader (qos.pose_reader_any, no deadline: a ROS 2
/// default publisher, `ros2 topic pub`). A writer that offers the deadline matches both; its samples are taken
/// from the deadline reader only, so each pose counts once.
class PoseIntake final : public ReaderDiagnostics {
 public:
  /// `operator_handover_s`: input.operator_handover (pose_ownership.hpp).
  PoseIntake(std::string topic, PoseValidator validator, SharedLatestValueSlot<TargetSample>& slot, LoopWakeup& wakeup,
             RejectionReporter& rejections, double operator_handover_s);

  /// The reader whose matched writers the other reader leaves to it (set right after its creation: nothing can
  /// match before discovery, milliseconds later).
  void setDeadlineReader(const eprosima::fastdds::dds::DataReader* reader) { deadline_reader_.store(reader); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  /// A publisher offering no deadline is refused by the deadline reader and read by the other one: not a warning.
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  /// Set when the chain has the any-publisher reader too.
  void setHasAnyPublisherReader(bool has) { has_any_reader_.store(has); }

  std::uint64_t accepted() const { return accepted_.load(std::memory_order_relaxed); }
  bool anyAccepted() const { return accepted() > 0; }
  /// The newest accepted target (start-up only, before the loop consumes the slot).
  bool latestForStartup(Eigen::Isometry3d& X_ST);

 private:
  PoseValidator validator_;
  PoseOwnership ownership_;
  SharedLatestValueSlot<TargetSample>& slot_;
  LoopWakeup& wakeup_;
  RejectionReporter& rejections_;
  std::atomic<const eprosima::fastdds::dds::DataReader*> deadline_reader_{nullptr};
  ros_dds::MatchedEndpoints deadline_writers_;  // the writers the deadline reader matched
  std::atomic<bool> zero_stamp_logged_{false};
  std::atomic<bool> has_any_reader_{false};
  std::atomic<std::uint64_t> accepted_{0};
  std::mutex startup_mutex_;
  Eigen::Isometry3d startup_target_ = Eigen::Isometry3d::Identity();
};

/// /joint_states: checks sizes and finiteness, matches names to scene joints (unknown names are ignored: grippers,
/// other robots) and assembles the scene's state (joint_state_validation.hpp).
class JointStateIntake final : public ReaderDiagnostics {
 public:
  JointStateIntake(std::string topic, const std::vector<std::string>& scene_joint_names,
                   SharedLatestValueSlot<JointStateSample>& slot, RejectionReporter& rejections);

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  /// Start-up: whether every scene joint has arrived, and the state when it has.
  bool completeState(core::SceneVector& q);

 private:
  SharedLatestValueSlot<JointStateSample>& slot_;
  RejectionReporter& rejections_;
  std::mutex accumulator_mutex_;  // receive threads of different transports may call concurrently
  JointStateAssembler assembler_;
};

/// The OctoMap readers' thread: WaitSet on data_available, take, hand to the sink, report refusals.
class MapIntake {
 public:
  MapIntake(std::vector<std::pair<eprosima::fastdds::dds::DataReader*, std::string>> readers, ObstacleSink& sink,
            RejectionReporter& rejections);
  ~MapIntake();
  void start();
  void stop();
  std::uint64_t received() const { return received_.load(std::memory_order_relaxed); }

 private:
  void run();

  std::vector<std::pair<eprosima::fastdds::dds::DataReader*, std::string>> readers_;
  ObstacleSink& sink_;
  RejectionReporter& rejections_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_condition_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> received_{0};
  std::thread thread_;
};

}  // namespace cdik::node
