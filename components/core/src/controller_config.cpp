#include "cdik/core/controller_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cdik/core/distance/gjk_distance.hpp"

namespace cdik::core {
namespace {

ParameterSpec real(const char* name, const char* unit, double min_value, double max_value, bool min_exclusive,
                   const char* description, double ControllerConfig::*field) {
  return ParameterSpec{name, unit, min_value, max_value, min_exclusive, false, false, description, field, nullptr};
}

ParameterSpec integer(const char* name, double min_value, double max_value, const char* description,
                      int ControllerConfig::*field) {
  return ParameterSpec{name, "", min_value, max_value, false, true, false, description, nullptr, field};
}

ParameterSpec readOnly(ParameterSpec spec) {
  spec.read_only = true;
  return spec;
}

std::vector<ParameterSpec> makeSpecs() {
  using C = ControllerConfig;
  return {
      real("clearance", "m", 0.0, 0.5, false, "rho_0: minimum distance kept between robot links and obstacles",
           &C::clearance),
      real("self_clearance", "m", 0.0, 0.1, false, "minimum distance kept between links of one robot",
           &C::self_clearance),
      real("chain_clearance", "m", 0.0, 0.5, false,
           "minimum distance kept between links of different robots (hands, grippers, arms)", &C::chain_clearance),
      real("detection_margin", "m", 0.001, 0.2, false,
           "pairs closer than clearance + margin become contacts of the constrained-dynamics solve",
           &C::detection_margin),
      readOnly(real("loop_rate", "Hz", 1.0, 2000.0, false, "control loop rate (fixed at start-up)", &C::loop_rate)),
      real("horizon", "s", 0.0, 2.0, true, "T: prediction horizon of the constrained dynamics and optimal control",
           &C::horizon),
      real("position_gain", "1/s", 0.0, 1000.0, false, "CLIK gain K on the position error, eq. (7)", &C::position_gain),
      real("orientation_gain", "1/s", 0.0, 1000.0, false, "CLIK gain K on the orientation error, eq. (7)",
           &C::orientation_gain),
      real("max_tool_speed", "m/s", 0.0, 10.0, true,
           "saturation of the CLIK task velocity K phi (keeps the CDS prediction in its linear range)",
           &C::max_tool_speed),
      real("max_tool_angular_speed", "rad/s", 0.0, 50.0, true, "saturation of the CLIK task angular velocity",
           &C::max_tool_angular_speed),
      real("nullspace_gain", "1/s", 0.0, 100.0, false, "gain of the null-space posture attractor, eq. (7)",
           &C::nullspace_gain),
      real("baumgarte_beta", "", 0.0, 2.0, true,
           "Baumgarte beta, eq. (2): fraction of a clearance violation removed over one horizon", &C::baumgarte_beta),
      integer("pgs_max_iterations", 1, 10000, "Projected Gauss-Seidel iteration cap, eq. (5)", &C::pgs_max_iterations),
      real("pgs_tolerance", "m/s^2", 0.0, 1.0, true,
           "PGS stops when the LCP residual max |min(lambda, w)| is below this", &C::pgs_tolerance),
      real("damping", "m", 0.0, 1.0, false, "damped least-squares factor of the Jacobian pseudo-inverse", &C::damping),
      real("metric_orientation_length", "m", 0.0, 10.0, false,
           "length that weighs tool rotation against translation in the constrained-dynamics metric",
           &C::metric_orientation_length),
      real("metric_inertia_weight", "m^2/(kg m^2)", 0.0, 100.0, true,
           "epsilon of the constrained-dynamics metric J^T J + epsilon M", &C::metric_inertia_weight),
      real("velocity_scaling", "", 0.0, 1.0, true, "fraction of the joint velocity limits the command may use",
           &C::velocity_scaling),
      real("acceleration_scaling", "", 0.0, 1.0, true, "fraction of the joint acceleration limits the command may use",
           &C::acceleration_scaling),
      real("target_lead", "s", 0.0, 0.1, false,
           "CLIK aims at the operator's pose moved on this far along its velocity (from the poses' stamps; 0: off)",
           &C::target_lead),
      real("hold_timeout", "s", 0.0, 10.0, true, "no operator pose for this long: hold (decelerate to rest)",
           &C::hold_timeout),
      real("obstacle_timeout", "s", 0.0, 3600.0, false, "an obstacle map older than this is stale (0: never)",
           &C::obstacle_timeout),
  };
}

std::string formatRange(const ParameterSpec& spec) {
  std::ostringstream out;
  out << (spec.min_exclusive ? "(" : "[") << spec.min_value << ", " << spec.max_value << "]";
  return out.str();
}

}  // namespace

const std::vector<ParameterSpec>& controllerParameterSpecs() {
  static const std::vector<ParameterSpec> specs = makeSpecs();
  return specs;
}

const ParameterSpec* findParameterSpec(const std::string& name) {
  for (const ParameterSpec& spec : controllerParameterSpecs()) {
    if (name == spec.name) return &spec;
  }
  return nullptr;
}

double parameterValue(const ControllerConfig& config, const ParameterSpec& spec) {
  return spec.is_integer ? static_cast<double>(config.*spec.int_field) : config.*spec.double_field;
}

std::string checkParameterValue(const ParameterSpec& spec, double value) {
  std::ostringstream message;
  const bool below = spec.min_exclusive ? !(value > spec.min_value) : !(value >= spec.min_value);
  if (!std::isfinite(value) || below || value > spec.max_value) {
    message << "parameter '" << spec.name << "' = " << value << (spec.unit[0] ? " " : "") << spec.unit
            << " is out of the allowed range " << formatRange(spec);
    return message.str();
  }
  if (spec.is_integer && std::floor(value) != value) {
    message << "parameter '" << spec.name << "' = " << value << " must be an integer in " << formatRange(spec);
    return message.str();
  }
  return {};
}

void setParameterValue(ControllerConfig& config, const ParameterSpec& spec, double value) {
  if (spec.is_integer) {
    config.*spec.int_field = static_cast<int>(value);
  } else {
    config.*spec.double_field = value;
  }
}

void ControllerConfig::validate() const {
  for (const ParameterSpec& spec : controllerParameterSpecs()) {
    const std::string problem = checkParameterValue(spec, parameterValue(*this, spec));
    if (!problem.empty()) throw std::invalid_argument(problem);
  }
  const std::string problem = combinationProblem(*this);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

std::string combinationProblem(const ControllerConfig& config) {
  const double dt = config.loopPeriod();
  std::ostringstream message;
  // Per cycle the Baumgarte law of eq. (2), with the horizon T as its time constant, takes a clearance violation C
  // to C (1 - beta dt / T): monotone to 0 for beta dt <= T, overshooting (a contact that flips sign every cycle)
  // for T < beta dt, diverging for T < beta dt / 2.
  const double min_horizon = config.baumgarte_beta * dt;
  if (config.horizon < min_horizon) {
    message << "horizon = " << config.horizon << " s with baumgarte_beta = " << config.baumgarte_beta
            << " at loop_rate = " << config.loop_rate
            << " Hz: the clearance violation per cycle C(k+1) = (1 - beta dt / T) C(k) overshoots for T < beta dt"
            << " and diverges for T < beta dt / 2; allowed: horizon >= baumgarte_beta / loop_rate = " << min_horizon
            << " s";
    return message.str();
  }
  // A pair becomes a contact within clearance + detection_margin; the tool (speed-limited by the CLIK
  // saturation) must not cross that margin between two cycles, or it reaches the clearance unseen; the distance
  // kernel's tolerance (it may report up to kGjkAcceptedGap more than the truth) comes on top. The other links
  // are covered at run time: a pair's detection range grows by its bodies' speed bound times the horizon
  // (motion_core.cpp, scanContacts), more than one cycle's travel since T >= dt.
  const double tool_travel = config.max_tool_speed * dt + distance::kGjkAcceptedGap;
  if (config.detection_margin < tool_travel) {
    message << "detection_margin = " << config.detection_margin << " m with max_tool_speed = " << config.max_tool_speed
            << " m/s at loop_rate = " << config.loop_rate
            << " Hz: the tool travels up to max_tool_speed / loop_rate m in one cycle, across the margin before its"
            << " contact is collected; allowed: detection_margin >= max_tool_speed / loop_rate + 1e-9 m (the distance"
            << " kernel's tolerance) = " << tool_travel << " m";
    return message.str();
  }
  return {};
}

}  // namespace cdik::core
