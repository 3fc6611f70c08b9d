#include "cdik/parameters/parameter_client.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <thread>

#include "cdik/parameters/ros_names.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/service_client.hpp"
#include "parameter_services.hpp"

namespace cdik::parameters {

using namespace detail;

struct ParameterClient::Impl {
  Impl(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_fqn,
       const std::vector<std::string>& services)
      : dds(participant, "parameter client of " + node_fqn) {
    for (const std::string& service : services.empty() ? parameterServiceNames() : services) {
      if (service == ListParametersService::kName)
        list.emplace(dds, node_fqn);
      else if (service == GetParametersService::kName)
        get.emplace(dds, node_fqn);
      else if (service == SetParametersService::kName)
        set.emplace(dds, node_fqn);
      else if (service == SetParametersAtomicallyService::kName)
        set_atomically.emplace(dds, node_fqn);
      else if (service == DescribeParametersService::kName)
        describe.emplace(dds, node_fqn);
      else if (service == GetParameterTypesService::kName)
        get_types.emplace(dds, node_fqn);
      else
        throw std::invalid_argument("no parameter service named '" + service + "'");
    }
  }

  ~Impl() { dds.deleteAll(); }

  template <typename Client>
  static bool matched(const std::optional<Client>& client) {
    return client && client->matched();
  }

  bool matched(const std::string& service) const {
    if (service == ListParametersService::kName) return matched(list);
    if (service == GetParametersService::kName) return matched(get);
    if (service == SetParametersService::kName) return matched(set);
    if (service == SetParametersAtomicallyService::kName) return matched(set_atomically);
    if (service == DescribeParametersService::kName) return matched(describe);
    if (service == GetParameterTypesService::kName) return matched(get_types);
    throw std::invalid_argument("no parameter service named '" + service + "'");
  }

  /// The client of a service this ParameterClient was made for (std::logic_error otherwise).
  template <typename Client>
  static Client& made(std::optional<Client>& client, const char* service) {
    if (!client) throw std::logic_error(std::string("this parameter client was not made for ") + service);
    return *client;
  }

  ros_dds::DdsEntities dds;
  std::optional<ros_dds::ServiceClient<ListParametersService>> list;
  std::optional<ros_dds::ServiceClient<GetParametersService>> get;
  std::optional<ros_dds::ServiceClient<SetParametersService>> set;
  std::optional<ros_dds::ServiceClient<SetParametersAtomicallyService>> set_atomically;
  std::optional<ros_dds::ServiceClient<DescribeParametersService>> describe;
  std::optional<ros_dds::ServiceClient<GetParameterTypesService>> get_types;
  ros_dds::RequesterCounters counters;
};

ParameterClient::ParameterClient(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& node_fqn,
                                 const std::vector<std::string>& services)
    : impl_(std::make_unique<Impl>(participant, node_fqn, services)) {}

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
  auto response = Impl::made(impl_->list, ListParametersService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->result();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterValue_>> ParameterClient::getParameters(
    const std::vector<std::string>& names, Duration timeout) {
  GetParametersService::Request request;
  request.names(names);
  auto response = Impl::made(impl_->get, GetParametersService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->values();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::SetParametersResult_>> ParameterClient::setParameters(
    const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout) {
  SetParametersService::Request request;
  request.parameters(parameters);
  auto response = Impl::made(impl_->set, SetParametersService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->results();
}

std::optional<rcl_interfaces::msg::dds_::SetParametersResult_> ParameterClient::setParametersAtomically(
    const std::vector<rcl_interfaces::msg::dds_::Parameter_>& parameters, Duration timeout) {
  SetParametersAtomicallyService::Request request;
  request.parameters(parameters);
  auto response =
      Impl::made(impl_->set_atomically, SetParametersAtomicallyService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->result();
}

std::optional<std::vector<rcl_interfaces::msg::dds_::ParameterDescriptor_>> ParameterClient::describeParameters(
    const std::vector<std::string>& names, Duration timeout) {
  DescribeParametersService::Request request;
  request.names(names);
  auto response = Impl::made(impl_->describe, DescribeParametersService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->descriptors();
}

std::optional<std::vector<std::uint8_t>> ParameterClient::getParameterTypes(const std::vector<std::string>& names,
                                                                            Duration timeout) {
  GetParameterTypesService::Request request;
  request.names(names);
  auto response = Impl::made(impl_->get_types, GetParameterTypesService::kName).call(request, timeout, impl_->counters);
  if (!response) return std::nullopt;
  return response->types();
}

ParameterClientCounters ParameterClient::counters() const {
  return {impl_->counters.replies, impl_->counters.foreign_replies};
}

}  // namespace cdik::parameters
