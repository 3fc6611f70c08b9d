#pragma once
// DDS plumbing for the test side of multi-process tests: a participant on the test's own domain, a typed
// reader that waits for samples, a typed writer that waits for matching (never a fixed sleep), and the test
// server process.

#include <fastdds/rtps/common/InstanceHandle.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace cdik::parameters::testing {

namespace dds = eprosima::fastdds::dds;
using std::chrono::milliseconds;

/// Generous: the first match between two processes sometimes takes ~3 s on these machines.
inline constexpr milliseconds kMatchTimeout{15000};
inline constexpr milliseconds kReplyTimeout{10000};

/// Polls `condition` (a flag set by a Fast DDS thread) until it holds or `timeout` passes.
template <typename Condition>
bool eventually(Condition condition, milliseconds timeout = kMatchTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return true;
}

class TestParticipant {
 public:
  explicit TestParticipant(int domain) {
    participant_ =
        dds::DomainParticipantFactory::get_instance()->create_participant(domain, dds::PARTICIPANT_QOS_DEFAULT);
    if (!participant_) throw std::runtime_error("cannot create a participant on domain " + std::to_string(domain));
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a publisher or subscriber");
  }
  ~TestParticipant() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  TestParticipant(const TestParticipant&) = delete;
  TestParticipant& operator=(const TestParticipant&) = delete;

  dds::DomainParticipant* get() const { return participant_; }
  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }

  template <typename PubSubType>
  dds::Topic* topic(const std::string& name) {
    dds::TypeSupport type(new PubSubType());
    if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
    if (auto* existing = participant_->lookup_topicdescription(name)) return dynamic_cast<dds::Topic*>(existing);
    dds::Topic* created = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!created) throw std::runtime_error("cannot create topic " + name);
    return created;
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

/// Counts matches and remembers the matched remote endpoint GUIDs.
class MatchRecorder : public dds::DataWriterListener, public dds::DataReaderListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
    record(status.last_subscription_handle, status.current_count_change);
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    record(status.last_publication_handle, status.current_count_change);
  }
  std::size_t count() const { return count_; }
  std::set<eprosima::fastrtps::rtps::GUID_t> remotes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return remotes_;
  }

 private:
  void record(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, int change) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (change > 0) remotes_.insert(eprosima::fastrtps::rtps::iHandle2GUID(handle));
    count_ += change;
  }
  mutable std::mutex mutex_;
  std::atomic<int> count_{0};
  std::set<eprosima::fastrtps::rtps::GUID_t> remotes_;
};

template <typename PubSubType>
class TypedReader {
 public:
  using Sample = typename PubSubType::type;

  TypedReader(TestParticipant& participant, const std::string& topic, const dds::DataReaderQos& qos) {
    reader_ = participant.subscriber()->create_datareader(participant.topic<PubSubType>(topic), qos, &matches_,
                                                          dds::StatusMask::subscription_matched());
    if (!reader_) throw std::runtime_error("cannot create a reader on " + topic);
  }

  /// The next sample (with its info) within `timeout`, or nullopt.
  std::optional<Sample> take(milliseconds timeout, dds::SampleInfo* info_out = nullptr) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    Sample sample;
    dds::SampleInfo info;
    while (true) {
      while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (info_out) *info_out = info;
        return sample;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return std::nullopt;
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now).count();
      reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(static_cast<int32_t>(left / 1000000000),
                                                                      static_cast<uint32_t>(left % 1000000000)));
    }
  }

  bool waitForMatch(milliseconds timeout = kMatchTimeout) {
    return eventually([this] { return matches_.count() > 0; }, timeout);
  }
  const MatchRecorder& matches() const { return matches_; }
  dds::DataReader* get() const { return reader_; }

 private:
  MatchRecorder matches_;
  dds::DataReader* reader_ = nullptr;
};

template <typename PubSubType>
class TypedWriter {
 public:
  using Sample = typename PubSubType::type;

  TypedWriter(TestParticipant& participant, const std::string& topic, const dds::DataWriterQos& qos) {
    writer_ = participant.publisher()->create_datawriter(participant.topic<PubSubType>(topic), qos, &matches_,
                                                         dds::StatusMask::publication_matched());
    if (!writer_) throw std::runtime_error("cannot create a writer on " + topic);
  }

  bool waitForMatch(milliseconds timeout = kMatchTimeout) {
    return eventually([this] { return matches_.count() > 0; }, timeout);
  }
  bool write(Sample sample) { return writer_->write(&sample); }
  const MatchRecorder& matches() const { return matches_; }
  dds::DataWriter* get() const { return writer_; }

 private:
  MatchRecorder matches_;
  dds::DataWriter* writer_ = nullptr;
};

/// The test server (tests/param_test_server.cpp) on `domain`, started and ready (its endpoints exist).
class TestServer {
 public:
  explicit TestServer(int domain, std::vector<std::string> extra_arguments = {}) {
    std::vector<std::string> argv = {CDIK_PARAM_TEST_SERVER_EXE, "--domain", std::to_string(domain)};
    argv.insert(argv.end(), extra_arguments.begin(), extra_arguments.end());
    process_ = std::make_unique<ChildProcess>(argv);
    const auto ready = process_->waitForLine([](const std::string& line) { return line.rfind("ready", 0) == 0; },
                                             kMatchTimeout, &lines_);
    if (!ready) throw std::runtime_error("the test server did not start");
  }

  /// The next line starting with `prefix`, e.g. "rejected clearance"; reads on from where the last call ended.
  std::optional<std::string> waitForLine(const std::string& prefix, milliseconds timeout = kReplyTimeout) {
    return process_->waitForLine([&](const std::string& line) { return line.rfind(prefix, 0) == 0; }, timeout, &lines_);
  }
  const std::vector<std::string>& lines() const { return lines_; }
  ChildProcess& process() { return *process_; }

 private:
  std::unique_ptr<ChildProcess> process_;
  std::vector<std::string> lines_;
};

}  // namespace cdik::parameters::testing
