#pragma once
// Makes a plain Fast DDS participant show up as a ROS 2 node: publishes ros_discovery_info
// (rmw_dds_common/msg/ParticipantEntitiesInfo, RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1, no "rt/" prefix)
// with the participant's gid and one NodeEntitiesInfo {namespace, name, reader gids, writer gids}. That topic
// is the only place ROS tools learn node names from (`ros2 node list`, and `ros2 param`, which waits for
// the node name before it calls a service).
//
// Thread-safe: entities may be added from any thread; each change republishes the whole sample.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <memory>
#include <string>
#include <vector>

namespace cdik::parameters {

class NodeGraphAnnouncer {
 public:
  /// Creates the ros_discovery_info writer and publishes the node with no entities yet.
  /// Throws std::runtime_error when an entity cannot be created.
  NodeGraphAnnouncer(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_namespace = "/",
                     const std::string& node_name = "cdik");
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

  /// Adds "enclave=<enclave>;" to the participant USER_DATA, as rmw does (call before creating the participant).
  static void addRos2ParticipantUserData(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                         const std::string& enclave = "/");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::parameters
