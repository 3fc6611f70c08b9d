#include "cdik/parameters/parameter_client.hpp"

#include <algorithm>
#include <thread>

#include "cdik/parameters/ros_names.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/service_client.hpp"
#include "parameter_services.hpp"

namespace cdik::parameters {

using namespace detail;

struct ParameterClient::Impl {
  Impl(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_fqn)
      : dds(participant, "parameter client of " + node_fqn),
        list(dds, node_fqn),
        get(dds, node_fqn),
        set(dds, node_fqn),
        set_atomically(dds, node_fqn),
        describe(dds, node_fqn),
        get_types(dds, node_fqn) {}

  ~Impl() { dds.deleteAll(); }

  bool matched(const std::string& service) const {
    if (service == ListParametersService::kName) return list.matched();
    if (service == GetParametersService::kName) return get.matched();
    if (service == SetParametersService::kName) return set.matched();
    if (service == SetParametersAtomicallyService::kName) return set_atomically.matched();
    if (service == DescribeParametersService::kName) return describe.matched();
    if (service == GetParameterTypesService::kName) return get_types.matched();
    throw std::invalid_argument("no parameter service named '" + service + "'");
  }

  ros_dds::DdsEntities dds;
  ros_dds::ServiceClient<ListParametersService> list;
  ros_dds::ServiceClient<GetParametersService> get;
  ros_dds::ServiceClient<SetParametersService> set;
  ros_dds::ServiceClient<SetParametersAtomicallyService> set_atomically;
  ros_dds::ServiceClient<DescribeParametersService> describe;
  ros_dds::ServiceClient<GetParameterTypesService> get_types;
  ros_dds::RequesterCounters counters;
};

ParameterClient::ParameterClient(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_fqn)
    : impl_(std::make_unique<Impl>(participant, node_fqn)) {}

ParameterClient::~ParameterClient() = default;

bool ParameterClient::waitForServices(Duration timeout, const std::vector<std::string>& services) {
  const std::vector<std::string>& wanted = services.empty() ? parameterServiceNames() : services;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (std::all_of(wanted.begin(), wanted.end(), [this](const std::string& s) { return impl_->matched(s); })) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    // Matching is reported on Fast DDS's discovery thread; polling a flag every few ms costs nothing here.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::optional<rcl_interfaces::msg::dds_::ListParametersResult_> ParameterClient::listParameters(
    const std::vector<std::string>& prefixes, std::uint64_t depth, Duration timeout) {
  ListParametersService::Request request;
  request.prefixes(prefixes);
  request.depth(depth);
  auto response = impl_->list.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->result();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterValue_>> ParameterClient::getParameters(
    const std::vector<std::string>& names, Duration timeout) {
  GetParametersService::Request request;
  request.names(names);
  auto response = impl_->get.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->values();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::SetParametersResult_>> ParameterClient::setParameters(
    const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout) {
  SetParametersService::Request request;
  request.parameters(parameters);
  auto response = impl_->set.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->results();
}

std::optional<rcl_interfaces::msg::dds_::SetParametersResult_> ParameterClient::setParametersAtomically(
    const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout) {
  SetParametersAtomicallyService::Request request;
  request.parameters(parameters);
  auto response = impl_->set_atomically.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->result();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterDescriptor_>> ParameterClient::describeParameters(
    const std::vector<std::string>& names, Duration timeout) {
  DescribeParametersService::Request request;
  request.names(names);
  auto response = impl_->describe.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->descriptors();
}

std::optional<std::vector<std::uint8_t>> ParameterClient::getParameterTypes(const std::vector<std::string>& names,
                                                                            Duration timeout) {
  GetParameterTypesService::Request request;
  request.names(names);
  auto response = impl_->get_types.call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->types();
}

ParameterClientCounters ParameterClient::counters() const {
  return {impl_->counters.replies, impl_->counters.foreign_replies};
}

}  // namespace cdik::parameters
