#pragma once
// The last check of step() (issue 12, point 3): the command it returns is finite, within the joint position,
// velocity and acceleration limits (with the scalings), and closes no collected contact faster than eq. (2)
// allows. The safety projection (motion_core.cpp) builds its command within those limits; what it cannot make
// comply (a contact the acceleration limits cannot keep, a joint at a position limit faster than it can stop)
// is caught here. A command that fails is not sent: the robot decelerates from the last command that passed,
// at the acceleration limits, never jumping and never to an invented position. Joint positions in rad (m for
// prismatic joints), velocities in rad/s, accelerations in rad/s^2.

#include <cstdint>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/limits.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::core {

enum class CommandProblem : std::uint8_t {
  kNone = 0,
  kNotFinite,       ///< a position, velocity or acceleration of the command is NaN or infinite
  kOutsideLimits,   ///< a position, velocity or acceleration (velocity change) outside its limit, with the scalings
  kClosesAContact,  ///< J_N qd_command < -beta C / T on a collected contact (eq. 2 on the command)
};

const char* toString(CommandProblem problem);

/// What is wrong with the command from the state (q, qd) over one cycle dt (s), kNone when nothing: finite,
/// positions within [position_min, position_max], |qd_command| within velocity_max * velocity_scaling, and
/// |qdd_command| within acceleration_max * acceleration_scaling, qdd_command being the velocity change it asks,
/// (qd_command - qd) / dt. Tolerances: 1e-9 rad on positions, 1e-9 relative on velocities and accelerations
/// (the limiting itself rounds).
/// `check_acceleration` false: the acceleration limits are not checked (step() knowingly exceeded them to keep
/// the clearance, StepStatus::kAccelerationExceeded).
CommandProblem commandProblem(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q,
                              const SceneVector& qd, const SceneVector& q_command, const SceneVector& qd_command,
                              const SceneVector& qdd_command, bool check_acceleration = true) noexcept;

/// Eq. (2)'s Baumgarte bound on the commanded velocity, row by row: J_N.row(k) qd_command >= -beta (C_k) / T -
/// tolerance, C_k = row_violation[k] (d - rho_0), tolerance = pgs_tolerance in m/s (what the safety
/// projection's LCP, in velocity units, solves to).
/// kClosesAContact when a row fails.
CommandProblem contactBoundProblem(const ControllerConfig& config, const ContactJacobian& J_N,
                                   const ContactVector& row_violation, int rows,
                                   const SceneVector& qd_command) noexcept;

/// The command one cycle (dt, s) on from the last good one (q_last, qd_last): every joint's speed reduced toward
/// rest by at most acceleration_max * acceleration_scaling * dt, q_command = q_last + dt qd_command within the
/// position limits (velocity 0 where a limit is reached), qdd_command the acceleration that takes.
void decelerationCommand(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q_last,
                         const SceneVector& qd_last, SceneVector& q_command, SceneVector& qd_command,
                         SceneVector& qdd_command) noexcept;

}  // namespace cdik::core
