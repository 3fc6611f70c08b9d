#pragma once
// What discovery tells about the peers of one participant that ROS 2 plumbing needs: each remote participant's
// RTPS vendor (rmw_cyclonedds and rmw_fastrtps put services differently on the wire, service_server.hpp) and
// whether the peers' ros_discovery_info writers carry a type hash in their USER_DATA (Iron and later do, Humble
// does not: the two use different Gid layouts under one type name, node_graph.hpp).
//
// createParticipant() installs it as the participant's listener, so nothing discovered is missed; discoveryOf()
// finds it. Thread-safe; observers are called on Fast DDS's discovery thread and must only take note.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <functional>
#include <map>
#include <mutex>
#include <vector>

#include "cdik/ros_dds/guid.hpp"

namespace cdik::ros_dds {

/// A remote ros_discovery_info writer as discovery saw it.
struct GraphPeer {
  eprosima::fastrtps::rtps::GuidPrefix_t participant;
  Vendor vendor = Vendor::kUnknown;
  bool has_type_hash = false;  // true: an Iron-or-later RMW (16-byte Gid); false: Humble's (24 bytes)
};

class ParticipantDiscovery final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  /// Logs each remote participant a secured participant refuses (authentication or its permissions failed:
  /// no certificate, another CA, an expired one) and, at debug level, each it authenticates.
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif

  /// The vendor of a discovered participant (kUnknown when not, or no longer, discovered).
  Vendor vendorOf(const eprosima::fastrtps::rtps::GuidPrefix_t& participant) const;

  /// Calls `observer` for every graph peer seen so far and for each one discovered later. Returns an id for
  /// removeGraphObserver(), which must be called before the observer's captures die.
  int addGraphObserver(const std::function<void(const GraphPeer&)>& observer);
  void removeGraphObserver(int id);

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, Vendor> vendors_;
  std::vector<GraphPeer> graph_peers_;
  std::map<int, std::function<void(const GraphPeer&)>> observers_;
  int next_observer_ = 1;
};

/// The discovery of a participant made by createParticipant(); for one made otherwise, a monitor attached now
/// with set_listener (peers discovered before that are missed). Never null for a non-null participant.
ParticipantDiscovery& discoveryOf(eprosima::fastdds::dds::DomainParticipant* participant);

namespace detail {
/// createParticipant()/deleteParticipant() bookkeeping.
ParticipantDiscovery* newDiscovery();  // owned by the caller until registered
void registerDiscovery(eprosima::fastdds::dds::DomainParticipant* participant, ParticipantDiscovery* discovery);
void forgetDiscovery(eprosima::fastdds::dds::DomainParticipant* participant);
}  // namespace detail

}  // namespace cdik::ros_dds
