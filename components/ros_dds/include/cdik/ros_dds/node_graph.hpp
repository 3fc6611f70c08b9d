#pragma once
// Makes a plain Fast DDS participant show up as a ROS 2 node: publishes ros_discovery_info
// (rmw_dds_common/msg/ParticipantEntitiesInfo, RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1, no "rt/" prefix)
// with the participant's gid and one NodeEntitiesInfo {namespace, name, reader gids, writer gids}. That topic
// is the only place ROS tools learn node names from (`ros2 node list`, and `ros2 param`, which waits for
// the node name before it calls a service).
//
// Two layouts share that one type name: Humble's Gid is char[24], Iron's and Jazzy's char[16]; a peer of the
// other layout misreads the sample (Humble: "empty node name returned by the RMW layer", or no node at all).
// RosDistro picks the layout; on kAuto the announcer publishes the 16-byte layout until the first ROS 2 peer's
// ros_discovery_info writer is discovered and then follows that peer: Iron-and-later RMWs put a type hash in
// the writer's USER_DATA, Humble's do not (discovery.hpp). Peers of both kinds at once: the first one wins and a
// warning says to choose with the config.
//
// Thread-safe: entities may be added from any thread; each change republishes the whole sample.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <memory>
#include <string>
#include <vector>

namespace cdik::ros_dds {

/// Which ROS 2 graph layout to speak: kHumble (24-byte Gid), kJazzy (Iron and later, 16 bytes), or kAuto.
enum class RosDistro { kAuto, kHumble, kJazzy };
const char* toString(RosDistro distro);
/// "auto" | "humble" | "jazzy" (also "iron", "rolling": the 16-byte layout); throws std::invalid_argument.
RosDistro parseRosDistro(const std::string& text);

class NodeGraphAnnouncer {
 public:
  /// Creates the ros_discovery_info writer and publishes the node with no entities yet.
  /// Throws std::runtime_error when an entity cannot be created.
  NodeGraphAnnouncer(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_namespace = "/",
                     const std::string& node_name = "cdik", RosDistro distro = RosDistro::kAuto);
  ~NodeGraphAnnouncer();
  NodeGraphAnnouncer(const NodeGraphAnnouncer&) = delete;
  NodeGraphAnnouncer& operator=(const NodeGraphAnnouncer&) = delete;

  /// Adds the node's readers and writers (publishes once for the whole call). Duplicates are ignored.
  void addEntities(const std::vector<eprosima::fastrtps::rtps::GUID_t>& readers,
                   const std::vector<eprosima::fastrtps::rtps::GUID_t>& writers);
  void addReader(const eprosima::fastrtps::rtps::GUID_t& reader) { addEntities({reader}, {}); }
  void addWriter(const eprosima::fastrtps::rtps::GUID_t& writer) { addEntities({}, {writer}); }
  /// For entities that are deleted before the node is.
  void removeEntities(const std::vector<eprosima::fastrtps::rtps::GUID_t>& readers,
                      const std::vector<eprosima::fastrtps::rtps::GUID_t>& writers);

  /// The announced entities, for tests and logs.
  std::vector<eprosima::fastrtps::rtps::GUID_t> readers() const;
  std::vector<eprosima::fastrtps::rtps::GUID_t> writers() const;

  /// The layout published now: kHumble or kJazzy (never kAuto).
  RosDistro layout() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::ros_dds
