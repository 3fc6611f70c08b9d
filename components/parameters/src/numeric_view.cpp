#include "numeric_view.hpp"

namespace cdik::parameters {

bool isNumericType(ParameterType type) {
  return type == ParameterType::kInteger || type == ParameterType::kDouble || type == ParameterType::kIntegerArray ||
         type == ParameterType::kDoubleArray;
}

std::vector<double> numericElements(const ParameterValue& value) {
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return {static_cast<double>(*integer)};
  if (const auto* real = std::get_if<double>(&value)) return {*real};
  if (const auto* reals = std::get_if<std::vector<double>>(&value)) return *reals;
  if (const auto* integers = std::get_if<std::vector<std::int64_t>>(&value)) {
    return std::vector<double>(integers->begin(), integers->end());
  }
  return {};
}

}  // namespace cdik::parameters
