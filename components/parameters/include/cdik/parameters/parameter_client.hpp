#pragma once
// A client of a node's six parameter services over plain Fast DDS, written as an rmw_fastrtps client writes
// them: each request carries WriteParams.related_sample_identity.writer_guid = this client's reply reader
// GUID, and a reply is ours when its related_sample_identity is {that GUID, our request's sequence number}.
// Replies to other clients (every client's reply reader receives every reply) are counted and dropped.
//
// Calls are synchronous and a client is used from one thread at a time.

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rcl_interfaces/msg/ListParametersResult.h"
#include "rcl_interfaces/msg/Parameter.h"
#include "rcl_interfaces/msg/ParameterDescriptor.h"
#include "rcl_interfaces/msg/ParameterValue.h"
#include "rcl_interfaces/msg/SetParametersResult.h"

namespace cdik::parameters {

struct ParameterClientCounters {
  std::uint64_t replies = 0;          ///< replies correlated to one of our requests
  std::uint64_t foreign_replies = 0;  ///< replies to other clients, ignored
};

class ParameterClient {
 public:
  using Duration = std::chrono::milliseconds;

  /// Creates a requester (request writer + reply reader) for each of `services` (parameterServiceNames(); all six
  /// when empty): with DDS Security, an enclave may be allowed some services and not others. Throws
  /// std::runtime_error when an endpoint cannot be created (with security: the permissions refuse it), and a call
  /// of a service not made throws std::logic_error.
  ParameterClient(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_fqn = "/cdik",
                  const std::vector<std::string>& services = {});
  ~ParameterClient();
  ParameterClient(const ParameterClient&) = delete;
  ParameterClient& operator=(const ParameterClient&) = delete;

  /// Waits until the named services (all six when empty) are matched in both directions; false on timeout.
  bool waitForServices(Duration timeout, const std::vector<std::string>& services = {});

  /// Each returns nullopt when no correlated reply arrived within `timeout`.
  std::optional<rcl_interfaces::msg::dds_::ListParametersResult_> listParameters(
      const std::vector<std::string>& prefixes, std::uint64_t depth, Duration timeout);
  std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterValue_>> getParameters(
      const std::vector<std::string>& names, Duration timeout);
  std::optional<std::vector<rcl_interfaces::msg::dds_::SetParametersResult_>> setParameters(
      const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout);
  std::optional<rcl_interfaces::msg::dds_::SetParametersResult_> setParametersAtomically(
      const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout);
  std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterDescriptor_>> describeParameters(
      const std::vector<std::string>& names, Duration timeout);
  std::optional<std::vector<std::uint8_t>> getParameterTypes(const std::vector<std::string>& names, Duration timeout);

  ParameterClientCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::parameters
