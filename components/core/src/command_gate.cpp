#include "cdik/core/command_gate.hpp"

#include <algorithm>
#include <cmath>

namespace cdik::core {

namespace {

constexpr double kPositionTolerance = 1e-9;          // rad (m)
constexpr double kVelocityRelativeTolerance = 1e-9;  // of the scaled limit
constexpr double kAccelerationTolerance = 1e-6;      // rad/s^2: (qd_command - qd) / dt rounds at 1e-16 / dt

}  // namespace

const char* toString(CommandProblem problem) {
  switch (problem) {
    case CommandProblem::kNone:
      return "none";
    case CommandProblem::kNotFinite:
      return "not finite";
    case CommandProblem::kOutsideLimits:
      return "outside the joint limits";
    case CommandProblem::kClosesAContact:
      return "closing a contact faster than its Baumgarte bound";
  }
  return "unknown";
}

CommandProblem commandProblem(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q,
                              const SceneVector& qd, const SceneVector& q_command, const SceneVector& qd_command,
                              const SceneVector& qdd_command, bool check_acceleration) noexcept {
  const int n = model.total_dof;
  if (q_command.size() != n || qd_command.size() != n || qdd_command.size() != n) return CommandProblem::kNotFinite;
  if (q.size() != n || qd.size() != n) return CommandProblem::kNotFinite;
  if (!q_command.allFinite() || !qd_command.allFinite() || !qdd_command.allFinite()) return CommandProblem::kNotFinite;
  for (const ChainModel& chain : model.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      const int j = chain.dof_offset + i;
      if (q_command[j] < joint.position_min - kPositionTolerance ||
          q_command[j] > joint.position_max + kPositionTolerance) {
        return CommandProblem::kOutsideLimits;
      }
      const double speed_limit = joint.velocity_max * config.velocity_scaling;
      if (std::abs(qd_command[j]) > speed_limit * (1.0 + kVelocityRelativeTolerance)) {
        return CommandProblem::kOutsideLimits;
      }
      // The acceleration the command asks of the state, and the one it states, both within the limit.
      if (!check_acceleration) continue;
      const double acceleration_limit = joint.acceleration_max * config.acceleration_scaling;
      const double asked = (qd_command[j] - qd[j]) / dt;
      if (std::abs(asked) > acceleration_limit * (1.0 + kVelocityRelativeTolerance) + kAccelerationTolerance ||
          std::abs(qdd_command[j]) > acceleration_limit * (1.0 + kVelocityRelativeTolerance) + kAccelerationTolerance) {
        return CommandProblem::kOutsideLimits;
      }
    }
  }
  return CommandProblem::kNone;
}

CommandProblem contactBoundProblem(const ControllerConfig& config, const ContactJacobian& J_N,
                                   const ContactVector& row_violation, int rows,
                                   const SceneVector& qd_command) noexcept {
  const double tolerance = config.pgs_tolerance;  // m/s: the safety projection's LCP is in velocity units
  for (int k = 0; k < rows; ++k) {
    const double bound = -config.baumgarte_beta * row_violation[k] / config.horizon;
    if (!(J_N.row(k).dot(qd_command) >= bound - tolerance)) return CommandProblem::kClosesAContact;
  }
  return CommandProblem::kNone;
}

void decelerationCommand(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q_last,
                         const SceneVector& qd_last, SceneVector& q_command, SceneVector& qd_command,
                         SceneVector& qdd_command) noexcept {
  const int n = model.total_dof;
  q_command.resize(n);
  qd_command.resize(n);
  qdd_command.resize(n);
  for (const ChainModel& chain : model.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      const int j = chain.dof_offset + i;
      const double v0 = qd_last[j];
      const double step = std::min(std::abs(v0), joint.acceleration_max * config.acceleration_scaling * dt);
      double v1 = v0 - std::copysign(step, v0);
      double next = q_last[j] + dt * v1;
      if (next <= joint.position_min || next >= joint.position_max) {
        next = std::clamp(next, joint.position_min, joint.position_max);
        v1 = 0.0;
      }
      q_command[j] = next;
      qd_command[j] = v1;
      qdd_command[j] = (v1 - v0) / dt;
    }
  }
}

}  // namespace cdik::core
