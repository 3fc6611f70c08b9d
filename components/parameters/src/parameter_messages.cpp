#include "parameter_messages.hpp"

#include <chrono>

#include "cdik/parameters/wire_conversion.hpp"
#include "cdik/ros_dds/guid.hpp"

namespace cdik::parameters::detail {
namespace {

builtin_interfaces::msg::dds_::Time_ wallClockNow() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch);
  builtin_interfaces::msg::dds_::Time_ stamp;
  stamp.sec(static_cast<int32_t>(seconds.count()));
  stamp.nanosec(
      static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch - seconds).count()));
  return stamp;
}

rcl_interfaces::msg::dds_::ParameterEvent_ emptyEvent(const std::string& node_fqn) {
  rcl_interfaces::msg::dds_::ParameterEvent_ event;
  event.stamp(wallClockNow());
  event.node(node_fqn);
  return event;
}

}  // namespace

rcl_interfaces::msg::dds_::ParameterEvent_ startupEvent(const std::string& node_fqn,
                                                        const std::vector<NamedValue>& parameters) {
  rcl_interfaces::msg::dds_::ParameterEvent_ event = emptyEvent(node_fqn);
  for (const NamedValue& parameter : parameters) event.new_parameters().push_back(toWire(parameter));
  return event;
}

rcl_interfaces::msg::dds_::ParameterEvent_ changeEvent(const std::string& node_fqn,
                                                       const std::vector<NamedValue>& batch) {
  rcl_interfaces::msg::dds_::ParameterEvent_ event = emptyEvent(node_fqn);
  for (const NamedValue& parameter : batch) event.changed_parameters().push_back(toWire(parameter));
  return event;
}

rcl_interfaces::msg::dds_::SetParametersResult_ toWireResult(const BatchResult& result) {
  rcl_interfaces::msg::dds_::SetParametersResult_ wire;
  wire.successful(result.successful);
  wire.reason(result.reason);
  return wire;
}

cdik_msgs::msg::dds_::ParameterUpdateResult_ updateResult(const rcl_interfaces::msg::dds_::Parameter_& update,
                                                          const eprosima::fastrtps::rtps::SampleIdentity& request,
                                                          const BatchResult& result,
                                                          const ParameterValue* value_after) {
  cdik_msgs::msg::dds_::ParameterUpdateResult_ outcome;
  outcome.name(update.name());
  outcome.successful(result.successful);
  outcome.reason(result.reason);
  outcome.requested_value(update.value());
  outcome.value(toWire(value_after ? *value_after : ParameterValue{}));
  outcome.request_writer_guid(ros_dds::guidBytes(request.writer_guid()));
  outcome.request_sequence_number(request.sequence_number().to64long());
  return outcome;
}

}  // namespace cdik::parameters::detail
