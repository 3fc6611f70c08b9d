#pragma once
// Fast DDS 2.9 plumbing shared by the node and its tools: the QoS file, participants from named profiles,
// ROS 2 topic names (rt/ prefix), XCDR1 representation and derived deadlines on every reader and writer,
// and entity creation that fails loudly (std::runtime_error naming the entity, the topic and the profile).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <optional>
#include <string>

namespace cdik::node::dds {

namespace fdds = eprosima::fastdds::dds;

/// "/a/b" -> "rt/a/b": the DDS topic of a ROS 2 topic.
std::string rosTopicToDds(const std::string& ros_topic);

/// The QoS file to use: `configured` if not empty, else $CDIK_QOS_FILE, else the source tree's
/// qos/cdik_qos.xml, else the installed share/cdik/qos/cdik_qos.xml. Throws when none is readable.
std::string resolveQosFile(const std::string& configured);

/// Loads a Fast DDS XML profiles file once per process (later calls with the same path do nothing).
/// Throws std::runtime_error when Fast DDS refuses it.
void loadQosFile(const std::string& path);

/// The deadline of every periodic stream: loop period + jitter allowance (qos/README.md), in s.
inline double derivedDeadline(double loop_period_s, double allowance_s) {
  return loop_period_s + allowance_s;
}

/// A Duration_t from seconds with integer sec and nanosec fields (never a fractional <sec>).
eprosima::fastrtps::Duration_t toDuration(double seconds);
double toSeconds(const eprosima::fastrtps::Duration_t& duration);

/// A participant from a profile of the loaded QoS file, named `name` (the ROS node name), with the ROS 2
/// participant USER_DATA "enclave=/;". Throws when the profile is unknown or creation fails.
fdds::DomainParticipant* createParticipant(int domain_id, const std::string& profile, const std::string& name);

/// Registers `type` with the participant (idempotent) and creates (or finds) the topic of the ROS topic name.
fdds::Topic* createTopic(fdds::DomainParticipant* participant, const std::string& ros_topic, fdds::TypeSupport& type);

fdds::Publisher* createPublisher(fdds::DomainParticipant* participant);
fdds::Subscriber* createSubscriber(fdds::DomainParticipant* participant);

/// The QoS of a <publisher>/<subscriber> profile with XCDR1 data representation. When `deadline_s` is given,
/// it replaces the profile's deadline if that is finite (a profile without a deadline keeps none): every
/// deadline is derived from the one loop period (derivedDeadline) rather than trusted to the XML.
fdds::DataWriterQos writerQos(fdds::Publisher* publisher, const std::string& profile,
                              std::optional<double> deadline_s = std::nullopt);
fdds::DataReaderQos readerQos(fdds::Subscriber* subscriber, const std::string& profile,
                              std::optional<double> deadline_s = std::nullopt);

fdds::DataWriter* createWriter(fdds::Publisher* publisher, fdds::Topic* topic, const fdds::DataWriterQos& qos,
                               const std::string& profile, fdds::DataWriterListener* listener = nullptr,
                               const fdds::StatusMask& mask = fdds::StatusMask::none());
fdds::DataReader* createReader(fdds::Subscriber* subscriber, fdds::Topic* topic, const fdds::DataReaderQos& qos,
                               const std::string& profile, fdds::DataReaderListener* listener = nullptr,
                               const fdds::StatusMask& mask = fdds::StatusMask::none());

/// delete_contained_entities() then delete_participant(); logs (never throws) on failure. Null is a no-op.
void deleteParticipant(fdds::DomainParticipant* participant);

/// A GUID as 32 hex digits (12-byte prefix + 4-byte entity id), for logs.
std::string guidText(const eprosima::fastrtps::rtps::GUID_t& guid);

/// The name of a QoS policy id (for "incompatible QoS" messages).
const char* qosPolicyName(fdds::QosPolicyId_t policy);

}  // namespace cdik::node::dds
