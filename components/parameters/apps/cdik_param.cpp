// cdik-param: read and change a cdik node's parameters through the six ROS 2 parameter services, over plain
// Fast DDS, for users without a ROS 2 installation (`ros2 param` does the same from a ROS 2 machine).
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cdik/parameters/parameter_client.hpp"
#include "cdik/parameters/ros_names.hpp"
#include "cdik/ros_dds/security.hpp"
#include "param_commands.hpp"

namespace {

namespace fastdds = eprosima::fastdds::dds;
using namespace cdik::parameters;

int defaultDomain() {
  const char* ros_domain = std::getenv("ROS_DOMAIN_ID");
  return ros_domain && *ros_domain ? std::atoi(ros_domain) : 0;
}

// The services each subcommand calls: waiting for only those is faster than waiting for all six.
std::vector<std::string> servicesFor(const std::string& command) {
  if (command == "list") return {"list_parameters"};
  if (command == "get") return {"get_parameters"};
  if (command == "set") return {"get_parameter_types", "set_parameters"};
  if (command == "set-atomic") return {"get_parameter_types", "set_parameters_atomically"};
  if (command == "describe") return {"list_parameters", "describe_parameters"};
  return {"list_parameters", "get_parameters", "describe_parameters"};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-param: list, get, set and describe a cdik node's parameters (ROS 2 parameter services)"};
  int domain = defaultDomain();
  std::string node_name = "cdik";
  std::string node_namespace = "/";
  double timeout_s = 5.0;
  app.add_option("--domain", domain, "DDS domain id (default: $ROS_DOMAIN_ID or 0)")->check(CLI::Range(0, 232));
  app.add_option("--node", node_name, "node name")->capture_default_str();
  app.add_option("--namespace", node_namespace, "node namespace")->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the services and for each reply")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  // DDS Security as the node's tools take it (ROS_SECURITY_* apply over the options).
  cdik::ros_dds::SecurityConfig security;
  std::string strategy = "Enforce";
  app.add_option("--keystore", security.keystore, "SROS2 keystore: DDS Security on (ROS_SECURITY_KEYSTORE)");
  app.add_option("--enclave", security.enclave, "the enclave in the keystore, e.g. /supervisor")->capture_default_str();
  app.add_option("--security-strategy", strategy, "Enforce (a missing file stops the tool) or Permissive")
      ->check(CLI::IsMember({"Enforce", "Permissive"}));
  app.require_subcommand(1);

  std::vector<std::string> names;
  std::vector<std::string> assignments;
  app.add_subcommand("list", "print every parameter name");
  app.add_subcommand("get", "print the values of NAME...")->add_option("names", names, "parameter names")->required();
  app.add_subcommand("set", "set NAME VALUE pairs, each on its own (as ros2 param set)")
      ->add_option("assignments", assignments, "NAME VALUE [NAME VALUE ...]")
      ->required();
  app.add_subcommand("set-atomic", "set NAME VALUE pairs all together or not at all")
      ->add_option("assignments", assignments, "NAME VALUE [NAME VALUE ...]")
      ->required();
  app.add_subcommand("describe", "print type, range, unit and description of NAME... (all when none)")
      ->add_option("names", names, "parameter names");
  app.add_subcommand("dump", "print every value as YAML a scene file's parameters: section loads");
  CLI11_PARSE(app, argc, argv);
  const std::string command = app.get_subcommands().front()->get_name();

  std::string fqn;
  try {
    fqn = fullyQualifiedNodeName(node_namespace, node_name);
  } catch (const std::invalid_argument& error) {
    std::cerr << "cdik-param: " << error.what() << "\n";
    return cli::kUsage;
  }
  fastdds::DomainParticipantQos participant_qos = fastdds::PARTICIPANT_QOS_DEFAULT;
  participant_qos.name("cdik-param");
  security.enabled = !security.keystore.empty();
  security.enforce = strategy == "Enforce";
  security = cdik::ros_dds::applyRosSecurityEnvironment(security, [](const char* name) { return std::getenv(name); });
  try {
    const std::string unsecured = cdik::ros_dds::applySecurity(security, participant_qos);
    if (!unsecured.empty()) std::cerr << "cdik-param: DDS security off: " << unsecured << "\n";
  } catch (const cdik::ros_dds::SecurityError& error) {
    std::cerr << "cdik-param: security: " << error.what() << "\n";
    return cli::kUsage;
  }
  fastdds::DomainParticipant* participant =
      fastdds::DomainParticipantFactory::get_instance()->create_participant(domain, participant_qos);
  if (!participant) {
    std::cerr << "cdik-param: cannot create a DDS participant on domain " << domain << "\n";
    return cli::kNoServer;
  }
  int code = cli::kOk;
  std::unique_ptr<ParameterClient> made;
  try {
    made = std::make_unique<ParameterClient>(participant, fqn, servicesFor(command));
  } catch (const std::runtime_error& error) {
    // With DDS Security, what the enclave's permissions do not allow it to publish or read.
    std::cerr << "cdik-param: " << error.what()
              << (security.enabled ? " (the enclave " + security.enclave + "'s permissions refuse it)" : std::string())
              << "\n";
    code = cli::kRefused;
  }
  if (made) {
    ParameterClient& client = *made;
    const auto timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000.0));
    if (!client.waitForServices(timeout, servicesFor(command))) {
      std::cerr << "cdik-param: no parameter server " << fqn << " answered on DDS domain " << domain << " within "
                << timeout_s << " s (is the node running, on the same --domain / ROS_DOMAIN_ID?)\n";
      code = cli::kNoServer;
    } else {
      const cli::CommandContext context{client, fqn, timeout, std::cout, std::cerr};
      if (command == "list") code = cli::listCommand(context);
      if (command == "get") code = cli::getCommand(context, names);
      if (command == "set") code = cli::setCommand(context, assignments, false);
      if (command == "set-atomic") code = cli::setCommand(context, assignments, true);
      if (command == "describe") code = cli::describeCommand(context, names);
      if (command == "dump") code = cli::dumpCommand(context);
    }
  }
  made.reset();  // its endpoints before the participant
  participant->delete_contained_entities();
  fastdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return code;
}
