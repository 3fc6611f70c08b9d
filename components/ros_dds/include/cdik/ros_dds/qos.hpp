#pragma once
// QoS by XML profile name. Fast DDS 2.9 profiles files (cdik's qos/cdik_qos.xml, a deployment's own) and the
// ROS 2 profiles compiled into this library (qos/ros2_qos.xml: ros2_default_*, ros2_sensor_data_*,
// ros2_services_*, ros2_parameter_events_*, ros2_discovery_info_*, and cdik's parameter-server variants),
// which are always loaded first. Every QoS handed out declares XCDR1 (plain CDR), as ROS 2 peers expect.

#include <fastrtps/rtps/common/Time_t.h>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <optional>
#include <string>

namespace cdik::ros_dds {

/// Loads the compiled-in ROS 2 profiles once per process (every lookup below calls it).
void loadRos2Profiles();

/// Loads a Fast DDS XML profiles file once per process (later calls with the same path do nothing).
/// Throws std::runtime_error when Fast DDS refuses it.
void loadQosFile(const std::string& path);

/// The QoS of a <publisher>/<subscriber> profile with XCDR1 data representation. When `deadline_s` is given,
/// it replaces the profile's deadline if that is finite (a profile without a deadline keeps none), so that a
/// deadline can be derived from one loop period rather than trusted to the XML. Throws for an unknown profile.
eprosima::fastdds::dds::DataWriterQos writerQos(eprosima::fastdds::dds::Publisher* publisher,
                                                const std::string& profile,
                                                std::optional<double> deadline_s = std::nullopt);
eprosima::fastdds::dds::DataReaderQos readerQos(eprosima::fastdds::dds::Subscriber* subscriber,
                                                const std::string& profile,
                                                std::optional<double> deadline_s = std::nullopt);

/// A Duration_t from seconds with integer sec and nanosec fields (never a fractional <sec>, never a nanosec
/// of 1e9, which spins a reader at 100 %); negative or non-finite -> infinite.
eprosima::fastrtps::Duration_t toDuration(double seconds);
double toSeconds(const eprosima::fastrtps::Duration_t& duration);

}  // namespace cdik::ros_dds
