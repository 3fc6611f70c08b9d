#include "cdik/ros_dds/diagnostics.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <spdlog/spdlog.h>

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::iHandle2GUID;
using eprosima::fastrtps::types::ReturnCode_t;

const char* returnCodeText(const ReturnCode_t& code) {
  switch (code()) {
    case ReturnCode_t::RETCODE_OK:
      return "OK";
    case ReturnCode_t::RETCODE_ERROR:
      return "ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED:
      return "UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER:
      return "BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET:
      return "PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES:
      return "OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED:
      return "NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY:
      return "IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY:
      return "INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED:
      return "ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT:
      return "TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA:
      return "NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION:
      return "ILLEGAL_OPERATION";
    default:
      return "unknown return code";
  }
}

const char* qosPolicyName(fdds::QosPolicyId_t policy) {
  switch (policy) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "DISABLE_POSITIVE_ACKS";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    default:
      return "another policy";
  }
}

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

void EndpointRecord::recordMatch(const eprosima::fastrtps::rtps::InstanceHandle_t& remote, int change, int count,
                                 const char* remote_kind) {
  matched_.update(iHandle2GUID(remote), change);
  if (change != 0) {
    const auto log_level = level_ == MatchLogLevel::kInfo ? spdlog::level::info : spdlog::level::debug;
    spdlog::log(log_level, "{}: a {} {} ({} now)", topic_, remote_kind, change > 0 ? "matched" : "left", count);
  }
  onMatchChanged();
}

void EndpointRecord::warnIncompatible(fdds::QosPolicyId_t policy, const char* remote_kind,
                                      const char* remote_role) const {
  spdlog::warn("{}: a {} was not matched: incompatible {} QoS (qos/README.md says what a ROS 2 {} must use)", topic_,
               remote_kind, qosPolicyName(policy), remote_role);
}

void ReaderDiagnostics::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  recordMatch(status.last_publication_handle, status.current_count_change, status.current_count, "writer");
}

void ReaderDiagnostics::on_requested_incompatible_qos(fdds::DataReader*,
                                                      const fdds::RequestedIncompatibleQosStatus& status) {
  warnIncompatible(status.last_policy_id, "writer", "publisher");
}

void ReaderDiagnostics::on_requested_deadline_missed(fdds::DataReader*,
                                                     const fdds::RequestedDeadlineMissedStatus& status) {
  addDeadlineMisses(status.total_count_change);
}

fdds::StatusMask ReaderDiagnostics::mask(bool with_data_available) {
  fdds::StatusMask mask = fdds::StatusMask::subscription_matched() << fdds::StatusMask::requested_incompatible_qos()
                                                                   << fdds::StatusMask::requested_deadline_missed();
  if (with_data_available) mask << fdds::StatusMask::data_available();
  return mask;
}

void WriterDiagnostics::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  recordMatch(status.last_subscription_handle, status.current_count_change, status.current_count, "reader");
}

void WriterDiagnostics::on_offered_incompatible_qos(fdds::DataWriter*,
                                                    const fdds::OfferedIncompatibleQosStatus& status) {
  warnIncompatible(status.last_policy_id, "reader", "subscriber");
}

void WriterDiagnostics::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& status) {
  addDeadlineMisses(status.total_count_change);
}

fdds::StatusMask WriterDiagnostics::mask() {
  return fdds::StatusMask::publication_matched()
         << fdds::StatusMask::offered_deadline_missed() << fdds::StatusMask::offered_incompatible_qos();
}

}  // namespace cdik::ros_dds
