#include "cdik/ros_dds/node_graph.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "cdik/ros_dds/discovery.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/names.hpp"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "rmw_dds_common_humble/msg/ParticipantEntitiesInfoPubSubTypes.h"

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;

const char* toString(RosDistro distro) {
  switch (distro) {
    case RosDistro::kHumble:
      return "humble";
    case RosDistro::kJazzy:
      return "jazzy";
    case RosDistro::kAuto:
    default:
      return "auto";
  }
}

RosDistro parseRosDistro(const std::string& text) {
  if (text == "auto") return RosDistro::kAuto;
  if (text == "humble") return RosDistro::kHumble;
  if (text == "jazzy" || text == "iron" || text == "kilted" || text == "rolling") return RosDistro::kJazzy;
  throw std::invalid_argument("'" + text + "' is not a ROS 2 distro cdik speaks; allowed: auto, humble, jazzy " +
                              "(iron, kilted and rolling have jazzy's graph layout)");
}

namespace {

constexpr const char* kDiscoveryInfoProfile = "ros2_discovery_info_writer";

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

/// One layout's sample: the 16 GUID bytes, zero-padded to the layout's Gid size.
template <typename Info, typename Node, typename Gid>
Info buildInfo(const GUID_t& participant, const std::string& node_namespace, const std::string& node_name,
               const std::vector<GUID_t>& readers, const std::vector<GUID_t>& writers) {
  auto gid = [](const GUID_t& guid) {
    Gid value;
    const GuidBytes bytes = guidBytes(guid);
    std::fill(value.data().begin(), value.data().end(), 0);
    std::copy(bytes.begin(), bytes.end(), value.data().begin());
    return value;
  };
  Node node;
  node.node_namespace(node_namespace);
  node.node_name(node_name);
  for (const GUID_t& reader : readers) node.reader_gid_seq().push_back(gid(reader));
  for (const GUID_t& writer : writers) node.writer_gid_seq().push_back(gid(writer));
  Info info;
  // The participant's full GUID (entity id 0.0.1.c1), as rmw_fastrtps builds it: ROS matches this gid
  // against the participants it discovers.
  info.gid(gid(participant));
  info.node_entities_info_seq().push_back(node);
  return info;
}

}  // namespace

struct NodeGraphAnnouncer::Impl {
  Impl(fdds::DomainParticipant* participant, const std::string& node_namespace, const std::string& node_name,
       RosDistro distro)
      : dds(participant, "node graph announcer " + fullyQualifiedNodeName(node_namespace, node_name)),
        node_namespace(node_namespace),
        node_name(node_name),
        configured(distro),
        layout(distro == RosDistro::kHumble ? RosDistro::kHumble : RosDistro::kJazzy) {
    createWriter();
  }

  void createWriter() {
    if (layout == RosDistro::kJazzy) {
      writer = dds.createWriter<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(kDiscoveryInfoTopic,
                                                                                               kDiscoveryInfoProfile);
      return;
    }
    // Humble's layout under the one ROS type name; Humble knows no type hashes, so none is announced.
    fdds::TypeSupport humble(new rmw_dds_common_humble::msg::dds_::ParticipantEntitiesInfo_PubSubType());
    humble->setName("rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
    writer = dds.createWriterOfType(kDiscoveryInfoTopic, humble, dds.writerQos(kDiscoveryInfoProfile), nullptr,
                                    /*announce_type_hash=*/false);
  }

  // Called with `mutex` held, so that two changes cannot publish out of order.
  void publish() {
    const GUID_t participant = dds.participant()->guid();
    bool written = false;
    if (layout == RosDistro::kJazzy) {
      auto info =
          buildInfo<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_, rmw_dds_common::msg::dds_::NodeEntitiesInfo_,
                    rmw_dds_common::msg::dds_::Gid_>(participant, node_namespace, node_name, readers, writers);
      written = writer->write(&info);
    } else {
      auto info =
          buildInfo<rmw_dds_common_humble::msg::dds_::ParticipantEntitiesInfo_,
                    rmw_dds_common_humble::msg::dds_::NodeEntitiesInfo_, rmw_dds_common_humble::msg::dds_::Gid_>(
              participant, node_namespace, node_name, readers, writers);
      written = writer->write(&info);
    }
    if (!written) spdlog::error("{}: writing ros_discovery_info failed", node_name);
  }

  /// On the discovery thread: only decide, the worker switches.
  void onGraphPeer(const GraphPeer& peer) {
    if (peer.participant == dds.participant()->guid().guidPrefix) return;
    const RosDistro seen = peer.has_type_hash ? RosDistro::kJazzy : RosDistro::kHumble;
    std::lock_guard<std::mutex> lock(switch_mutex);
    if (!decided) {
      decided = true;
      wanted = seen;
      switch_condition.notify_all();
      return;
    }
    if (seen != wanted && !mixed_warned) {
      mixed_warned = true;
      spdlog::warn(
          "ROS 2 peers of both graph layouts on this domain (Humble's 24-byte and Iron-or-later's 16-byte Gid in "
          "ros_discovery_info, participant {} is {}): {} stays announced in the {} layout; set ros.distro to choose",
          formatGuid(GUID_t(peer.participant, eprosima::fastrtps::rtps::c_EntityId_RTPSParticipant)), toString(seen),
          node_name, toString(wanted));
    }
  }

  void runSwitcher() {
    std::unique_lock<std::mutex> lock(switch_mutex);
    while (true) {
      switch_condition.wait(lock, [this] { return stopping || (decided && wanted != applied); });
      if (stopping) return;
      const RosDistro target = wanted;
      applied = target;
      lock.unlock();
      {
        std::lock_guard<std::mutex> graph_lock(mutex);
        if (layout != target) {
          spdlog::info("{}: a ROS 2 {} peer discovered: ros_discovery_info now in its layout", node_name,
                       target == RosDistro::kHumble ? "Humble" : "Iron-or-later");
          dds.deleteWriter(writer);
          layout = target;
          createWriter();
          publish();
        }
      }
      lock.lock();
    }
  }

  void startAutoDetection() {
    if (configured != RosDistro::kAuto) return;
    applied = layout;
    switcher = std::thread([this] { runSwitcher(); });
    observer_id = discoveryOf(dds.participant()).addGraphObserver([this](const GraphPeer& peer) { onGraphPeer(peer); });
  }

  void stopAutoDetection() {
    if (observer_id != 0) discoveryOf(dds.participant()).removeGraphObserver(observer_id);
    observer_id = 0;
    {
      std::lock_guard<std::mutex> lock(switch_mutex);
      stopping = true;
    }
    switch_condition.notify_all();
    if (switcher.joinable()) switcher.join();
  }

  DdsEntities dds;
  std::string node_namespace;
  std::string node_name;
  RosDistro configured;
  fdds::DataWriter* writer = nullptr;
  mutable std::mutex mutex;  // guards layout, writer and the entity lists
  RosDistro layout;
  std::vector<GUID_t> readers;
  std::vector<GUID_t> writers;

  std::mutex switch_mutex;  // guards the auto-detection state below
  std::condition_variable switch_condition;
  bool decided = false;
  bool mixed_warned = false;
  bool stopping = false;
  RosDistro wanted = RosDistro::kJazzy;
  RosDistro applied = RosDistro::kJazzy;
  std::thread switcher;
  int observer_id = 0;
};

NodeGraphAnnouncer::NodeGraphAnnouncer(fdds::DomainParticipant* participant, const std::string& node_namespace,
                                       const std::string& node_name, RosDistro distro)
    : impl_(std::make_unique<Impl>(participant, node_namespace, node_name, distro)) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->publish();
  }
  impl_->startAutoDetection();
}

NodeGraphAnnouncer::~NodeGraphAnnouncer() {
  impl_->stopAutoDetection();
}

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

RosDistro NodeGraphAnnouncer::layout() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->layout;
}

}  // namespace cdik::ros_dds
