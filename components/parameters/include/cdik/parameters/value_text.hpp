#pragma once
// Parameter values as a user types them on a command line (YAML-like: 0.015, 3, true, text, [a, b]).

#include <optional>
#include <string>

#include "cdik/parameters/parameter_value.hpp"

namespace cdik::parameters {

/// `text` as a value of `type`, or nullopt when it is not one. A DOUBLE accepts integer notation ("1"),
/// "nan" and "inf": the user means the declared type, and the server judges the value.
std::optional<ParameterValue> parseValueAs(const std::string& text, ParameterType type);

/// The type YAML would give `text`: true/false -> bool, 3 -> integer, 0.5 / 1e-3 / nan -> double,
/// [..] -> an array of the first element's type (when every element has it), anything else -> string.
ParameterValue parseValueGuessingType(const std::string& text);

}  // namespace cdik::parameters
