#include "cdik/parameters/parameter_store.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "numeric_view.hpp"

namespace cdik::parameters {
namespace {

std::size_t countDots(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '.'));
}

std::string join(const std::vector<Rejection>& rejections) {
  std::string text;
  for (const Rejection& rejection : rejections) {
    if (!text.empty()) text += "; ";
    text += rejection.reason;
  }
  return text;
}

}  // namespace

BatchResult refusedByOwner(const std::vector<NamedValue>& batch, const SetOutcome& outcome) {
  BatchResult result;
  result.successful = false;
  result.reason = outcome.reason.empty() ? std::string("refused by the node") : outcome.reason;
  for (const NamedValue& update : batch) result.rejections.push_back({update.name, result.reason});
  return result;
}

ParameterStore::ParameterStore(std::vector<ParameterDeclaration> declarations,
                               const std::map<std::string, ParameterValue>& initial_values)
    : declarations_(std::move(declarations)) {
  validateDeclarations(declarations_);
  for (std::size_t i = 0; i < declarations_.size(); ++i) {
    index_[declarations_[i].name] = i;
    values_.push_back(declarations_[i].default_value);
  }
  for (const auto& [name, value] : initial_values) {
    const ParameterDeclaration* declaration = find(name);
    if (!declaration) throw std::invalid_argument("initial value for undeclared parameter '" + name + "'");
    // Read-only parameters get their value here, at start-up; only the run-time checks apply.
    const std::string problem = checkValue(*declaration, value);
    if (!problem.empty()) throw std::invalid_argument("initial value: " + problem);
    values_[index_.at(name)] = value;
  }
}

const ParameterDeclaration* ParameterStore::find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &declarations_[it->second];
}

const ParameterValue* ParameterStore::value(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &values_[it->second];
}

std::vector<NamedValue> ParameterStore::values() const {
  std::vector<NamedValue> all;
  all.reserve(declarations_.size());
  for (std::size_t i = 0; i < declarations_.size(); ++i) all.push_back({declarations_[i].name, values_[i]});
  return all;
}

std::string ParameterStore::checkValue(const ParameterDeclaration& declaration, const ParameterValue& value) const {
  const std::string subject = "parameter '" + declaration.name + "'";
  const ParameterType type = typeOf(value);
  if (type == ParameterType::kNotSet) {
    // In ROS a NOT_SET value asks to undeclare the parameter; a statically declared one cannot be.
    return subject + " cannot be undeclared (the value's type is 'not set')";
  }
  if (type != declaration.type) {
    std::string reason = subject + " has type " + typeName(declaration.type) + ", got a value of type " +
                         typeName(type) + " (" + formatValue(value) + ")";
    if (declaration.type == ParameterType::kDouble && type == ParameterType::kInteger) {
      reason += "; ROS 2 parameters are strictly typed: send " +
                formatDouble(static_cast<double>(std::get<std::int64_t>(value))) + ", not " + formatValue(value);
    }
    return reason;
  }
  for (const double element : numericElements(value)) {
    if (std::isnan(element)) return subject + " = " + formatValue(value) + " is not a number (NaN)";
    if (declaration.range && !declaration.range->contains(element)) {
      return subject + " = " + formatValue(value) + (declaration.unit.empty() ? "" : " " + declaration.unit) +
             " is out of the allowed range " + formatRange(*declaration.range);
    }
    if (std::isinf(element)) return subject + " = " + formatValue(value) + " is not finite";
  }
  return {};
}

std::string ParameterStore::check(const NamedValue& update) const {
  const ParameterDeclaration* declaration = find(update.name);
  if (!declaration) return "parameter '" + update.name + "' is not declared";
  if (declaration->read_only) return "parameter '" + update.name + "' is read-only";
  return checkValue(*declaration, update.value);
}

BatchResult ParameterStore::checkBatch(const std::vector<NamedValue>& batch) const {
  BatchResult result;
  std::set<std::string> seen;
  for (const NamedValue& update : batch) {
    std::string problem = check(update);
    if (problem.empty() && !seen.insert(update.name).second) {
      // Which of two values would win is not obvious to a caller; say so instead of guessing.
      problem = "parameter '" + update.name + "' appears more than once in one request";
    }
    if (!problem.empty()) result.rejections.push_back({update.name, std::move(problem)});
  }
  result.successful = result.rejections.empty();
  result.reason = join(result.rejections);
  return result;
}

void ParameterStore::commit(const std::vector<NamedValue>& batch) {
  for (const NamedValue& update : batch) values_[index_.at(update.name)] = update.value;
}

BatchResult ParameterStore::set(const std::vector<NamedValue>& batch, const ApplyBatch& apply) {
  BatchResult result = checkBatch(batch);
  if (!result.successful) return result;
  if (apply) {
    const SetOutcome outcome = apply(batch);
    if (!outcome.successful) return refusedByOwner(batch, outcome);
  }
  commit(batch);
  return result;
}

ListResult ParameterStore::list(const std::vector<std::string>& prefixes, std::uint64_t depth) const {
  // rclcpp's rule: depth counts the '.'-separated levels below the prefix; 0 is DEPTH_RECURSIVE.
  const bool recursive = depth == 0;
  ListResult result;
  for (const ParameterDeclaration& declaration : declarations_) {
    const std::string& name = declaration.name;
    bool listed = prefixes.empty() && (recursive || countDots(name) < depth);
    for (const std::string& prefix : prefixes) {
      if (listed) break;
      if (name == prefix) {
        listed = true;
      } else if (name.rfind(prefix + ".", 0) == 0) {
        // As rclcpp does, the remainder keeps its leading '.'.
        listed = recursive || countDots(name.substr(prefix.size())) < depth;
      }
    }
    if (!listed) continue;
    result.names.push_back(name);
    const std::size_t last_dot = name.find_last_of('.');
    if (last_dot != std::string::npos) {
      const std::string prefix = name.substr(0, last_dot);
      if (std::find(result.prefixes.begin(), result.prefixes.end(), prefix) == result.prefixes.end()) {
        result.prefixes.push_back(prefix);
      }
    }
  }
  return result;
}

}  // namespace cdik::parameters
