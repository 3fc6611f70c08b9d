#pragma once
// A UDPv4 transport that sends to each remote endpoint's unicast locators instead of choosing a multicast locator
// two endpoints share: Debian 12's Fast DDS 2.9.1 aborts otherwise (the reason is at UnicastUdpv4Transport).
// Private to cdik_ros_dds; participant.cpp puts it in place of every plain UDPv4 transport of a profile.

#include <fastdds/rtps/transport/TransportInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/common/LocatorSelector.hpp>

#include <memory>

#include "sedp_heartbeat_repeater.hpp"

namespace cdik::ros_dds::detail {

/// Fast DDS's own UDPv4 transport with two changes: the locator selection, and the first SEDP heartbeats to each
/// new peer sent again (SedpHeartbeatRepeater says why). The selection: Why: Fast DDS 2.9.1 (built with
/// statistics, as Debian's is) asserts `it != collection_.end()` (OutputTrafficManager.hpp:87) when it sends to a
/// locator for which it never opened an output channel. It opens channels only for the SELECTED locators of a
/// matched reader, and its UDP selection picks a multicast locator that two readers share in place of their unicast
/// ones; yet a reliable writer's per-reader messages (the heartbeat it sends at matching, GAPs, repairs) go to that
/// reader's unicast locators. Two ROS 2 Jazzy rmw_cyclonedds_cpp readers of one topic on another host (readers
/// announcing the SPDP multicast group) were enough to abort cdik_node (fixed upstream in eProsima/Fast-DDS#5704,
/// 2.10 and later). Selecting the unicast locators makes Fast DDS open them first. Cost: a sample for N remote
/// participants is N unicast datagrams, not one multicast datagram.
class UnicastUdpv4Transport final : public eprosima::fastdds::rtps::TransportInterface {
 public:
  using Locator = eprosima::fastrtps::rtps::Locator_t;

  explicit UnicastUdpv4Transport(std::unique_ptr<eprosima::fastdds::rtps::TransportInterface> udp);

  /// Per remote entry: every supported unicast locator not selected already by another entry; the first supported
  /// multicast locator (once per selector) only when the entry has no supported unicast locator.
  void select_locators(eprosima::fastrtps::rtps::LocatorSelector& selector) const override;

  // Everything else is Fast DDS's UDPv4 transport.
  bool init(const eprosima::fastrtps::rtps::PropertyPolicy* properties) override;
  bool IsInputChannelOpen(const Locator& locator) const override;
  bool IsLocatorSupported(const Locator& locator) const override;
  bool is_locator_allowed(const Locator& locator) const override;
  Locator RemoteToMainLocal(const Locator& remote) const override;
  bool transform_remote_locator(const Locator& remote_locator, Locator& result_locator) const override;
  /// Fast DDS's, then every UDPv4 sender resource of the list hands its datagrams to the heartbeat repeater.
  bool OpenOutputChannel(eprosima::fastdds::rtps::SendResourceList& sender_resource_list,
                         const Locator& locator) override;
  bool OpenInputChannel(const Locator& locator, eprosima::fastdds::rtps::TransportReceiverInterface* receiver,
                        uint32_t max_message_size) override;
  bool CloseInputChannel(const Locator& locator) override;
  bool DoInputLocatorsMatch(const Locator& left, const Locator& right) const override;
  eprosima::fastdds::rtps::LocatorList NormalizeLocator(const Locator& locator) override;
  bool is_local_locator(const Locator& locator) const override;
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override;
  void AddDefaultOutputLocator(eprosima::fastdds::rtps::LocatorList& default_list) override;
  bool getDefaultMetatrafficMulticastLocators(eprosima::fastdds::rtps::LocatorList& locators,
                                              uint32_t metatraffic_multicast_port) const override;
  bool getDefaultMetatrafficUnicastLocators(eprosima::fastdds::rtps::LocatorList& locators,
                                            uint32_t metatraffic_unicast_port) const override;
  bool getDefaultUnicastLocators(eprosima::fastdds::rtps::LocatorList& locators, uint32_t unicast_port) const override;
  bool fillMetatrafficMulticastLocator(Locator& locator, uint32_t metatraffic_multicast_port) const override;
  bool fillMetatrafficUnicastLocator(Locator& locator, uint32_t metatraffic_unicast_port) const override;
  bool configureInitialPeerLocator(Locator& locator, const eprosima::fastrtps::rtps::PortParameters& port_params,
                                   uint32_t domain_id, eprosima::fastdds::rtps::LocatorList& list) const override;
  bool fillUnicastLocator(Locator& locator, uint32_t well_known_port) const override;
  uint32_t max_recv_buffer_size() const override;
  void shutdown() override;
  void update_network_interfaces() override;

 private:
  std::unique_ptr<eprosima::fastdds::rtps::TransportInterface> udp_;
  std::shared_ptr<SedpHeartbeatRepeater> repeater_ = std::make_shared<SedpHeartbeatRepeater>();
};

/// A UDPv4 descriptor (every setting of the one it is made from) whose transport is a UnicastUdpv4Transport. It is
/// a UDPv4TransportDescriptor, so code that asks a profile's transports "is this UDPv4?" still gets yes.
class UnicastUdpv4TransportDescriptor final : public eprosima::fastdds::rtps::UDPv4TransportDescriptor {
 public:
  explicit UnicastUdpv4TransportDescriptor(const eprosima::fastdds::rtps::UDPv4TransportDescriptor& settings);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
};

}  // namespace cdik::ros_dds::detail
