#pragma once
// Listeners that record which remote endpoints are matched (by GUID) and wake a worker on new data or a
// match. Fast DDS 2.9 does not implement get_matched_subscriptions(), so matches are tracked from the
// matched-status callbacks, as rmw_fastrtps does for its services.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <mutex>
#include <set>
#include <string>

#include "wake_signal.hpp"

namespace cdik::parameters::detail {

/// The GUIDs of the remote endpoints currently matched with one local endpoint.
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

class WriterMatchListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  WriterMatchListener(std::string topic, WakeSignal* wake) : topic_(std::move(topic)), wake_(wake) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter* writer,
                                   const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override;
  const MatchedEndpoints& matchedReaders() const { return matched_; }

 private:
  std::string topic_;
  WakeSignal* wake_;
  MatchedEndpoints matched_;
};

class ReaderEventListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderEventListener(std::string topic, WakeSignal* wake) : topic_(std::move(topic)), wake_(wake) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  const MatchedEndpoints& matchedWriters() const { return matched_; }

 private:
  std::string topic_;
  WakeSignal* wake_;
  MatchedEndpoints matched_;
};

}  // namespace cdik::parameters::detail
