// The locator selection of detail::UnicastUdpv4Transport against Fast DDS's own UDPv4 selection, on the situation
// that aborted cdik_node beside ROS 2 Jazzy's rmw_cyclonedds_cpp: two remote readers sharing a multicast locator.
// Fast DDS opens output channels only for what the selection returns, and a reliable writer's per-reader messages
// go to each reader's unicast locators: those must be selected.
#include <fastdds/rtps/transport/TransportInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <fastdds/rtps/common/LocatorSelector.hpp>
#include <fastdds/rtps/common/LocatorSelectorEntry.hpp>

#include <memory>
#include <set>
#include <string>

#include "../src/unicast_udp_transport.hpp"

namespace {

using eprosima::fastrtps::ResourceLimitedContainerConfig;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorSelector;
using eprosima::fastrtps::rtps::LocatorSelectorEntry;
namespace rtps = eprosima::fastdds::rtps;

Locator_t udp(int a, int b, int c, int d, uint32_t port) {
  Locator_t locator;
  IPLocator::setIPv4(locator, static_cast<eprosima::fastrtps::rtps::octet>(a),
                     static_cast<eprosima::fastrtps::rtps::octet>(b), static_cast<eprosima::fastrtps::rtps::octet>(c),
                     static_cast<eprosima::fastrtps::rtps::octet>(d));
  locator.port = port;
  return locator;
}

std::string text(const Locator_t& locator) {
  return IPLocator::ip_to_string(locator) + ":" + std::to_string(locator.port);
}

/// Remote readers: of participants 2 and 3 (unicast + the SPDP multicast group, as Cyclone's readers announce),
/// one multicast-only reader, and a second reader of participant 2 (its unicast locator is participant 2's).
struct Readers {
  LocatorSelectorEntry p2{4, 4}, p3{4, 4}, multicast_only{4, 4}, p2_second{4, 4};
  LocatorSelector selector{ResourceLimitedContainerConfig::fixed_size_configuration(8)};

  Readers() {
    const Locator_t group = udp(239, 255, 0, 1, 7401);
    add(p2, 2, {udp(10, 0, 0, 2, 7411)}, {group});
    add(p3, 3, {udp(10, 0, 0, 3, 7413)}, {group});
    add(multicast_only, 4, {}, {udp(239, 255, 0, 2, 7401)});
    add(p2_second, 5, {udp(10, 0, 0, 2, 7411)}, {group});
    selector.reset(true);
  }

  void add(LocatorSelectorEntry& entry, int id, std::initializer_list<Locator_t> unicast,
           std::initializer_list<Locator_t> multicast) {
    entry.remote_guid = GUID_t::unknown();
    entry.remote_guid.guidPrefix.value[0] = static_cast<eprosima::fastrtps::rtps::octet>(id);
    entry.remote_guid.entityId.value[3] = 7;
    for (const auto& locator : unicast) entry.unicast.push_back(locator);
    for (const auto& locator : multicast) entry.multicast.push_back(locator);
    selector.add_entry(&entry);
  }

  /// What Fast DDS opens output channels for (StatefulWriter::update_reader_info iterates the selection so).
  std::set<std::string> selectedBy(const rtps::TransportInterface& transport) {
    selector.selection_start();
    transport.select_locators(selector);
    std::set<std::string> selected;
    selector.for_each([&selected](const Locator_t& locator) { selected.insert(text(locator)); });
    return selected;
  }
};

std::unique_ptr<rtps::TransportInterface> initialised(rtps::TransportInterface* transport) {
  std::unique_ptr<rtps::TransportInterface> owned(transport);
  EXPECT_TRUE(owned && owned->init());
  return owned;
}

}  // namespace

TEST(UnicastUdpv4Transport, FastDdsOwnSelectionLeavesSharedMulticastReadersUnicastUnopened) {
  // The precondition of the abort, measured on Fast DDS itself: if this changes (a newer Fast DDS), the wrapper's
  // reason has gone and it can go too.
  rtps::UDPv4TransportDescriptor plain;
  auto transport = initialised(plain.create_transport());
  Readers readers;
  const std::set<std::string> selected = readers.selectedBy(*transport);
  EXPECT_EQ(selected.count("239.255.0.1:7401"), 1u);
  EXPECT_EQ(selected.count("10.0.0.2:7411"), 0u);
  EXPECT_EQ(selected.count("10.0.0.3:7413"), 0u);
}

TEST(UnicastUdpv4Transport, SelectsEveryReadersUnicastLocatorsOnceAndMulticastOnlyWhereNoUnicast) {
  rtps::UDPv4TransportDescriptor settings;
  settings.TTL = 3;
  cdik::ros_dds::detail::UnicastUdpv4TransportDescriptor descriptor(settings);
  EXPECT_EQ(descriptor.TTL, 3);
  auto transport = initialised(descriptor.create_transport());
  ASSERT_NE(dynamic_cast<cdik::ros_dds::detail::UnicastUdpv4Transport*>(transport.get()), nullptr);
  EXPECT_EQ(transport->kind(), LOCATOR_KIND_UDPv4);
  Readers readers;
  const std::set<std::string> selected = readers.selectedBy(*transport);
  EXPECT_EQ(selected, (std::set<std::string>{"10.0.0.2:7411", "10.0.0.3:7413", "239.255.0.2:7401"}));
  // Participant 2's second reader is served by the datagram to its first; it selects nothing of its own.
  EXPECT_TRUE(readers.p2_second.state.unicast.empty());
  EXPECT_TRUE(readers.p2_second.state.multicast.empty());
  // Selecting again (Fast DDS does, at every match) gives the same.
  EXPECT_EQ(readers.selectedBy(*transport), selected);
}

TEST(UnicastUdpv4Transport, LeavesOtherTransportsLocatorsToThem) {
  cdik::ros_dds::detail::UnicastUdpv4TransportDescriptor descriptor{rtps::UDPv4TransportDescriptor{}};
  auto transport = initialised(descriptor.create_transport());
  LocatorSelectorEntry shm_reader{2, 2};
  shm_reader.remote_guid.guidPrefix.value[0] = 9;
  shm_reader.remote_guid.entityId.value[3] = 7;
  Locator_t shm;
  shm.kind = LOCATOR_KIND_SHM;
  shm.port = 7411;
  shm_reader.unicast.push_back(shm);
  LocatorSelector selector{ResourceLimitedContainerConfig::fixed_size_configuration(2)};
  selector.add_entry(&shm_reader);
  selector.reset(true);
  selector.selection_start();
  transport->select_locators(selector);
  EXPECT_EQ(selector.selected_size(), 0u);
}
