#pragma once
// The declared parameters and their current values, with ROS 2's validation and set semantics. No DDS here:
// ParameterServer puts this on the wire; this class decides what is accepted.
//
// Typing follows ROS 2 (rclcpp/rclpy without dynamic typing): a value must have exactly the declared type.
// An INTEGER sent for a DOUBLE parameter is rejected (the reason says to write 1.0, not 1). cdik-param
// converts what the user types to the declared type first, so `cdik-param set horizon 1` still works.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cdik/parameters/parameter_declaration.hpp"
#include "cdik/parameters/parameter_value.hpp"

namespace cdik::parameters {

/// What the owner's apply callback answers for a batch.
struct SetOutcome {
  bool successful = true;
  std::string reason;  ///< why the batch was refused; empty when accepted

  static SetOutcome accepted() { return {true, {}}; }
  static SetOutcome rejected(std::string why) { return {false, std::move(why)}; }
};

/// Validates a batch that already passed the table's checks (type, range, read-only, NaN, name) and, when it
/// accepts, applies all of it; when it refuses, it applies none of it. Called with one parameter for each
/// element of set_parameters and with the whole request for set_parameters_atomically.
using ApplyBatch = std::function<SetOutcome(const std::vector<NamedValue>& batch)>;

struct Rejection {
  std::string name;
  std::string reason;
};

struct BatchResult {
  bool successful = true;
  std::string reason;                 ///< every rejection reason, joined with "; "
  std::vector<Rejection> rejections;  ///< one per refused parameter (all of them when the callback refused)
};

/// The result for a batch that passed the table but that the apply callback refused: every name, its reason.
BatchResult refusedByOwner(const std::vector<NamedValue>& batch, const SetOutcome& outcome);

/// rcl_interfaces/srv/ListParameters's answer.
struct ListResult {
  std::vector<std::string> names;
  std::vector<std::string> prefixes;
};

class ParameterStore {
 public:
  /// `initial_values` override defaults (e.g. the values a scene file loaded); read-only ones may be given.
  /// Throws std::invalid_argument for a bad table or an unknown or invalid initial value.
  ParameterStore(std::vector<ParameterDeclaration> declarations,
                 const std::map<std::string, ParameterValue>& initial_values = {});

  const std::vector<ParameterDeclaration>& declarations() const { return declarations_; }
  const ParameterDeclaration* find(const std::string& name) const;
  const ParameterValue* value(const std::string& name) const;
  /// Every parameter and its current value, in declaration order.
  std::vector<NamedValue> values() const;

  /// Empty when `update` may be set; otherwise why not (unknown name, read-only, wrong type, NaN, range).
  std::string check(const NamedValue& update) const;

  /// All or nothing: checks every element, then asks `apply`; the stored values change only when both accept.
  /// The same as checkBatch(), apply, commit() in turn.
  BatchResult set(const std::vector<NamedValue>& batch, const ApplyBatch& apply);

  /// The table's verdict on a whole batch (every element checked; a name given twice is refused).
  BatchResult checkBatch(const std::vector<NamedValue>& batch) const;
  /// Stores an accepted batch. ParameterServer calls this under its lock, and the apply callback outside it.
  void commit(const std::vector<NamedValue>& batch);

  /// ROS's list_parameters rule: names under `prefixes` (all when empty) at most `depth` levels deep (0: any).
  ListResult list(const std::vector<std::string>& prefixes, std::uint64_t depth) const;

 private:
  std::string checkValue(const ParameterDeclaration& declaration, const ParameterValue& value) const;

  std::vector<ParameterDeclaration> declarations_;
  std::vector<ParameterValue> values_;  // parallel to declarations_
  std::map<std::string, std::size_t> index_;
};

}  // namespace cdik::parameters
