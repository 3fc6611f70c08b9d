#pragma once
// Creating DDS entities the ROS 2 way, failing loudly: every creation is checked and a failure throws
// std::runtime_error naming the entity, its topic, its type and the profile (a missing endpoint would otherwise
// only show as silence on the wire). Every reader and writer carries its type's ROS 2 type hash in its USER_DATA
// ("typehash=RIHS01_...;", as Jazzy's RMWs do; type_hash.hpp).
//
// Two ways to own them: the free functions for a component that owns its participant and deletes everything with
// it (deleteParticipant), and DdsEntities for a component that lives in a participant it does not own.

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdik::ros_dds {

/// Registers `type` with the participant (idempotent: a type of that name registered before is the same type)
/// and creates (or finds) the topic of an absolute ROS topic name ("/a/b" -> "rt/a/b").
eprosima::fastdds::dds::Topic* createRosTopic(eprosima::fastdds::dds::DomainParticipant* participant,
                                              const std::string& ros_topic, eprosima::fastdds::dds::TypeSupport& type);

eprosima::fastdds::dds::Publisher* createPublisher(eprosima::fastdds::dds::DomainParticipant* participant);
eprosima::fastdds::dds::Subscriber* createSubscriber(eprosima::fastdds::dds::DomainParticipant* participant);

/// `profile` only names the QoS in the error message.
eprosima::fastdds::dds::DataWriter* createWriter(
    eprosima::fastdds::dds::Publisher* publisher, eprosima::fastdds::dds::Topic* topic,
    const eprosima::fastdds::dds::DataWriterQos& qos, const std::string& profile,
    eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
    const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none());
eprosima::fastdds::dds::DataReader* createReader(
    eprosima::fastdds::dds::Subscriber* subscriber, eprosima::fastdds::dds::Topic* topic,
    const eprosima::fastdds::dds::DataReaderQos& qos, const std::string& profile,
    eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
    const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none());

/// The entities one component creates in a participant it does not own: a publisher, a subscriber, topics (DDS
/// names: "rt/...", "rq/...", "ros_discovery_info"), writers and readers, deleted in reverse order of creation.
class DdsEntities {
 public:
  /// `owner` names the component in error messages ("parameter server /cdik").
  DdsEntities(eprosima::fastdds::dds::DomainParticipant* participant, std::string owner);
  ~DdsEntities();
  DdsEntities(const DdsEntities&) = delete;
  DdsEntities& operator=(const DdsEntities&) = delete;

  /// A writer / reader with the QoS of a profile (qos.hpp) or a given QoS.
  template <typename PubSubType>
  eprosima::fastdds::dds::DataWriter* createWriter(const std::string& dds_topic, const std::string& profile,
                                                   eprosima::fastdds::dds::DataWriterListener* listener = nullptr) {
    return createWriterOfType(dds_topic, eprosima::fastdds::dds::TypeSupport(new PubSubType()), writerQos(profile),
                              listener);
  }
  template <typename PubSubType>
  eprosima::fastdds::dds::DataReader* createReader(const std::string& dds_topic, const std::string& profile,
                                                   eprosima::fastdds::dds::DataReaderListener* listener = nullptr) {
    return createReaderOfType(dds_topic, eprosima::fastdds::dds::TypeSupport(new PubSubType()), readerQos(profile),
                              listener);
  }

  /// With a type support of the caller's (e.g. registered under another name than its own, node_graph.hpp).
  /// `announce_type_hash` false: no type hash in USER_DATA (a layout whose hash is not its name's, Humble's graph).
  /// `mask`: the statuses the listener gets (none without a listener).
  eprosima::fastdds::dds::DataWriter* createWriterOfType(
      const std::string& dds_topic, const eprosima::fastdds::dds::TypeSupport& type,
      const eprosima::fastdds::dds::DataWriterQos& qos, eprosima::fastdds::dds::DataWriterListener* listener,
      bool announce_type_hash = true,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());
  eprosima::fastdds::dds::DataReader* createReaderOfType(
      const std::string& dds_topic, const eprosima::fastdds::dds::TypeSupport& type,
      const eprosima::fastdds::dds::DataReaderQos& qos, eprosima::fastdds::dds::DataReaderListener* listener,
      bool announce_type_hash = true,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::all());

  /// Deletes one writer and, when nothing else uses them, its topic and type (to re-create it with another
  /// type of the same name).
  void deleteWriter(eprosima::fastdds::dds::DataWriter* writer);

  /// A profile's QoS (qos.hpp: XCDR1; `deadline_s` replaces a finite deadline).
  eprosima::fastdds::dds::DataWriterQos writerQos(const std::string& profile,
                                                  std::optional<double> deadline_s = std::nullopt);
  eprosima::fastdds::dds::DataReaderQos readerQos(const std::string& profile,
                                                  std::optional<double> deadline_s = std::nullopt);

  /// A listener that lives as long as these entities: it is destroyed only after every entity is deleted,
  /// so no Fast DDS thread can call into a destroyed listener, not even when a later creation throws.
  template <typename Listener, typename... Arguments>
  Listener* makeWriterListener(Arguments&&... arguments) {
    writer_listeners_.push_back(std::make_unique<Listener>(std::forward<Arguments>(arguments)...));
    return static_cast<Listener*>(writer_listeners_.back().get());
  }
  template <typename Listener, typename... Arguments>
  Listener* makeReaderListener(Arguments&&... arguments) {
    reader_listeners_.push_back(std::make_unique<Listener>(std::forward<Arguments>(arguments)...));
    return static_cast<Listener*>(reader_listeners_.back().get());
  }

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }

  /// Deletes every entity now (idempotent); the destructor calls it.
  void deleteAll();

 private:
  std::string registerType(const eprosima::fastdds::dds::TypeSupport& type);
  eprosima::fastdds::dds::Topic* topic(const std::string& name, const std::string& type_name);
  eprosima::fastdds::dds::Publisher* publisher();
  eprosima::fastdds::dds::Subscriber* subscriber();
  [[noreturn]] void fail(const std::string& what) const;

  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::string owner_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<eprosima::fastdds::dds::Topic*> created_topics_;  // topics found in the participant are not ours
  std::vector<std::string> registered_types_;                   // likewise types
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataWriterListener>> writer_listeners_;
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataReaderListener>> reader_listeners_;
};

}  // namespace cdik::ros_dds
