#include "cdik/parameters/parameter_declaration.hpp"

#include <set>
#include <stdexcept>

#include "numeric_view.hpp"

namespace cdik::parameters {

bool NumericRange::contains(double value) const {
  const bool above_min = min_exclusive ? value > min_value : value >= min_value;
  const bool below_max = max_exclusive ? value < max_value : value <= max_value;
  return above_min && below_max;
}

ParameterDeclaration readOnlyParameter(std::string name, ParameterValue value, std::string description,
                                       std::string unit) {
  ParameterDeclaration declaration;
  declaration.name = std::move(name);
  declaration.type = typeOf(value);
  declaration.default_value = std::move(value);
  declaration.unit = std::move(unit);
  declaration.description = std::move(description);
  declaration.read_only = true;
  return declaration;
}

std::string formatRange(const NumericRange& range) {
  // formatDouble would print "0.0"; a documentation range reads better as "[0, 0.5]".
  auto number = [](double value) {
    std::string text = formatDouble(value);
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
    return text;
  };
  return std::string(range.min_exclusive ? "(" : "[") + number(range.min_value) + ", " + number(range.max_value) +
         (range.max_exclusive ? ")" : "]");
}

std::string additionalConstraints(const ParameterDeclaration& declaration) {
  std::string text;
  if (!declaration.unit.empty()) text = "unit: " + declaration.unit;
  if (declaration.range) {
    if (!text.empty()) text += "; ";
    text += "range: " + formatRange(*declaration.range);
  }
  return text;
}

void validateDeclarations(const std::vector<ParameterDeclaration>& declarations) {
  std::set<std::string> names;
  for (const ParameterDeclaration& declaration : declarations) {
    const std::string what = "parameter declaration '" + declaration.name + "'";
    if (declaration.name.empty()) throw std::invalid_argument("a parameter declaration has an empty name");
    if (!names.insert(declaration.name).second) throw std::invalid_argument(what + " is declared twice");
    if (declaration.type == ParameterType::kNotSet) throw std::invalid_argument(what + " has no type");
    if (typeOf(declaration.default_value) != declaration.type) {
      throw std::invalid_argument(what + ": the default is a " + typeName(typeOf(declaration.default_value)) +
                                  ", the declared type " + typeName(declaration.type));
    }
    if (!declaration.range) continue;
    if (!isNumericType(declaration.type)) {
      throw std::invalid_argument(what + ": a range needs a numeric type, not " + typeName(declaration.type));
    }
    for (const double element : numericElements(declaration.default_value)) {
      if (!declaration.range->contains(element)) {
        throw std::invalid_argument(what + ": the default " + formatValue(declaration.default_value) + " is outside " +
                                    formatRange(*declaration.range));
      }
    }
  }
}

}  // namespace cdik::parameters
