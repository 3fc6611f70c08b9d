#pragma once
// What a ROS 2 user needs to see when a topic does not connect, said the same way by every component: readable
// return codes and QoS policy names, and endpoint listeners that log matches and incompatible QoS, count the
// matched remote endpoints (by GUID: Fast DDS 2.9 does not implement get_matched_subscriptions(), so matches
// are tracked from the matched-status callbacks, as rmw_fastrtps does for its services) and count deadline
// misses. Owners derive from them to add their own callbacks.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>

namespace cdik::ros_dds {

const char* returnCodeText(const eprosima::fastrtps::types::ReturnCode_t& code);

/// The name of a QoS policy id ("DEADLINE", "RELIABILITY", ...).
const char* qosPolicyName(eprosima::fastdds::dds::QosPolicyId_t policy);

/// The GUIDs of the remote endpoints currently matched with one local endpoint (thread-safe).
class MatchedEndpoints {
 public:
  void update(const eprosima::fastrtps::rtps::GUID_t& remote, int count_change);
  bool contains(const eprosima::fastrtps::rtps::GUID_t& remote) const;
  /// Any matched endpoint in the participant with this GUID prefix.
  bool containsParticipant(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> guids_;
};

/// How loudly matches are logged: the node's topics at info (a user watches them connect), service endpoints
/// at debug (every `ros2 param` call matches and leaves twelve of them).
enum class MatchLogLevel { kInfo, kDebug };

/// What the reader and the writer diagnostics both keep: the topic, the matched remote endpoints, the deadline
/// misses; and how they log a match or an incompatible QoS.
class EndpointRecord {
 public:
  const std::string& topic() const { return topic_; }
  const MatchedEndpoints& matched() const { return matched_; }
  std::uint64_t deadlineMisses() const { return deadline_misses_.load(std::memory_order_relaxed); }

 protected:
  EndpointRecord(std::string topic, MatchLogLevel level) : topic_(std::move(topic)), level_(level) {}
  ~EndpointRecord() = default;
  /// A match change of the remote endpoint `remote` (a "writer" or a "reader"): tracked, logged, onMatchChanged().
  void recordMatch(const eprosima::fastrtps::rtps::InstanceHandle_t& remote, int change, int count,
                   const char* remote_kind);
  /// `remote_kind` was not matched because of `policy`; `remote_role` says what a ROS 2 peer must change.
  void warnIncompatible(eprosima::fastdds::dds::QosPolicyId_t policy, const char* remote_kind,
                        const char* remote_role) const;
  void addDeadlineMisses(int count) {
    deadline_misses_.fetch_add(static_cast<std::uint64_t>(count), std::memory_order_relaxed);
  }
  /// After every match change, on the DDS thread.
  virtual void onMatchChanged() {}

 private:
  std::string topic_;
  MatchLogLevel level_;
  MatchedEndpoints matched_;
  std::atomic<std::uint64_t> deadline_misses_{0};
};

class ReaderDiagnostics : public eprosima::fastdds::dds::DataReaderListener, public EndpointRecord {
 public:
  explicit ReaderDiagnostics(std::string topic, MatchLogLevel level = MatchLogLevel::kInfo)
      : EndpointRecord(std::move(topic), level) {}
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;

  /// The statuses these callbacks handle (data_available is the owner's, when it overrides it).
  static eprosima::fastdds::dds::StatusMask mask(bool with_data_available);
};

class WriterDiagnostics : public eprosima::fastdds::dds::DataWriterListener, public EndpointRecord {
 public:
  explicit WriterDiagnostics(std::string topic, MatchLogLevel level = MatchLogLevel::kInfo)
      : EndpointRecord(std::move(topic), level) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter* writer,
                                   const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override;
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter* writer,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override;

  static eprosima::fastdds::dds::StatusMask mask();
};

}  // namespace cdik::ros_dds
