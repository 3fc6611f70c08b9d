#include "cdik/parameters/controller_parameters.hpp"

#include <stdexcept>

namespace cdik::parameters {

using core::ControllerConfig;
using core::ParameterSpec;

namespace {

ParameterValue valueOf(const ControllerConfig& config, const ParameterSpec& spec) {
  if (spec.is_integer) return static_cast<std::int64_t>(config.*spec.int_field);
  return config.*spec.double_field;
}

}  // namespace

std::vector<ParameterDeclaration> controllerParameterDeclarations() {
  const ControllerConfig defaults;
  std::vector<ParameterDeclaration> declarations;
  for (const ParameterSpec& spec : core::controllerParameterSpecs()) {
    ParameterDeclaration declaration;
    declaration.name = spec.name;
    declaration.type = spec.is_integer ? ParameterType::kInteger : ParameterType::kDouble;
    declaration.default_value = valueOf(defaults, spec);
    declaration.unit = spec.unit;
    declaration.range = NumericRange{spec.min_value, spec.max_value, spec.min_exclusive, false};
    declaration.description = spec.description;
    declaration.read_only = spec.read_only;
    declarations.push_back(std::move(declaration));
  }
  return declarations;
}

std::map<std::string, ParameterValue> controllerParameterValues(const ControllerConfig& config) {
  std::map<std::string, ParameterValue> values;
  for (const ParameterSpec& spec : core::controllerParameterSpecs()) values[spec.name] = valueOf(config, spec);
  return values;
}

SetOutcome applyToControllerConfig(ControllerConfig& config, const std::vector<NamedValue>& batch) {
  ControllerConfig candidate = config;
  for (const NamedValue& update : batch) {
    const ParameterSpec* spec = core::findParameterSpec(update.name);
    if (!spec) return SetOutcome::rejected("parameter '" + update.name + "' is not a controller tunable");
    double value = 0.0;
    if (const auto* integer = std::get_if<std::int64_t>(&update.value)) {
      value = static_cast<double>(*integer);
    } else if (const auto* real = std::get_if<double>(&update.value)) {
      value = *real;
    } else {
      return SetOutcome::rejected("parameter '" + update.name + "' needs a number, got a " +
                                  typeName(typeOf(update.value)));
    }
    const std::string problem = core::checkParameterValue(*spec, value);
    if (!problem.empty()) return SetOutcome::rejected(problem);
    core::setParameterValue(candidate, *spec, value);
  }
  try {
    candidate.validate();
  } catch (const std::invalid_argument& error) {
    return SetOutcome::rejected(error.what());
  }
  config = candidate;
  return SetOutcome::accepted();
}

}  // namespace cdik::parameters
