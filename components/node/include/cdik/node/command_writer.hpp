#pragma once
// The loop's CommandSink on DDS: sensor_msgs/JointState on /cdik/joint_command (names, positions, velocities;
// effort empty) and, when enabled, std_msgs/Float64MultiArray for a ros2_control forward position or velocity
// controller (data in the same joint order; empty layout, as those controllers expect). The samples are built
// once with their names and sizes; each cycle only overwrites numbers in place, so no allocation happens on
// our side of write().

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <string>
#include <vector>

#include "cdik/node/control_loop.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "sensor_msgs/msg/JointState.h"
#include "std_msgs/msg/Float64MultiArray.h"

namespace cdik::node {

class CommandWriter final : public CommandSink {
 public:
  /// `controller` may be null (no controller output). `names` in scene joint order.
  CommandWriter(eprosima::fastdds::dds::DataWriter* joint_command, eprosima::fastdds::dds::DataWriter* controller,
                const std::vector<std::string>& names, ControllerInterface interface);

  bool publishCommand(const core::SceneVector& q, const core::SceneVector& qd,
                      std::int64_t stamp_realtime_ns) noexcept override;

 private:
  eprosima::fastdds::dds::DataWriter* joint_command_;
  eprosima::fastdds::dds::DataWriter* controller_;
  ControllerInterface interface_;
  sensor_msgs::msg::dds_::JointState_ joint_state_;
  std_msgs::msg::dds_::Float64MultiArray_ controller_command_;
};

}  // namespace cdik::node
