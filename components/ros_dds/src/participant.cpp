#include "cdik/ros_dds/participant.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastdds/rtps/common/PortParameters.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <memory>
#include <stdexcept>
#include <vector>

#include "cdik/ros_dds/diagnostics.hpp"
#include "cdik/ros_dds/discovery.hpp"
#include "cdik/ros_dds/qos.hpp"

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

constexpr std::uint32_t kSameHostParticipants = 10;  // participant indices whose localhost ports are opened

/// Works around a Fast DDS 2.9.1 abort (eProsima/Fast-DDS#5704, fixed in 2.10 and later, not in Debian 12): with
/// its statistics module built in, sending to a locator for which the UDP transport never opened an output channel
/// fails the assertion `it != collection_.end()` in OutputTrafficManager.hpp. ROS 2 Jazzy's rmw_cyclonedds_cpp
/// (ParticipantIndex auto) makes that happen as soon as two of its participants are on the domain, on this host:
/// cdik died beside an rclpy node and one `ros2` command. Output channels are opened for the initial peers at
/// creation, so the default initial peers (the discovery multicast group and the localhost discovery ports of
/// participants 0..3) are given explicitly, widened to the discovery and user ports of participants 0..9 on
/// localhost; measured: no abort beside Jazzy Cyclone peers on one host. Only where the profile names no initial
/// peers, uses simple discovery (a deployment's own peer list or discovery server is left as it is) and has UDPv4
/// transports only (the initial peers given here replace the default ones, which for shared memory are SHM locators).
void openSameHostOutputChannels(int domain_id, fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (!builtin.initialPeersList.empty()) return;
  if (qos.transport().use_builtin_transports || qos.transport().user_transports.empty()) return;
  for (const auto& transport : qos.transport().user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(transport.get()) == nullptr) return;
  }
  if (builtin.discovery_config.discoveryProtocol != eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) return;
  const eprosima::fastrtps::rtps::PortParameters& ports = qos.wire_protocol().port;
  const auto domain = static_cast<std::uint32_t>(domain_id);
  eprosima::fastrtps::rtps::Locator_t multicast;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(multicast, 239, 255, 0, 1);
  multicast.port = ports.getMulticastPort(domain);
  builtin.initialPeersList.push_back(multicast);
  for (std::uint32_t index = 0; index < kSameHostParticipants; ++index) {
    const std::uint32_t discovery_port = ports.getUnicastPort(domain, index);
    // The user-traffic unicast port of the same participant: offsetd3 - offsetd1 above its discovery port.
    const std::uint32_t user_port = discovery_port + ports.offsetd3 - ports.offsetd1;
    for (std::uint32_t port : {discovery_port, user_port}) {
      eprosima::fastrtps::rtps::Locator_t localhost;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(localhost, 127, 0, 0, 1);
      localhost.port = port;
      builtin.initialPeersList.push_back(localhost);
    }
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
  const std::string user_data = "enclave=" + enclave + ";";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  return qos;
}

fdds::DomainParticipant* createParticipant(int domain_id, const std::string& profile, const std::string& name,
                                           const std::string& enclave) {
  fdds::DomainParticipantQos qos = participantQos(profile, name, enclave);
  openSameHostOutputChannels(domain_id, qos);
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
