#pragma once
// The baselines the report puts beside cdik, run on the same paths and measured by the same independent distance
// (cdik_reference):
// - plain CLIK: cdik's own CLIK (eq. 7: the same gains, damped least squares, null-space posture, saturation,
//   target lead and reach clamp, taken from core::step() on the scene with its collision pairs removed), its
//   joint velocity integrated directly, q+ = q + dt qd_d. No collision handling at all.
// - velocity damper (Faverjon & Tournassoud 1987): the CLIK velocity projected onto the velocities that keep,
//   for every pair (link-obstacle, link-link) whose distance d is within its influence distance d_i,
//       d_dot >= -xi (d - d_s) / (d_i - d_s)          (d_s: the pair's clearance, cdik's rho_0 / self / chain),
//   and the joint velocity (and, over one period, position) limits: min (qd - qd_d)^T W (qd - qd_d) subject to
//   those rows, solved exactly through its dual LCP (core::solveLcpPgs with the active-set refinement), then
//   integrated as plain CLIK. W is cdik's CDS metric J_T^T D J_T + epsilon M (motion_core.hpp: the correction that
//   moves the tool least), so the two differ in the constraint, not in what they trade the tracking for.
//   "velocity-damper-joint": the same with W the identity (the classic joint-space projection). One row per pair,
//   at its nearest points (the classic formulation: no manifold points, no further features of a mesh).
// Frames: S is the scene frame; normals point from body b to body a (the robot body of the pair). Units: m, s, rad.

#include <Eigen/Cholesky>

#include <string>
#include <vector>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/pgs_solver.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::tools {

/// What produces the commands: cdik's step(), or one of the baselines.
enum class Method { kCdik, kClik, kVelocityDamper, kVelocityDamperJoint };

/// "cdik", "clik", "velocity-damper", "velocity-damper-joint".
const char* toString(Method method);
/// The inverse of toString; throws std::invalid_argument naming the allowed values.
Method parseMethod(const std::string& name);

struct VelocityDamperOptions {
  /// d_i - d_s, m: a pair is constrained once its distance is within this of its clearance (5 cm: a link
  /// approaching at the paths' 4-5 cm/s is slowed about a second before it would reach its clearance).
  double influence = 0.05;
  /// xi, m/s: the approach speed allowed at d_i. The allowed approach makes the gap d - d_s decay with the time
  /// constant (d_i - d_s) / xi = 0.2 s with the defaults, cdik's horizon T: both close a gap equally fast.
  double gain = 0.25;
  int max_iterations = 500;  ///< PGS sweeps of the dual LCP
  double tolerance = 1e-9;   ///< m/s (rad/s for the joint rows): the LCP residual the solve stops at
};

/// The pair's clearance as cdik uses it: config.clearance to obstacles, chain_clearance between chains,
/// self_clearance within a chain.
double pairClearance(const core::SceneModel& model, const core::ControllerConfig& config,
                     const core::CollisionPair& pair);

/// A baseline controller with core::step()'s interface. Preallocated at construction like the core's Workspace;
/// step() never throws. It fills in StepOutput: q_command, qd_command, qdd_command (the velocity change over dt),
/// q_clik, q_predicted (= q_clik), X_ST_command, contact_count (the damper's rows on pairs), per chain
/// min_distance / closest_pair / closest_body_a (obstacle pairs; exact within d_s + influence, a bounding-sphere
/// lower bound beyond), min_self_distance / closest_self_pair, constraints_active, contact_count and target_valid,
/// pgs (the damper's LCP), ik_time_us (CLIK, as core::step() times it), cds_time_us (the damper: distances, rows,
/// LCP; 0 for plain CLIK) and total_time_us (both plus the integration and the forward kinematics; the
/// distances plain CLIK reports are measured outside it), status (kPenetration when a pair overlaps,
/// kSolverNotConverged when the LCP did not converge, else kOk).
class BaselineController {
 public:
  BaselineController(const core::SceneModel& model, Method method, const VelocityDamperOptions& damper = {});
  BaselineController(const BaselineController&) = delete;
  BaselineController& operator=(const BaselineController&) = delete;

  core::StepStatus step(const core::ControllerConfig& config, const core::StepInput& input,
                        core::StepOutput& output) noexcept;

 private:
  /// Every pair's distance at q (the bodies placed by forward kinematics); rows for those within the influence.
  void scanPairs(const core::ControllerConfig& config, const core::SceneVector& q, core::StepOutput& output) noexcept;
  /// The damper's projection of qd (in place) onto the rows scanPairs found and the joint rows of [lo, hi].
  void projectVelocity(const core::ControllerConfig& config, const core::SceneVector& qd_lo,
                       const core::SceneVector& qd_hi, core::SceneVector& qd, core::StepOutput& output) noexcept;

  const core::SceneModel& model_;
  Method method_;
  bool tool_metric_;  ///< the damper projects in cdik's CDS metric (else in the identity)
  VelocityDamperOptions damper_;
  core::SceneModel free_model_;     ///< the scene without collision pairs: core::step() on it is CLIK + OC alone
  core::Workspace free_workspace_;  ///< its scratch
  core::StepOutput free_output_;    ///< its last output (the CLIK velocity is (q_clik - q) / T)
  std::vector<core::ChainKinematics> kinematics_;  ///< per chain, at the state of this cycle
  std::vector<Eigen::Isometry3d> X_S_body_;        ///< per robot body
  std::vector<Eigen::Vector3d> p_S_body_centre_;   ///< per robot body, its bounding sphere's centre
  std::vector<Eigen::Vector3d> p_S_obstacle_centre_;
  int row_count_ = 0;
  core::ContactJacobian A_;       ///< the damper's rows on the pairs: n^T (J_a(p_a) - J_b(p_b))
  core::ContactVector b_;         ///< their lower bounds, m/s (rad/s)
  core::SceneByContact Winv_At_;  ///< W^-1 A^T
  core::ChainJacobian J_tool_;
  core::ChainMatrix M_;
  core::ChainMatrix W_;
  Eigen::LLT<core::ChainMatrix> factor_;
  core::DelassusMatrix G_;
  core::ContactVector eta_;
  core::ContactVector lambda_;
  core::PgsScratch scratch_;
};

}  // namespace cdik::tools
