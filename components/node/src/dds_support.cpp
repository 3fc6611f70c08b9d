#include "cdik/node/dds_support.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>

namespace cdik::node::dds {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kTransportsProperty = "cdik.transports";

bool readable(const std::string& path) {
  return !path.empty() && std::ifstream(path).good();
}

const char* returnCodeText(const ReturnCode_t& code) {
  switch (code()) {
    case ReturnCode_t::RETCODE_OK:
      return "OK";
    case ReturnCode_t::RETCODE_ERROR:
      return "ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED:
      return "UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER:
      return "BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET:
      return "PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES:
      return "OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED:
      return "NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY:
      return "IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY:
      return "INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED:
      return "ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT:
      return "TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA:
      return "NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION:
      return "ILLEGAL_OPERATION";
    default:
      return "unknown return code";
  }
}

void requireXcdr1(fdds::DataRepresentationQosPolicy& representation) {
  // ROS 2 peers (rmw_fastrtps, rmw_cyclonedds) speak plain CDR: declare XCDR1 explicitly on both sides.
  representation.m_value.clear();
  representation.m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
}

/// The transports a participant profile names in its "cdik.transports" property (qos/cdik_qos.xml explains
/// why not <userTransports>): the XML-defined descriptors by transport_id, instead of the builtin transports.
void applyTransportsProperty(const std::string& profile, fdds::DomainParticipantQos& qos) {
  const std::string* ids =
      eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), kTransportsProperty);
  if (ids == nullptr) return;  // builtin transports (SHM + UDPv4, defaults)
  std::vector<std::string> names;
  std::string current;
  for (char c : *ids + ",") {
    if (c == ',') {
      if (!current.empty()) names.push_back(current);
      current.clear();
    } else if (c != ' ') {
      current += c;
    }
  }
  if (names.empty())
    throw std::runtime_error("participant profile '" + profile + "': " + kTransportsProperty + " is empty");
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  for (const std::string& id : names) {
    auto descriptor = eprosima::fastrtps::xmlparser::XMLProfileManager::getTransportById(id);
    if (!descriptor) {
      throw std::runtime_error("participant profile '" + profile + "': transport '" + id +
                               "' is not a <transport_descriptor> of the loaded QoS file");
    }
    qos.transport().user_transports.push_back(descriptor);
  }
  // A property only cdik reads: keep it off the wire.
  auto& properties = qos.properties().properties();
  for (auto it = properties.begin(); it != properties.end(); ++it) {
    if (it->name() == kTransportsProperty) {
      properties.erase(it);
      break;
    }
  }
}

}  // namespace

std::string rosTopicToDds(const std::string& ros_topic) {
  if (ros_topic.empty() || ros_topic.front() != '/') {
    throw std::invalid_argument("'" + ros_topic + "' is not an absolute ROS topic name");
  }
  return "rt" + ros_topic;
}

std::string resolveQosFile(const std::string& configured) {
  if (!configured.empty()) {
    if (!readable(configured)) throw std::runtime_error("QoS file '" + configured + "' is not readable");
    return configured;
  }
  std::vector<std::string> tried;
  if (const char* env = std::getenv("CDIK_QOS_FILE"); env != nullptr && *env != '\0') {
    if (readable(env)) return env;
    tried.emplace_back(std::string(env) + " ($CDIK_QOS_FILE)");
  }
  for (const char* candidate : {CDIK_SOURCE_QOS_FILE, CDIK_INSTALL_QOS_FILE}) {
    if (readable(candidate)) return candidate;
    tried.emplace_back(candidate);
  }
  std::string list;
  for (const std::string& path : tried) list += (list.empty() ? "" : ", ") + path;
  throw std::runtime_error("no QoS profiles file found (tried " + list + "); set dds.qos_file or $CDIK_QOS_FILE");
}

void loadQosFile(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path) != 0) return;
  const ReturnCode_t result = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path);
  if (result != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS refused the QoS profiles file '" + path + "' (" + returnCodeText(result) +
                             "); check it with xmllint against fastRTPS_profiles.xsd");
  }
  loaded.insert(path);
}

eprosima::fastrtps::Duration_t toDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return eprosima::fastrtps::c_TimeInfinite;
  const double whole = std::floor(seconds);
  auto nanosec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int32_t>(whole);
  if (nanosec >= 1'000'000'000u) {  // rounding up to a whole second: a nanosec of 1e9 spins a reader at 100 %
    nanosec -= 1'000'000'000u;
    ++sec;
  }
  return eprosima::fastrtps::Duration_t(sec, nanosec);
}

double toSeconds(const eprosima::fastrtps::Duration_t& duration) {
  return static_cast<double>(duration.seconds) + static_cast<double>(duration.nanosec) * 1e-9;
}

fdds::DomainParticipant* createParticipant(int domain_id, const std::string& profile, const std::string& name) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Also the profiles of $FASTRTPS_DEFAULT_PROFILES_FILE (deployment files such as deploy/fastdds-unicast-peers.xml):
  // Fast DDS itself loads that file only in the first create_participant, after the profile lookup below.
  factory->load_profiles();
  fdds::DomainParticipantQos qos;
  const ReturnCode_t found = factory->get_participant_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("participant profile '" + profile + "' is not in the loaded QoS file (" +
                             returnCodeText(found) + ")");
  }
  qos.name(name);
  applyTransportsProperty(profile, qos);
  // rmw puts the security enclave in the participant USER_DATA; ROS 2 tools expect it.
  const std::string enclave = "enclave=/;";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  fdds::DomainParticipant* participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos);
  if (participant == nullptr) {
    throw std::runtime_error("cannot create the DDS participant '" + name + "' on domain " + std::to_string(domain_id) +
                             " with profile '" + profile + "'");
  }
  return participant;
}

fdds::Topic* createTopic(fdds::DomainParticipant* participant, const std::string& ros_topic, fdds::TypeSupport& type) {
  const std::string dds_name = rosTopicToDds(ros_topic);
  if (participant->find_type(type.get_type_name()).empty()) {
    const ReturnCode_t registered = type.register_type(participant);
    if (registered != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the DDS type " + type.get_type_name() + " (" +
                               returnCodeText(registered) + ")");
    }
  }
  if (fdds::TopicDescription* existing = participant->lookup_topicdescription(dds_name); existing != nullptr) {
    if (existing->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("topic " + ros_topic + " is used with two types: " + existing->get_type_name() +
                               " and " + type.get_type_name());
    }
    return dynamic_cast<fdds::Topic*>(existing);
  }
  fdds::Topic* topic = participant->create_topic(dds_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("cannot create the DDS topic " + dds_name + " of type " + type.get_type_name());
  }
  return topic;
}

fdds::Publisher* createPublisher(fdds::DomainParticipant* participant) {
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher == nullptr) throw std::runtime_error("cannot create a DDS publisher");
  return publisher;
}

fdds::Subscriber* createSubscriber(fdds::DomainParticipant* participant) {
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber == nullptr) throw std::runtime_error("cannot create a DDS subscriber");
  return subscriber;
}

fdds::DataWriterQos writerQos(fdds::Publisher* publisher, const std::string& profile,
                              std::optional<double> deadline_s) {
  fdds::DataWriterQos qos;
  const ReturnCode_t found = publisher->get_datawriter_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("writer profile '" + profile +
                             "' is not in the loaded QoS file (Fast DDS 2.9 writer profiles are <publisher "
                             "profile_name=...>)");
  }
  requireXcdr1(qos.representation());
  if (deadline_s && qos.deadline().period != eprosima::fastrtps::c_TimeInfinite) {
    qos.deadline().period = toDuration(*deadline_s);
  }
  return qos;
}

fdds::DataReaderQos readerQos(fdds::Subscriber* subscriber, const std::string& profile,
                              std::optional<double> deadline_s) {
  fdds::DataReaderQos qos;
  const ReturnCode_t found = subscriber->get_datareader_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("reader profile '" + profile +
                             "' is not in the loaded QoS file (Fast DDS 2.9 reader profiles are <subscriber "
                             "profile_name=...>)");
  }
  requireXcdr1(qos.type_consistency().representation);
  if (deadline_s && qos.deadline().period != eprosima::fastrtps::c_TimeInfinite) {
    qos.deadline().period = toDuration(*deadline_s);
  }
  return qos;
}

fdds::DataWriter* createWriter(fdds::Publisher* publisher, fdds::Topic* topic, const fdds::DataWriterQos& qos,
                               const std::string& profile, fdds::DataWriterListener* listener,
                               const fdds::StatusMask& mask) {
  fdds::DataWriter* writer = publisher->create_datawriter(topic, qos, listener, mask);
  if (writer == nullptr) {
    throw std::runtime_error("cannot create the DDS writer of " + topic->get_name() + " (" + topic->get_type_name() +
                             ") with profile '" + profile + "'");
  }
  return writer;
}

fdds::DataReader* createReader(fdds::Subscriber* subscriber, fdds::Topic* topic, const fdds::DataReaderQos& qos,
                               const std::string& profile, fdds::DataReaderListener* listener,
                               const fdds::StatusMask& mask) {
  fdds::DataReader* reader = subscriber->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr) {
    throw std::runtime_error("cannot create the DDS reader of " + topic->get_name() + " (" + topic->get_type_name() +
                             ") with profile '" + profile + "'");
  }
  return reader;
}

void deleteParticipant(fdds::DomainParticipant* participant) {
  if (participant == nullptr) return;
  const ReturnCode_t contained = participant->delete_contained_entities();
  if (contained != ReturnCode_t::RETCODE_OK) {
    spdlog::error("DDS teardown: delete_contained_entities failed ({})", returnCodeText(contained));
  }
  const ReturnCode_t deleted = fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  if (deleted != ReturnCode_t::RETCODE_OK) {
    spdlog::error("DDS teardown: delete_participant failed ({})", returnCodeText(deleted));
  }
}

std::string guidText(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::string text;
  char byte[3];
  for (auto value : guid.guidPrefix.value) {
    std::snprintf(byte, sizeof(byte), "%02x", value);
    text += byte;
  }
  text += '.';
  for (auto value : guid.entityId.value) {
    std::snprintf(byte, sizeof(byte), "%02x", value);
    text += byte;
  }
  return text;
}

const char* qosPolicyName(fdds::QosPolicyId_t policy) {
  switch (policy) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "DISABLE_POSITIVE_ACKS";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    default:
      return "another policy";
  }
}

}  // namespace cdik::node::dds
