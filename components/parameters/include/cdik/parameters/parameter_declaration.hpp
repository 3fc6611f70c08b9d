#pragma once
// One declared parameter: the single description of its name, type, unit, range, default and meaning that
// the services (describe), the validation and the documentation table are all generated from.

#include <optional>
#include <string>
#include <vector>

#include "cdik/parameters/parameter_value.hpp"

namespace cdik::parameters {

/// The allowed interval of a numeric parameter (integer or double, and the elements of their arrays).
struct NumericRange {
  double min_value = 0.0;
  double max_value = 0.0;
  bool min_exclusive = false;  ///< (min, ...] instead of [min, ...]
  bool max_exclusive = false;  ///< [..., max) instead of [..., max]

  bool contains(double value) const;
};

struct ParameterDeclaration {
  std::string name;
  ParameterType type = ParameterType::kNotSet;
  ParameterValue default_value;  ///< the documented default; must have `type`
  std::string unit;              ///< SI unit, empty for dimensionless values
  std::optional<NumericRange> range;
  std::string description;
  bool read_only = false;  ///< fixed at start-up: every set is rejected
};

/// A read-only value reported by the services (loop rate, robots, topics): its type is the value's.
ParameterDeclaration readOnlyParameter(std::string name, ParameterValue value, std::string description,
                                       std::string unit = "");

/// "[0, 0.5]", "(0, 2]": the interval in mathematical notation.
std::string formatRange(const NumericRange& range);

/// "unit: m; range: (0, 2]", or empty: what ROS's ParameterDescriptor.additional_constraints carries, since the
/// descriptor has no unit field and its ranges cannot say "exclusive".
std::string additionalConstraints(const ParameterDeclaration& declaration);

/// Throws std::invalid_argument when the table is unusable: an empty or duplicate name, a NOT_SET type, a
/// default of another type or outside the range, a range on a non-numeric type.
void validateDeclarations(const std::vector<ParameterDeclaration>& declarations);

}  // namespace cdik::parameters
