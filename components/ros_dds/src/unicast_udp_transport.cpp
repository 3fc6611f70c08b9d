#include "unicast_udp_transport.hpp"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/common/LocatorList.hpp>

#include <utility>
#include <vector>

namespace cdik::ros_dds::detail {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::LocatorSelector;
using eprosima::fastrtps::rtps::LocatorSelectorEntry;
using eprosima::fastrtps::rtps::SenderResource;

namespace {

/// The send function of a SenderResource is protected; a pointer to it named through a derived class is the
/// standard way to reach it without changing Fast DDS.
struct SendFunctionAccess : SenderResource {
  using Function = decltype(SendFunctionAccess::send_lambda_);
  static Function& of(SenderResource& resource) { return resource.*(&SendFunctionAccess::send_lambda_); }
};

/// Fast DDS's send of one UDPv4 sender resource, then the repeater's look at what was sent.
struct RepeatingSend {
  SendFunctionAccess::Function inner;
  std::shared_ptr<SedpHeartbeatRepeater> repeater;

  bool operator()(const eprosima::fastrtps::rtps::octet* data, uint32_t size,
                  eprosima::fastrtps::rtps::LocatorsIterator* begin, eprosima::fastrtps::rtps::LocatorsIterator* end,
                  const std::chrono::steady_clock::time_point& deadline) const {
    if (!repeater->observe(data, size)) return inner(data, size, begin, end, deadline);
    // Only here (a new peer's first SEDP heartbeat) are the destinations copied: the iterators are single-pass.
    std::vector<eprosima::fastrtps::rtps::Locator_t> destinations;
    for (eprosima::fastrtps::rtps::LocatorsIterator& it = *begin; it != *end; ++it) destinations.push_back(*it);
    eprosima::fastrtps::rtps::Locators first(destinations.cbegin());
    eprosima::fastrtps::rtps::Locators last(destinations.cend());
    const bool sent = inner(data, size, &first, &last, deadline);
    repeater->schedule(data, size, destinations);
    return sent;
  }
};

}  // namespace

UnicastUdpv4Transport::UnicastUdpv4Transport(std::unique_ptr<rtps::TransportInterface> udp)
    : rtps::TransportInterface(udp->kind()), udp_(std::move(udp)) {}

void UnicastUdpv4Transport::select_locators(LocatorSelector& selector) const {
  auto& entries = selector.transport_starts();
  for (std::size_t index = 0; index < entries.size(); ++index) {
    LocatorSelectorEntry* entry = entries[index];
    if (!entry->transport_should_process) continue;
    bool has_unicast = false;
    bool selected = false;
    for (std::size_t j = 0; j < entry->unicast.size(); ++j) {
      if (!udp_->IsLocatorSupported(entry->unicast[j])) continue;
      has_unicast = true;
      // Already selected for another entry (the same participant's other endpoint): one datagram serves both.
      if (selector.is_selected(entry->unicast[j])) continue;
      entry->state.unicast.push_back(j);
      selected = true;
    }
    if (!has_unicast) {
      for (std::size_t j = 0; j < entry->multicast.size(); ++j) {
        if (!udp_->IsLocatorSupported(entry->multicast[j])) continue;
        if (!selector.is_selected(entry->multicast[j])) {
          entry->state.multicast.push_back(j);
          selected = true;
        }
        break;
      }
    }
    if (selected) selector.select(index);
  }
}

bool UnicastUdpv4Transport::init(const eprosima::fastrtps::rtps::PropertyPolicy* properties) {
  return udp_->init(properties);
}
bool UnicastUdpv4Transport::IsInputChannelOpen(const Locator& locator) const {
  return udp_->IsInputChannelOpen(locator);
}
bool UnicastUdpv4Transport::IsLocatorSupported(const Locator& locator) const {
  return udp_->IsLocatorSupported(locator);
}
bool UnicastUdpv4Transport::is_locator_allowed(const Locator& locator) const {
  return udp_->is_locator_allowed(locator);
}
UnicastUdpv4Transport::Locator UnicastUdpv4Transport::RemoteToMainLocal(const Locator& remote) const {
  return udp_->RemoteToMainLocal(remote);
}
bool UnicastUdpv4Transport::transform_remote_locator(const Locator& remote_locator, Locator& result_locator) const {
  return udp_->transform_remote_locator(remote_locator, result_locator);
}
bool UnicastUdpv4Transport::OpenOutputChannel(rtps::SendResourceList& sender_resource_list, const Locator& locator) {
  const bool opened = udp_->OpenOutputChannel(sender_resource_list, locator);
  for (auto& resource : sender_resource_list) {
    if (!resource || resource->kind() != kind()) continue;
    auto& send = SendFunctionAccess::of(*resource);
    if (!send || send.target<RepeatingSend>() != nullptr) continue;  // none, or wrapped by an earlier call
    send = RepeatingSend{std::move(send), repeater_};
  }
  return opened;
}
bool UnicastUdpv4Transport::OpenInputChannel(const Locator& locator, rtps::TransportReceiverInterface* receiver,
                                             uint32_t max_message_size) {
  return udp_->OpenInputChannel(locator, receiver, max_message_size);
}
bool UnicastUdpv4Transport::CloseInputChannel(const Locator& locator) {
  return udp_->CloseInputChannel(locator);
}
bool UnicastUdpv4Transport::DoInputLocatorsMatch(const Locator& left, const Locator& right) const {
  return udp_->DoInputLocatorsMatch(left, right);
}
rtps::LocatorList UnicastUdpv4Transport::NormalizeLocator(const Locator& locator) {
  return udp_->NormalizeLocator(locator);
}
bool UnicastUdpv4Transport::is_local_locator(const Locator& locator) const {
  return udp_->is_local_locator(locator);
}
rtps::TransportDescriptorInterface* UnicastUdpv4Transport::get_configuration() {
  return udp_->get_configuration();
}
void UnicastUdpv4Transport::AddDefaultOutputLocator(rtps::LocatorList& default_list) {
  udp_->AddDefaultOutputLocator(default_list);
}
bool UnicastUdpv4Transport::getDefaultMetatrafficMulticastLocators(rtps::LocatorList& locators,
                                                                   uint32_t metatraffic_multicast_port) const {
  return udp_->getDefaultMetatrafficMulticastLocators(locators, metatraffic_multicast_port);
}
bool UnicastUdpv4Transport::getDefaultMetatrafficUnicastLocators(rtps::LocatorList& locators,
                                                                 uint32_t metatraffic_unicast_port) const {
  return udp_->getDefaultMetatrafficUnicastLocators(locators, metatraffic_unicast_port);
}
bool UnicastUdpv4Transport::getDefaultUnicastLocators(rtps::LocatorList& locators, uint32_t unicast_port) const {
  return udp_->getDefaultUnicastLocators(locators, unicast_port);
}
bool UnicastUdpv4Transport::fillMetatrafficMulticastLocator(Locator& locator,
                                                            uint32_t metatraffic_multicast_port) const {
  return udp_->fillMetatrafficMulticastLocator(locator, metatraffic_multicast_port);
}
bool UnicastUdpv4Transport::fillMetatrafficUnicastLocator(Locator& locator, uint32_t metatraffic_unicast_port) const {
  return udp_->fillMetatrafficUnicastLocator(locator, metatraffic_unicast_port);
}
bool UnicastUdpv4Transport::configureInitialPeerLocator(Locator& locator,
                                                        const eprosima::fastrtps::rtps::PortParameters& port_params,
                                                        uint32_t domain_id, rtps::LocatorList& list) const {
  return udp_->configureInitialPeerLocator(locator, port_params, domain_id, list);
}
bool UnicastUdpv4Transport::fillUnicastLocator(Locator& locator, uint32_t well_known_port) const {
  return udp_->fillUnicastLocator(locator, well_known_port);
}
uint32_t UnicastUdpv4Transport::max_recv_buffer_size() const {
  return udp_->max_recv_buffer_size();
}
void UnicastUdpv4Transport::shutdown() {
  udp_->shutdown();
}
void UnicastUdpv4Transport::update_network_interfaces() {
  udp_->update_network_interfaces();
}

UnicastUdpv4TransportDescriptor::UnicastUdpv4TransportDescriptor(const rtps::UDPv4TransportDescriptor& settings)
    : rtps::UDPv4TransportDescriptor(settings) {}

rtps::TransportInterface* UnicastUdpv4TransportDescriptor::create_transport() const {
  // The plain descriptor's transport: Fast DDS's UDPv4Transport with this descriptor's settings.
  std::unique_ptr<rtps::TransportInterface> udp(rtps::UDPv4TransportDescriptor::create_transport());
  if (!udp) return nullptr;
  return new UnicastUdpv4Transport(std::move(udp));
}

}  // namespace cdik::ros_dds::detail
