#include "param_commands.hpp"

#include <map>
#include <optional>
#include <ostream>

#include "cdik/core/controller_config.hpp"
#include "cdik/parameters/value_text.hpp"
#include "cdik/parameters/wire_conversion.hpp"

namespace cdik::parameters::cli {
namespace {

using rcl_interfaces::msg::dds_::ParameterDescriptor_;

int noAnswer(const CommandContext& context, const std::string& service) {
  context.err << "cdik-param: " << context.node_fqn << " did not answer " << service << " within "
              << context.timeout.count() << " ms\n";
  return kNoServer;
}

std::string shown(const rcl_interfaces::msg::dds_::ParameterValue_& wire) {
  const std::optional<ParameterValue> value = fromWire(wire);
  return value ? formatValue(*value) : "<type code " + std::to_string(static_cast<unsigned>(wire.type())) + ">";
}

std::optional<std::vector<std::string>> allNames(const CommandContext& context) {
  const auto listed = context.client.listParameters({}, 0, context.timeout);
  if (!listed) return std::nullopt;
  return listed->names();
}

}  // namespace

int listCommand(const CommandContext& context) {
  const auto names = allNames(context);
  if (!names) return noAnswer(context, "list_parameters");
  for (const std::string& name : *names) context.out << name << "\n";
  return kOk;
}

int getCommand(const CommandContext& context, const std::vector<std::string>& names) {
  const auto values = context.client.getParameters(names, context.timeout);
  if (!values || values->size() != names.size()) return noAnswer(context, "get_parameters");
  int code = kOk;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if ((*values)[i].type() == static_cast<uint8_t>(ParameterType::kNotSet)) {
      context.out << names[i] << ": null  # not declared by " << context.node_fqn << "\n";
      code = kRejected;
    } else {
      context.out << names[i] << ": " << shown((*values)[i]) << "\n";
    }
  }
  return code;
}

int setCommand(const CommandContext& context, const std::vector<std::string>& arguments, bool atomically) {
  if (arguments.empty() || arguments.size() % 2 != 0) {
    context.err << "cdik-param: set takes NAME VALUE pairs\n";
    return kUsage;
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < arguments.size(); i += 2) names.push_back(arguments[i]);
  // ROS parameters are strictly typed; read what the user typed as the declared type so "1" sets a double.
  const auto types = context.client.getParameterTypes(names, context.timeout);
  if (!types || types->size() != names.size()) return noAnswer(context, "get_parameter_types");
  std::vector<rcl_interfaces::msg::dds_::Parameter_> parameters;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& text = arguments[2 * i + 1];
    const std::optional<ParameterType> declared = parameterTypeFromCode((*types)[i]);
    std::optional<ParameterValue> value = declared ? parseValueAs(text, *declared) : std::nullopt;
    // Not declared, or not of the declared type: send what it looks like and let the server say why not.
    if (!value) value = parseValueGuessingType(text);
    parameters.push_back(toWire(NamedValue{names[i], *value}));
  }
  if (atomically) {
    const auto result = context.client.setParametersAtomically(parameters, context.timeout);
    if (!result) return noAnswer(context, "set_parameters_atomically");
    if (!result->successful()) {
      context.out << "rejected (nothing changed): " << result->reason() << "\n";
      return kRejected;
    }
    for (const auto& parameter : parameters) {
      context.out << "set " << parameter.name() << " = " << shown(parameter.value()) << "\n";
    }
    return kOk;
  }
  const auto results = context.client.setParameters(parameters, context.timeout);
  if (!results || results->size() != parameters.size()) return noAnswer(context, "set_parameters");
  int code = kOk;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if ((*results)[i].successful()) {
      context.out << "set " << parameters[i].name() << " = " << shown(parameters[i].value()) << "\n";
    } else {
      context.out << "rejected " << parameters[i].name() << ": " << (*results)[i].reason() << "\n";
      code = kRejected;
    }
  }
  return code;
}

int describeCommand(const CommandContext& context, const std::vector<std::string>& requested) {
  std::vector<std::string> names = requested;
  if (names.empty()) {
    const auto listed = allNames(context);
    if (!listed) return noAnswer(context, "list_parameters");
    names = *listed;
  }
  const auto descriptors = context.client.describeParameters(names, context.timeout);
  if (!descriptors || descriptors->size() != names.size()) return noAnswer(context, "describe_parameters");
  int code = kOk;
  for (const ParameterDescriptor_& descriptor : *descriptors) {
    const std::optional<ParameterType> type = parameterTypeFromCode(descriptor.type());
    context.out << descriptor.name() << ":\n";
    if (!type || *type == ParameterType::kNotSet) {
      context.out << "  type: not set  # not declared by " << context.node_fqn << "\n";
      code = kRejected;
      continue;
    }
    context.out << "  type: " << typeName(*type) << "\n";
    context.out << "  description: \"" << descriptor.description() << "\"\n";
    if (!descriptor.additional_constraints().empty()) {
      context.out << "  constraints: \"" << descriptor.additional_constraints() << "\"\n";
    }
    for (const auto& range : descriptor.floating_point_range()) {
      context.out << "  floating_point_range: [" << formatDouble(range.from_value()) << ", "
                  << formatDouble(range.to_value()) << "]\n";
    }
    for (const auto& range : descriptor.integer_range()) {
      context.out << "  integer_range: [" << range.from_value() << ", " << range.to_value() << "]\n";
    }
    context.out << "  read_only: " << (descriptor.read_only() ? "true" : "false") << "\n";
  }
  return code;
}

int dumpCommand(const CommandContext& context) {
  const auto names = allNames(context);
  if (!names) return noAnswer(context, "list_parameters");
  const auto values = context.client.getParameters(*names, context.timeout);
  if (!values || values->size() != names->size()) return noAnswer(context, "get_parameters");
  const auto descriptors = context.client.describeParameters(*names, context.timeout);
  if (!descriptors || descriptors->size() != names->size()) return noAnswer(context, "describe_parameters");
  std::string others;
  context.out << "# Parameters of " << context.node_fqn << " (cdik-param dump); loads as a scene file's section.\n";
  context.out << "parameters:\n";
  for (std::size_t i = 0; i < names->size(); ++i) {
    const std::string& name = (*names)[i];
    const std::string value = shown((*values)[i]);
    // Only the controller tunables are scene-file parameters; the node's other read-only values
    // (robots, topics) come from elsewhere in the scene, so they are shown but not loaded.
    if (!core::findParameterSpec(name)) {
      others += "#   " + name + ": " + value + "\n";
      continue;
    }
    std::string comment = (*descriptors)[i].additional_constraints();
    if ((*descriptors)[i].read_only()) comment += comment.empty() ? "read-only at run time" : "; read-only at run time";
    context.out << "  " << name << ": " << value << (comment.empty() ? "" : "  # " + comment) << "\n";
  }
  if (!others.empty()) context.out << "# Reported by the node, not scene parameters:\n" << others;
  return kOk;
}

}  // namespace cdik::parameters::cli
