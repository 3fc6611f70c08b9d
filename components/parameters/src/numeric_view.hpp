#pragma once
// The numbers inside a parameter value, so that one range check covers integers, doubles and their arrays.

#include <vector>

#include "cdik/parameters/parameter_value.hpp"

namespace cdik::parameters {

/// Integer, double, integer array, double array.
bool isNumericType(ParameterType type);

/// Every number in `value` as a double (integers widened); empty for non-numeric values.
std::vector<double> numericElements(const ParameterValue& value);

}  // namespace cdik::parameters
