#include "dds_entities.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace cdik::parameters::detail {

namespace dds = eprosima::fastdds::dds;

DdsEntities::DdsEntities(dds::DomainParticipant* participant, std::string owner)
    : participant_(participant), owner_(std::move(owner)) {
  if (!participant_) fail("no DomainParticipant was given");
}

DdsEntities::~DdsEntities() {
  deleteAll();
}

void DdsEntities::fail(const std::string& what) const {
  throw std::runtime_error(owner_ + ": " + what);
}

std::string DdsEntities::registerType(dds::TypeSupport type) {
  const std::string name = type.get_type_name();
  // Another component of the same participant may have registered it already: that is the same type.
  if (!participant_->find_type(name).empty()) return name;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) fail("cannot register type " + name);
  return name;
}

dds::Topic* DdsEntities::topic(const std::string& name, const std::string& type_name) {
  // A topic can exist once per participant; share it when another component created it first.
  if (dds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    if (existing->get_type_name() != type_name) {
      fail("topic " + name + " exists with type " + existing->get_type_name() + ", not " + type_name);
    }
    auto* topic = dynamic_cast<dds::Topic*>(existing);
    if (!topic) fail("topic " + name + " exists but is not a plain Topic");
    return topic;
  }
  dds::Topic* created = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!created) fail("cannot create topic " + name + " of type " + type_name);
  created_topics_.push_back(created);
  return created;
}

dds::DataWriter* DdsEntities::createWriterOfType(const std::string& topic_name, const std::string& type_name,
                                                 const dds::DataWriterQos& qos, dds::DataWriterListener* listener) {
  if (!publisher_) {
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    if (!publisher_) fail("cannot create a Publisher");
  }
  dds::Topic* writer_topic = topic(topic_name, type_name);
  dds::DataWriter* writer = publisher_->create_datawriter(writer_topic, qos, listener,
                                                          listener ? dds::StatusMask::all() : dds::StatusMask::none());
  if (!writer) fail("cannot create a DataWriter on " + topic_name + " (" + type_name + ")");
  writers_.push_back(writer);
  return writer;
}

dds::DataReader* DdsEntities::createReaderOfType(const std::string& topic_name, const std::string& type_name,
                                                 const dds::DataReaderQos& qos, dds::DataReaderListener* listener) {
  if (!subscriber_) {
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!subscriber_) fail("cannot create a Subscriber");
  }
  dds::Topic* reader_topic = topic(topic_name, type_name);
  dds::DataReader* reader = subscriber_->create_datareader(reader_topic, qos, listener,
                                                           listener ? dds::StatusMask::all() : dds::StatusMask::none());
  if (!reader) fail("cannot create a DataReader on " + topic_name + " (" + type_name + ")");
  readers_.push_back(reader);
  return reader;
}

void DdsEntities::deleteAll() {
  // Listeners first: a callback must not run into an entity that is being deleted.
  for (dds::DataWriter* writer : writers_) writer->set_listener(nullptr);
  for (dds::DataReader* reader : readers_) reader->set_listener(nullptr);
  for (auto it = writers_.rbegin(); it != writers_.rend(); ++it) publisher_->delete_datawriter(*it);
  for (auto it = readers_.rbegin(); it != readers_.rend(); ++it) subscriber_->delete_datareader(*it);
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
}

}  // namespace cdik::parameters::detail
