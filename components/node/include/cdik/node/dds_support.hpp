#pragma once
// The node's use of the ROS 2 plumbing (cdik_ros_dds): its functions under the node's `dds::` name, plus the two
// things only the node and its tools decide: where their QoS file is and how every deadline is derived.

#include <string>

#include "cdik/ros_dds/diagnostics.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/participant.hpp"
#include "cdik/ros_dds/qos.hpp"

namespace cdik::node::dds {

namespace fdds = eprosima::fastdds::dds;

using ros_dds::createParticipant;
using ros_dds::createPublisher;
using ros_dds::createReader;
using ros_dds::createRosTopic;
using ros_dds::createSubscriber;
using ros_dds::createWriter;
using ros_dds::ddsTopicName;
using ros_dds::deleteParticipant;
using ros_dds::guidHex;
using ros_dds::loadQosFile;
using ros_dds::qosPolicyName;
using ros_dds::readerQos;
using ros_dds::toDuration;
using ros_dds::toSeconds;
using ros_dds::writerQos;

/// The QoS file to use: `configured` if not empty, else $CDIK_QOS_FILE, else share/cdik/qos/cdik_qos.xml beside
/// the running executable's bin/ (an install, any prefix), else the source tree's qos/cdik_qos.xml, else the
/// configured install prefix's. Throws when none is readable.
std::string resolveQosFile(const std::string& configured);

/// The deadline of every periodic stream: loop period + jitter allowance (qos/README.md), in s.
inline double derivedDeadline(double loop_period_s, double allowance_s) {
  return loop_period_s + allowance_s;
}

}  // namespace cdik::node::dds
