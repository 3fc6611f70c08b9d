#include "cdik/node/command_writer.hpp"

#include "cdik/node/clock.hpp"

namespace cdik::node {

CommandWriter::CommandWriter(eprosima::fastdds::dds::DataWriter* joint_command,
                             eprosima::fastdds::dds::DataWriter* controller, const std::vector<std::string>& names,
                             ControllerInterface interface)
    : joint_command_(joint_command), controller_(controller), interface_(interface) {
  joint_state_.name(names);
  joint_state_.position(std::vector<double>(names.size(), 0.0));
  joint_state_.velocity(std::vector<double>(names.size(), 0.0));
  controller_command_.data(std::vector<double>(names.size(), 0.0));
}

bool CommandWriter::publishCommand(const core::SceneVector& q, const core::SceneVector& qd,
                                   std::int64_t stamp_realtime_ns) noexcept {
  std::vector<double>& position = joint_state_.position();
  std::vector<double>& velocity = joint_state_.velocity();
  const std::size_t count = position.size();
  for (std::size_t i = 0; i < count; ++i) {
    position[i] = q[static_cast<Eigen::Index>(i)];
    velocity[i] = qd[static_cast<Eigen::Index>(i)];
  }
  joint_state_.header().stamp().sec(static_cast<std::int32_t>(stamp_realtime_ns / kNanosPerSecond));
  joint_state_.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_realtime_ns % kNanosPerSecond));
  bool ok = false;
  try {
    ok = joint_command_->write(&joint_state_);
    if (controller_ != nullptr) {
      std::vector<double>& data = controller_command_.data();
      const core::SceneVector& source = interface_ == ControllerInterface::kPosition ? q : qd;
      for (std::size_t i = 0; i < count; ++i) data[i] = source[static_cast<Eigen::Index>(i)];
      ok = controller_->write(&controller_command_) && ok;
    }
  } catch (...) {
    // write() reports failures by its return value; anything thrown (serialisation) must not reach the loop.
    ok = false;
  }
  return ok;
}

}  // namespace cdik::node
