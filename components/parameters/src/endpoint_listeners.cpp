#include "endpoint_listeners.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <spdlog/spdlog.h>

namespace cdik::parameters::detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::iHandle2GUID;

void MatchedEndpoints::update(const GUID_t& remote, int count_change) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_change > 0) guids_.insert(remote);
  if (count_change < 0) guids_.erase(remote);
}

bool MatchedEndpoints::contains(const GUID_t& remote) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return guids_.count(remote) > 0;
}

bool MatchedEndpoints::containsParticipant(const GuidPrefix_t& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const GUID_t& guid : guids_) {
    if (guid.guidPrefix == prefix) return true;
  }
  return false;
}

std::size_t MatchedEndpoints::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return guids_.size();
}

void WriterMatchListener::on_publication_matched(dds::DataWriter* /*writer*/,
                                                 const dds::PublicationMatchedStatus& status) {
  matched_.update(iHandle2GUID(status.last_subscription_handle), status.current_count_change);
  if (wake_) wake_->notify();
}

void WriterMatchListener::on_offered_incompatible_qos(dds::DataWriter* /*writer*/,
                                                      const dds::OfferedIncompatibleQosStatus& status) {
  spdlog::warn("{}: a reader asks for QoS this writer does not offer (policy id {})", topic_, status.last_policy_id);
}

void ReaderEventListener::on_data_available(dds::DataReader* /*reader*/) {
  if (wake_) wake_->notify();
}

void ReaderEventListener::on_subscription_matched(dds::DataReader* /*reader*/,
                                                  const dds::SubscriptionMatchedStatus& status) {
  matched_.update(iHandle2GUID(status.last_publication_handle), status.current_count_change);
  if (wake_) wake_->notify();
}

void ReaderEventListener::on_requested_incompatible_qos(dds::DataReader* /*reader*/,
                                                        const dds::RequestedIncompatibleQosStatus& status) {
  spdlog::warn("{}: a writer does not offer the QoS this reader asks for (policy id {})", topic_,
               status.last_policy_id);
}

}  // namespace cdik::parameters::detail
