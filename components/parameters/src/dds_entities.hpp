#pragma once
// The DDS entities one component creates in a participant it does not own: a publisher, a subscriber, topics,
// writers and readers, deleted in reverse order of creation. Every creation is checked and a failure throws
// std::runtime_error naming the entity, its topic and its type: a missing endpoint would otherwise only show
// as silence on the wire.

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
#include <string>
#include <utility>
#include <vector>

namespace cdik::parameters::detail {

class DdsEntities {
 public:
  /// `owner` names the component in error messages ("parameter server /cdik").
  DdsEntities(eprosima::fastdds::dds::DomainParticipant* participant, std::string owner);
  ~DdsEntities();
  DdsEntities(const DdsEntities&) = delete;
  DdsEntities& operator=(const DdsEntities&) = delete;

  template <typename PubSubType>
  eprosima::fastdds::dds::DataWriter* createWriter(const std::string& topic,
                                                   const eprosima::fastdds::dds::DataWriterQos& qos,
                                                   eprosima::fastdds::dds::DataWriterListener* listener = nullptr) {
    return createWriterOfType(topic, registerType(eprosima::fastdds::dds::TypeSupport(new PubSubType())), qos,
                              listener);
  }

  template <typename PubSubType>
  eprosima::fastdds::dds::DataReader* createReader(const std::string& topic,
                                                   const eprosima::fastdds::dds::DataReaderQos& qos,
                                                   eprosima::fastdds::dds::DataReaderListener* listener = nullptr) {
    return createReaderOfType(topic, registerType(eprosima::fastdds::dds::TypeSupport(new PubSubType())), qos,
                              listener);
  }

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
  std::string registerType(eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::Topic* topic(const std::string& name, const std::string& type_name);
  eprosima::fastdds::dds::DataWriter* createWriterOfType(const std::string& topic, const std::string& type_name,
                                                         const eprosima::fastdds::dds::DataWriterQos& qos,
                                                         eprosima::fastdds::dds::DataWriterListener* listener);
  eprosima::fastdds::dds::DataReader* createReaderOfType(const std::string& topic, const std::string& type_name,
                                                         const eprosima::fastdds::dds::DataReaderQos& qos,
                                                         eprosima::fastdds::dds::DataReaderListener* listener);
  [[noreturn]] void fail(const std::string& what) const;

  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::string owner_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<eprosima::fastdds::dds::Topic*> created_topics_;  // topics found in the participant are not ours
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataWriterListener>> writer_listeners_;
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataReaderListener>> reader_listeners_;
};

}  // namespace cdik::parameters::detail
