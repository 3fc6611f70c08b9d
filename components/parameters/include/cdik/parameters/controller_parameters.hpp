#pragma once
// cdik's controller tunables (cdik::core::controllerParameterSpecs(), the one declaration) as parameter
// declarations, and the all-or-nothing apply step for a ControllerConfig. Built as the separate library
// cdik_controller_parameters so that cdik_parameters itself stays independent of the controller.

#include <map>
#include <string>
#include <vector>

#include "cdik/core/controller_config.hpp"
#include "cdik/parameters/parameter_declaration.hpp"
#include "cdik/parameters/parameter_store.hpp"

namespace cdik::parameters {

/// One declaration per ParameterSpec, in its order: integer specs as INTEGER, the others as DOUBLE; the
/// defaults are a default-constructed ControllerConfig's.
std::vector<ParameterDeclaration> controllerParameterDeclarations();

/// The values of `config` under the declared names and types (initial values for the server).
std::map<std::string, ParameterValue> controllerParameterValues(const core::ControllerConfig& config);

/// Writes `batch` into a copy of `config`, validates the whole copy (ControllerConfig::validate(), which
/// also catches combinations) and only then replaces `config`. A name that is not a controller tunable is
/// refused. The caller then hands `config` to the loop (e.g. the node's wait-free requestConfig()).
SetOutcome applyToControllerConfig(core::ControllerConfig& config, const std::vector<NamedValue>& batch);

}  // namespace cdik::parameters
