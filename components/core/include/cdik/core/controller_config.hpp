#pragma once
// The tunables of the control law, with units, ranges and defaults declared once (controller_config.cpp).
// The YAML loader, the runtime parameter interface and the README table are all driven by that one table.

#include <string>
#include <vector>

namespace cdik::core {

/// Tunables of one step() (paper Section II). Every field is validated by validate(); the loop reads them
/// each cycle, so a new value takes effect at the next cycle boundary.
struct ControllerConfig {
  double clearance = 0.010;             ///< rho_0: minimum link-obstacle distance, in m.
  double self_clearance = 0.003;        ///< minimum distance between links of one chain, in m.
  double chain_clearance = 0.010;       ///< minimum distance between links of different chains, in m.
  double detection_margin = 0.010;      ///< contacts are collected within clearance + this margin, in m.
  double loop_rate = 125.0;             ///< control loop rate, in Hz (read-only at run time).
  double horizon = 0.2;                 ///< T: prediction horizon of the CDS and of the optimal controller, in s.
  double position_gain = 40.0;          ///< K (position rows) of eq. (7), in 1/s (README "Gains": a sweep).
  double orientation_gain = 40.0;       ///< K (orientation rows) of eq. (7), in 1/s.
  double max_tool_speed = 0.5;          ///< the CLIK task velocity K phi is saturated to this tool speed, in m/s.
  double max_tool_angular_speed = 2.0;  ///< ... and to this tool angular speed, in rad/s.
  double nullspace_gain = 1.0;          ///< gain of the posture attractor B (q~ - q) of eq. (7), in 1/s.
  double baumgarte_beta = 1.0;          ///< beta of eq. (2): fraction of the clearance violation removed per horizon.
  int pgs_max_iterations = 500;         ///< Projected Gauss-Seidel iteration cap for eq. (5).
  double pgs_tolerance = 1e-3;  ///< PGS stops when the LCP residual max|min(lambda, w)| is below this, in m/s^2.
  double damping = 0.01;        ///< damped least squares lambda of J^dagger, in m (rad for rotation rows).
  double metric_orientation_length =
      2.0;  ///< length that weighs tool rotation against translation in the CDS metric, in m.
  double metric_inertia_weight = 1e-3;  ///< epsilon of the CDS metric J^T J + epsilon M, in m^2/(kg m^2).
  double velocity_scaling = 1.0;        ///< fraction of the URDF velocity limits the command may use.
  double acceleration_scaling = 1.0;    ///< fraction of the acceleration limits the command may use.
  double target_lead = 0.008;           ///< CLIK aims this far ahead along the target velocity, in s.
  double hold_timeout = 0.012;          ///< no operator pose for this long -> hold, in s.
  double obstacle_timeout = 1.0;        ///< an obstacle map older than this is stale, in s (0: never).

  /// Throws std::invalid_argument naming the field, its value and the allowed range, or (combinationProblem())
  /// the fields of an unstable or unsafe combination, their values and the rule.
  void validate() const;

  /// The loop period 1 / loop_rate, in s.
  double loopPeriod() const { return 1.0 / loop_rate; }
};

/// Empty when the fields (each within its own range) make a stable, safe combination; otherwise the rule broken,
/// with the fields and values: horizon >= baumgarte_beta / loop_rate (the Baumgarte law neither overshoots nor
/// diverges), detection_margin >= max_tool_speed / loop_rate (the tool cannot cross the margin in one cycle).
std::string combinationProblem(const ControllerConfig& config);

/// One declared tunable: the single source of names, units, ranges, defaults and documentation.
struct ParameterSpec {
  const char* name;
  const char* unit;
  double min_value;
  double max_value;
  bool min_exclusive;  ///< the range is (min, max] instead of [min, max]
  bool is_integer;
  bool read_only;  ///< fixed at start-up; not changeable at run time
  const char* description;
  double ControllerConfig::*double_field;  ///< set for real-valued parameters
  int ControllerConfig::*int_field;        ///< set for integer parameters
};

/// All declared tunables, in documentation order.
const std::vector<ParameterSpec>& controllerParameterSpecs();

/// The spec of `name`, or nullptr.
const ParameterSpec* findParameterSpec(const std::string& name);

/// Reads the value of `spec` from `config` (integers widened to double).
double parameterValue(const ControllerConfig& config, const ParameterSpec& spec);

/// Empty when `value` is allowed for `spec`; otherwise a message naming the field, value and range.
std::string checkParameterValue(const ParameterSpec& spec, double value);

/// Writes `value` (already checked) into `config`.
void setParameterValue(ControllerConfig& config, const ParameterSpec& spec, double value);

}  // namespace cdik::core
