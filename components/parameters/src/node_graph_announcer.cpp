#include "cdik/parameters/node_graph_announcer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <mutex>

#include "cdik/parameters/guid_bytes.hpp"
#include "cdik/parameters/qos_profiles.hpp"
#include "cdik/parameters/ros_names.hpp"
#include "dds_entities.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"

namespace cdik::parameters {

using eprosima::fastrtps::rtps::GUID_t;
using rmw_dds_common::msg::dds_::Gid_;

namespace {

Gid_ toGid(const GUID_t& guid) {
  Gid_ gid;
  gid.data(guidBytes(guid));
  return gid;
}

void addUnique(std::vector<GUID_t>& into, const std::vector<GUID_t>& guids) {
  for (const GUID_t& guid : guids) {
    if (std::find(into.begin(), into.end(), guid) == into.end()) into.push_back(guid);
  }
}

void removeAll(std::vector<GUID_t>& from, const std::vector<GUID_t>& guids) {
  from.erase(std::remove_if(from.begin(), from.end(),
                            [&](const GUID_t& g) { return std::find(guids.begin(), guids.end(), g) != guids.end(); }),
             from.end());
}

}  // namespace

struct NodeGraphAnnouncer::Impl {
  Impl(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_namespace,
       const std::string& node_name)
      : dds(participant, "node graph announcer " + fullyQualifiedNodeName(node_namespace, node_name)),
        node_namespace(node_namespace),
        node_name(node_name) {
    writer = dds.createWriter<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(kDiscoveryInfoTopic,
                                                                                             discoveryInfoWriterQos());
  }

  // Called with `mutex` held, so that two changes cannot publish out of order.
  void publish() {
    rmw_dds_common::msg::dds_::NodeEntitiesInfo_ node;
    node.node_namespace(node_namespace);
    node.node_name(node_name);
    for (const GUID_t& reader : readers) node.reader_gid_seq().push_back(toGid(reader));
    for (const GUID_t& writer_guid : writers) node.writer_gid_seq().push_back(toGid(writer_guid));
    rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ info;
    // The participant's full GUID (entity id 0.0.1.c1), as rmw_fastrtps builds it: ROS matches this gid
    // against the participants it discovers.
    info.gid(toGid(dds.participant()->guid()));
    info.node_entities_info_seq().push_back(node);
    if (!writer->write(&info)) spdlog::error("{}: writing ros_discovery_info failed", node_name);
  }

  detail::DdsEntities dds;
  std::string node_namespace;
  std::string node_name;
  eprosima::fastdds::dds::DataWriter* writer = nullptr;
  mutable std::mutex mutex;
  std::vector<GUID_t> readers;
  std::vector<GUID_t> writers;
};

NodeGraphAnnouncer::NodeGraphAnnouncer(eprosima::fastdds::dds::DomainParticipant* participant,
                                       const std::string& node_namespace, const std::string& node_name)
    : impl_(std::make_unique<Impl>(participant, node_namespace, node_name)) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->publish();
}

NodeGraphAnnouncer::~NodeGraphAnnouncer() = default;

void NodeGraphAnnouncer::addEntities(const std::vector<GUID_t>& readers, const std::vector<GUID_t>& writers) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  addUnique(impl_->readers, readers);
  addUnique(impl_->writers, writers);
  impl_->publish();
}

void NodeGraphAnnouncer::removeEntities(const std::vector<GUID_t>& readers, const std::vector<GUID_t>& writers) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  removeAll(impl_->readers, readers);
  removeAll(impl_->writers, writers);
  impl_->publish();
}

std::vector<GUID_t> NodeGraphAnnouncer::readers() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->readers;
}

std::vector<GUID_t> NodeGraphAnnouncer::writers() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->writers;
}

void NodeGraphAnnouncer::addRos2ParticipantUserData(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                                    const std::string& enclave) {
  const std::string text = "enclave=" + enclave + ";";
  std::vector<eprosima::fastrtps::rtps::octet> data = qos.user_data().data_vec();
  data.insert(data.end(), text.begin(), text.end());
  qos.user_data().data_vec(data);
}

}  // namespace cdik::parameters
