#include "cdik/ros_dds/entities.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "cdik/ros_dds/diagnostics.hpp"
#include "cdik/ros_dds/fastdds_log.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/qos.hpp"
#include "cdik/ros_dds/type_hash.hpp"

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Appends "typehash=RIHS01_...;" for the type, as Jazzy's RMWs do (Humble's ignore it).
template <typename Qos>
Qos withTypeHash(const Qos& qos, const std::string& type_name) {
  const std::string entry = typeHashUserData(type_name);
  if (entry.empty()) return qos;
  Qos tagged = qos;
  std::vector<eprosima::fastrtps::rtps::octet> data = tagged.user_data().data_vec();
  data.insert(data.end(), entry.begin(), entry.end());
  tagged.user_data().data_vec(data);
  return tagged;
}

}  // namespace

fdds::Topic* createRosTopic(fdds::DomainParticipant* participant, const std::string& ros_topic,
                            fdds::TypeSupport& type) {
  const std::string dds_name = ddsTopicName(ros_topic);
  if (participant->find_type(type.get_type_name()).empty()) {
    const ReturnCode_t registered = type.register_type(participant);
    if (registered != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the DDS type " + type.get_type_name() + " (" +
                               returnCodeText(registered) + ")");
    }
  }
  if (fdds::TopicDescription* existing = participant->lookup_topicdescription(dds_name); existing != nullptr) {
    if (existing->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("topic " + ros_topic + " is used with two types: " + existing->get_type_name() +
                               " and " + type.get_type_name());
    }
    return dynamic_cast<fdds::Topic*>(existing);
  }
  fdds::Topic* topic = participant->create_topic(dds_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("cannot create the DDS topic " + dds_name + " of type " + type.get_type_name());
  }
  return topic;
}

fdds::Publisher* createPublisher(fdds::DomainParticipant* participant) {
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher == nullptr) throw std::runtime_error("cannot create a DDS publisher");
  return publisher;
}

fdds::Subscriber* createSubscriber(fdds::DomainParticipant* participant) {
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber == nullptr) throw std::runtime_error("cannot create a DDS subscriber");
  return subscriber;
}

fdds::DataWriter* createWriter(fdds::Publisher* publisher, fdds::Topic* topic, const fdds::DataWriterQos& qos,
                               const std::string& profile, fdds::DataWriterListener* listener,
                               const fdds::StatusMask& mask) {
  fdds::DataWriter* writer =
      publisher->create_datawriter(topic, withTypeHash(qos, topic->get_type_name()), listener, mask);
  if (writer == nullptr) {
    throw std::runtime_error("cannot create the DDS writer of " + topic->get_name() + " (" + topic->get_type_name() +
                             ") with profile '" + profile + "'");
  }
  nameLocalEndpoint(writer->guid(), topic->get_name());
  return writer;
}

fdds::DataReader* createReader(fdds::Subscriber* subscriber, fdds::Topic* topic, const fdds::DataReaderQos& qos,
                               const std::string& profile, fdds::DataReaderListener* listener,
                               const fdds::StatusMask& mask) {
  fdds::DataReader* reader =
      subscriber->create_datareader(topic, withTypeHash(qos, topic->get_type_name()), listener, mask);
  if (reader == nullptr) {
    throw std::runtime_error("cannot create the DDS reader of " + topic->get_name() + " (" + topic->get_type_name() +
                             ") with profile '" + profile + "'");
  }
  nameLocalEndpoint(reader->guid(), topic->get_name());
  return reader;
}

DdsEntities::DdsEntities(fdds::DomainParticipant* participant, std::string owner)
    : participant_(participant), owner_(std::move(owner)) {
  if (!participant_) fail("no DomainParticipant was given");
}

DdsEntities::~DdsEntities() {
  deleteAll();
}

void DdsEntities::fail(const std::string& what) const {
  throw std::runtime_error(owner_ + ": " + what);
}

std::string DdsEntities::registerType(const fdds::TypeSupport& type) {
  std::string name = type.get_type_name();
  // Another component of the same participant may have registered it already: that is the same type.
  if (!participant_->find_type(name).empty()) return name;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) fail("cannot register type " + name);
  registered_types_.push_back(name);
  return name;
}

fdds::Topic* DdsEntities::topic(const std::string& name, const std::string& type_name) {
  // A topic can exist once per participant; share it when another component created it first.
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    if (existing->get_type_name() != type_name) {
      fail("topic " + name + " exists with type " + existing->get_type_name() + ", not " + type_name);
    }
    auto* found = dynamic_cast<fdds::Topic*>(existing);
    if (!found) fail("topic " + name + " exists but is not a plain Topic");
    return found;
  }
  fdds::Topic* created = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!created) fail("cannot create topic " + name + " of type " + type_name);
  created_topics_.push_back(created);
  return created;
}

fdds::Publisher* DdsEntities::publisher() {
  if (!publisher_) {
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (!publisher_) fail("cannot create a Publisher");
  }
  return publisher_;
}

fdds::Subscriber* DdsEntities::subscriber() {
  if (!subscriber_) {
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!subscriber_) fail("cannot create a Subscriber");
  }
  return subscriber_;
}

fdds::DataWriterQos DdsEntities::writerQos(const std::string& profile, std::optional<double> deadline_s) {
  return ros_dds::writerQos(publisher(), profile, deadline_s);
}

fdds::DataReaderQos DdsEntities::readerQos(const std::string& profile, std::optional<double> deadline_s) {
  return ros_dds::readerQos(subscriber(), profile, deadline_s);
}

fdds::DataWriter* DdsEntities::createWriterOfType(const std::string& topic_name, const fdds::TypeSupport& type,
                                                  const fdds::DataWriterQos& qos, fdds::DataWriterListener* listener,
                                                  bool announce_type_hash, const fdds::StatusMask& mask) {
  const std::string type_name = registerType(type);
  fdds::Topic* writer_topic = topic(topic_name, type_name);
  fdds::DataWriter* writer =
      publisher()->create_datawriter(writer_topic, announce_type_hash ? withTypeHash(qos, type_name) : qos, listener,
                                     listener ? mask : fdds::StatusMask::none());
  if (!writer) fail("cannot create a DataWriter on " + topic_name + " (" + type_name + ")");
  nameLocalEndpoint(writer->guid(), topic_name);
  writers_.push_back(writer);
  return writer;
}

fdds::DataReader* DdsEntities::createReaderOfType(const std::string& topic_name, const fdds::TypeSupport& type,
                                                  const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener,
                                                  bool announce_type_hash, const fdds::StatusMask& mask) {
  const std::string type_name = registerType(type);
  fdds::Topic* reader_topic = topic(topic_name, type_name);
  fdds::DataReader* reader =
      subscriber()->create_datareader(reader_topic, announce_type_hash ? withTypeHash(qos, type_name) : qos, listener,
                                      listener ? mask : fdds::StatusMask::none());
  if (!reader) fail("cannot create a DataReader on " + topic_name + " (" + type_name + ")");
  nameLocalEndpoint(reader->guid(), topic_name);
  readers_.push_back(reader);
  return reader;
}

void DdsEntities::deleteWriter(fdds::DataWriter* writer) {
  const auto found = std::find(writers_.begin(), writers_.end(), writer);
  if (found == writers_.end()) return;
  fdds::Topic* writer_topic = writer->get_topic();
  const std::string type_name = writer_topic->get_type_name();
  writer->set_listener(nullptr);
  forgetLocalEndpoint(writer->guid());
  publisher_->delete_datawriter(writer);
  writers_.erase(found);
  const auto topic_it = std::find(created_topics_.begin(), created_topics_.end(), writer_topic);
  if (topic_it != created_topics_.end() && participant_->delete_topic(writer_topic) == ReturnCode_t::RETCODE_OK) {
    created_topics_.erase(topic_it);
  }
  const auto type_it = std::find(registered_types_.begin(), registered_types_.end(), type_name);
  if (type_it != registered_types_.end() && participant_->unregister_type(type_name) == ReturnCode_t::RETCODE_OK) {
    registered_types_.erase(type_it);
  }
}

void DdsEntities::deleteAll() {
  // Listeners first: a callback must not run into an entity that is being deleted.
  for (fdds::DataWriter* writer : writers_) writer->set_listener(nullptr);
  for (fdds::DataReader* reader : readers_) reader->set_listener(nullptr);
  for (auto it = writers_.rbegin(); it != writers_.rend(); ++it) {
    forgetLocalEndpoint((*it)->guid());
    publisher_->delete_datawriter(*it);
  }
  for (auto it = readers_.rbegin(); it != readers_.rend(); ++it) {
    forgetLocalEndpoint((*it)->guid());
    subscriber_->delete_datareader(*it);
  }
  writers_.clear();
  readers_.clear();
  if (publisher_) participant_->delete_publisher(publisher_);
  if (subscriber_) participant_->delete_subscriber(subscriber_);
  publisher_ = nullptr;
  subscriber_ = nullptr;
  for (auto it = created_topics_.rbegin(); it != created_topics_.rend(); ++it) {
    // Still in use by another component of this participant: it goes with the participant.
    if (participant_->delete_topic(*it) != ReturnCode_t::RETCODE_OK) {
      spdlog::debug("{}: topic {} still in use, left to its participant", owner_, (*it)->get_name());
    }
  }
  created_topics_.clear();
  registered_types_.clear();  // types stay registered until the participant goes (another user may share them)
}

}  // namespace cdik::ros_dds
