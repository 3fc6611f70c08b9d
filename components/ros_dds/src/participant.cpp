#include "cdik/ros_dds/participant.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <memory>
#include <stdexcept>
#include <typeinfo>
#include <vector>

#include "cdik/ros_dds/diagnostics.hpp"
#include "cdik/ros_dds/discovery.hpp"
#include "cdik/ros_dds/fastdds_log.hpp"
#include "cdik/ros_dds/qos.hpp"
#include "cdik/ros_dds/security.hpp"
#include "unicast_udp_transport.hpp"

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kTransportsProperty = "cdik.transports";

/// The transports a participant profile names in its "cdik.transports" property (qos/cdik_qos.xml explains
/// why not <userTransports>): the XML-defined descriptors by transport_id, instead of the builtin transports.
void applyTransportsProperty(const std::string& profile, fdds::DomainParticipantQos& qos) {
  const std::string* ids =
      eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), kTransportsProperty);
  if (ids == nullptr) return;  // builtin transports (SHM + UDPv4, Fast DDS's defaults)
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
  if (names.empty()) {
    throw std::runtime_error("participant profile '" + profile + "': " + kTransportsProperty + " is empty");
  }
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

/// Every plain UDPv4 transport of the profile becomes a detail::UnicastUdpv4Transport (its header says why: a
/// Fast DDS 2.9.1 abort beside ROS 2 Jazzy's default RMW). Fast DDS's builtin transports (a profile without
/// "cdik.transports") cannot be replaced this way and are left as they are (qos/README.md says so).
void selectUnicastLocators(fdds::DomainParticipantQos& qos) {
  for (auto& transport : qos.transport().user_transports) {
    if (!transport || typeid(*transport) != typeid(eprosima::fastdds::rtps::UDPv4TransportDescriptor)) continue;
    const auto& settings = static_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor&>(*transport);
    transport = std::make_shared<detail::UnicastUdpv4TransportDescriptor>(settings);
  }
}

}  // namespace

fdds::DomainParticipantQos participantQos(const std::string& profile, const std::string& name,
                                          const std::string& enclave) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  loadRos2Profiles();
  // Also the profiles of $FASTRTPS_DEFAULT_PROFILES_FILE (deployment files such as
  // deploy/fastdds-unicast-peers.xml): Fast DDS itself loads that file only in the first create_participant,
  // after the profile lookup below.
  factory->load_profiles();
  fdds::DomainParticipantQos qos;
  const ReturnCode_t found = factory->get_participant_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("participant profile '" + profile + "' is not in the loaded QoS file (" +
                             returnCodeText(found) + ")");
  }
  qos.name(name);
  applyTransportsProperty(profile, qos);
  selectUnicastLocators(qos);
  const std::string user_data = "enclave=" + enclave + ";";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  return qos;
}

namespace {

fdds::DomainParticipant* createWithQos(int domain_id, const std::string& profile, const std::string& name,
                                       const fdds::DomainParticipantQos& qos) {
  routeFastDdsLogToSpdlog();
  // The discovery monitor is the listener from the start: a peer discovered before it was set would be missed.
  std::unique_ptr<ParticipantDiscovery> discovery(detail::newDiscovery());
  fdds::DomainParticipant* participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain_id), qos, discovery.get(), fdds::StatusMask::none());
  if (participant == nullptr) {
    throw std::runtime_error("cannot create the DDS participant '" + name + "' on domain " + std::to_string(domain_id) +
                             " with profile '" + profile + "'");
  }
  detail::registerDiscovery(participant, discovery.release());
  return participant;
}

}  // namespace

fdds::DomainParticipant* createParticipant(int domain_id, const std::string& profile, const std::string& name,
                                           const std::string& enclave) {
  return createWithQos(domain_id, profile, name, participantQos(profile, name, enclave));
}

fdds::DomainParticipant* createParticipant(int domain_id, const std::string& profile, const std::string& name,
                                           const SecurityConfig& security) {
  // rcl's enclave is "/" unless one is given; a plaintext node keeps it.
  fdds::DomainParticipantQos qos = participantQos(profile, name, security.enabled ? security.enclave : "/");
  const std::string unsecured = applySecurity(security, qos);  // throws SecurityError naming the file
  if (!unsecured.empty()) spdlog::warn("DDS security: {}", unsecured);
  if (security.enabled && unsecured.empty()) {
    spdlog::info("DDS security: enclave {} from {} (authentication, access control, encryption by its governance)",
                 security.enclave, enclaveFolder(security));
  }
  return createWithQos(domain_id, profile, name, qos);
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
    return;
  }
  detail::forgetDiscovery(participant);
}

}  // namespace cdik::ros_dds
