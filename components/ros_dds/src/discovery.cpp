#include "cdik/ros_dds/discovery.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "cdik/ros_dds/names.hpp"

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

void ParticipantDiscovery::on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const GuidPrefix_t& prefix = info.info.m_guid.guidPrefix;
  switch (info.status) {
    case ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
      vendors_[prefix] = ros_dds::vendorOf(info.info.m_VendorId);
      break;
    case ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
    case ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
      vendors_.erase(prefix);
      break;
    default:
      break;
  }
}

void ParticipantDiscovery::on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  if (info.status != WriterDiscoveryInfo::DISCOVERED_WRITER) return;
  if (std::string(info.info.topicName().c_str()) != kDiscoveryInfoTopic) return;
  const std::vector<eprosima::fastrtps::rtps::octet>& data = info.info.m_qos.m_userData.data_vec();
  const std::string user_data(data.begin(), data.end());
  GraphPeer peer;
  peer.participant = info.info.guid().guidPrefix;
  peer.has_type_hash = user_data.find("typehash=") != std::string::npos;
  std::vector<std::function<void(const GraphPeer&)>> observers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto vendor = vendors_.find(peer.participant);
    peer.vendor = vendor == vendors_.end() ? Vendor::kUnknown : vendor->second;
    graph_peers_.push_back(peer);
    for (const auto& [id, observer] : observers_) observers.push_back(observer);
  }
  for (const auto& observer : observers) observer(peer);
}

#if HAVE_SECURITY
void ParticipantDiscovery::onParticipantAuthentication(fdds::DomainParticipant* participant,
                                                       eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  const std::string local = participant != nullptr ? participant->get_qos().name().to_string() : std::string();
  if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) {
    spdlog::warn(
        "DDS security refused: participant {}: its authentication failed or its permissions do not admit "
        "it to this domain; {} matches none of its endpoints",
        formatGuid(info.guid), local);
  } else {
    spdlog::debug("DDS security: participant {} authenticated by {}", formatGuid(info.guid), local);
  }
}
#endif

Vendor ParticipantDiscovery::vendorOf(const GuidPrefix_t& participant) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = vendors_.find(participant);
  return found == vendors_.end() ? Vendor::kUnknown : found->second;
}

int ParticipantDiscovery::addGraphObserver(const std::function<void(const GraphPeer&)>& observer) {
  std::vector<GraphPeer> seen;
  int id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = next_observer_++;
    observers_[id] = observer;  // first: a peer discovered from now on is not missed (seen twice is harmless)
    seen = graph_peers_;
  }
  for (const GraphPeer& peer : seen) observer(peer);
  return id;
}

void ParticipantDiscovery::removeGraphObserver(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  observers_.erase(id);
}

namespace {

std::mutex registry_mutex;
// Monitors live until their participant is deleted; one attached to a participant deleted elsewhere stays
// allocated (a Fast DDS thread may still hold it), which is a few hundred bytes per such participant.
std::map<fdds::DomainParticipant*, std::unique_ptr<ParticipantDiscovery>>& registry() {
  static std::map<fdds::DomainParticipant*, std::unique_ptr<ParticipantDiscovery>> monitors;
  return monitors;
}

}  // namespace

ParticipantDiscovery& discoveryOf(fdds::DomainParticipant* participant) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto& monitors = registry();
  auto found = monitors.find(participant);
  if (found != monitors.end()) return *found->second;
  auto monitor = std::make_unique<ParticipantDiscovery>();
  participant->set_listener(monitor.get(), fdds::StatusMask::none());
  return *monitors.emplace(participant, std::move(monitor)).first->second;
}

namespace detail {

ParticipantDiscovery* newDiscovery() {
  return new ParticipantDiscovery();
}

void registerDiscovery(fdds::DomainParticipant* participant, ParticipantDiscovery* discovery) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry()[participant].reset(discovery);
}

void forgetDiscovery(fdds::DomainParticipant* participant) {
  std::unique_ptr<ParticipantDiscovery> monitor;
  {
    std::lock_guard<std::mutex> lock(registry_mutex);
    auto found = registry().find(participant);
    if (found == registry().end()) return;
    monitor = std::move(found->second);
    registry().erase(found);
  }
  // Deleted after the participant: no discovery thread can call it any more.
}

}  // namespace detail

}  // namespace cdik::ros_dds
