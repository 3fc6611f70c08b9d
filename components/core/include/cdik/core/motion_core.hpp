#pragma once
// One control cycle of cdik (paper Section II, Fig. 1): CLIK regulator (eq. 7) -> constrained dynamics
// solve (eqs. 1-6) -> minimum-acceleration optimal controller. Immutable SceneModel + preallocated
// Workspace; step() never throws and never allocates.
//
// The CDS works in reduced (joint) coordinates with the metric W = J_T^T D J_T + epsilon M per chain
// (J_T the tool Jacobian, D = diag(1, 1, 1, L^2, L^2, L^2), M the URDF joint-space inertia): the correction
// Delta q = T^2 W^-1 J_N^T lambda of eq. (6) is the one that moves the tool the least, which is what keeps
// the tool on the reference while the links are pushed out to the clearance.

#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cdik/core/command_gate.hpp"
#include "cdik/core/controller_config.hpp"
#include "cdik/core/kinematics.hpp"
#include "cdik/core/limits.hpp"
#include "cdik/core/pgs_solver.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/core/tracking_monitor.hpp"

namespace cdik::core {

class DynamicObstacleSource;

/// What step() reports about the cycle, most severe first among the non-ok values.
enum class StepStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput,        ///< a target or the state was not finite; that chain holds
  kPenetration,         ///< some pair overlapped; it is being pushed out (signed distance)
  kContactOverflow,     ///< more than kMaxContacts contacts: the closest were kept
  kSolverNotConverged,  ///< PGS hit its iteration cap; its best iterate was used
  /// No command within the acceleration limits keeps the collected contacts' bounds: the clearance came first,
  /// the command exceeds the acceleration limits (within the velocity and position limits).
  kAccelerationExceeded,
  /// The command gate (command_gate.hpp) refused the computed command; the robot decelerates from the last good one.
  kCommandNotFinite,      ///< ... because it was not finite
  kCommandOutsideLimits,  ///< ... because it broke a joint position, velocity or acceleration limit
  kCommandClosesContact,  ///< ... because it closed a contact faster than eq. (2) allows
};

const char* toString(StepStatus status);

/// A target of one chain: the tool pose in the scene frame.
struct ChainTarget {
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
  bool valid = false;  ///< false: no target (the chain holds)
  /// The target's velocity in S (m/s of its origin, rad/s), e.g. from the operator's samples
  /// (target_motion.hpp); zero when unknown. CLIK aims at X_ST moved on by config.target_lead along it.
  Eigen::Vector3d v_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_S = Eigen::Vector3d::Zero();
};

struct StepInput {
  std::array<ChainTarget, kMaxChains> targets;               ///< one per chain, in model order
  SceneVector q;                                             ///< current joint positions of the scene
  SceneVector qd;                                            ///< current joint velocities
  bool hold = false;                                         ///< decelerate every chain to rest (still collision-safe)
  const DynamicObstacleSource* dynamic_obstacles = nullptr;  ///< e.g. an OctoMap snapshot; may be null
};

/// A contact of the CDS: a pair within its clearance + detection margin at the current state.
/// Contacts one pair can contribute: its nearest point, up to four manifold points, and for a non-convex mesh
/// the nearest points of up to two further features (motion_core.cpp).
inline constexpr int kManifoldProbes = 4;
inline constexpr int kMeshFeatures = 2;
inline constexpr int kManifoldSlots = 1 + kManifoldProbes + kMeshFeatures;

struct Contact {
  int pair = -1;             ///< index into SceneModel::pairs, or -1 for a dynamic obstacle
  int feature = 0;           ///< 0: the pair's nearest point; 1..4: a manifold probe; 5..6: a mesh's further feature
  int body_a = -1;           ///< robot body
  int body_b = -1;           ///< robot body (self pair) or -1
  double distance = 0.0;     ///< signed distance now, m
  double clearance = 0.0;    ///< clearance of this pair, m
  Eigen::Vector3d normal_S;  ///< unit normal that pushes body a away from b
  Eigen::Vector3d p_SoA_S;   ///< nearest point on body a
  Eigen::Vector3d p_SoB_S;   ///< nearest point on b
};

struct ChainReport {
  /// Smallest link-obstacle distance of this chain, m: exact within the clearance + detection margin (and
  /// within the report range of sceneMinimumDistance), a lower bound beyond (bounding volumes, or the pair's
  /// last exact distance minus how far its bodies moved since).
  double min_distance = 0.0;
  int closest_pair = -1;           ///< its pair, -1 for a dynamic obstacle or a lower bound
  int closest_body_a = -1;         ///< robot body of that distance, -1 if none
  double min_self_distance = 0.0;  ///< smallest link-link (same or other chain) distance, m, as above
  int closest_self_pair = -1;
  bool constraints_active = false;  ///< some contact of this chain had lambda > 0
  int contact_count = 0;
  bool target_valid = false;
  // Honest edges (tracking_monitor.hpp): from a chain's valid targets; without one (or holding) a condition
  // ends after its leave time.
  TrackingCondition condition = TrackingCondition::kTracking;
  int blocking_pair = -1;                ///< while blocked: the holding contact's pair (-1: a dynamic obstacle)
  int blocking_body = -1;                ///< while blocked: its robot body (a link of this chain other than the tool's)
  double tool_error = 0.0;               ///< m, |p_target - p_tool| at the state this cycle started from
  double beyond_reach = 0.0;             ///< m, how far the target lies outside the chain's reach bound (0: inside)
  std::uint32_t condition_episodes = 0;  ///< blocked / out-of-reach episodes of this chain since construction
};

struct StepOutput {
  SceneVector q_command;    ///< joint positions to command at the end of this cycle
  SceneVector qd_command;   ///< joint velocities to command
  SceneVector qdd_command;  ///< the optimal control action u = qdd_0
  SceneVector q_clik;       ///< q + T qd_d: the CLIK prediction before the CDS
  SceneVector q_predicted;  ///< q(X+): the physically plausible prediction of eq. (6)
  std::array<ChainReport, kMaxChains> chains;
  std::array<Eigen::Isometry3d, kMaxChains> X_ST_command;  ///< the tool at q_command
  int contact_count = 0;
  PgsResult pgs;         ///< the CDS solve of eq. (5)
  PgsResult safety_pgs;  ///< the command's safety projection (0 iterations when it was not needed)
  /// Work of this cycle, to tell algorithmic cost from host noise in timings: exact narrow-phase queries
  /// (FCL distance or collide, manifold probes included) and the manifold probes among them.
  int distance_queries = 0;
  int manifold_queries = 0;
  double ik_time_us = 0.0;
  double cds_time_us = 0.0;
  double total_time_us = 0.0;
  StepStatus status = StepStatus::kOk;
};

/// Preallocated scratch of step(): sized once from the model, then reused every cycle.
class Workspace {
 public:
  explicit Workspace(const SceneModel& model);

  /// The live robot bodies: the model's, plus what attachShape() put into the attachment slots.
  std::vector<CollisionBody> robot_bodies;

  // Everything below is step()'s scratch; public so tests can inspect the last cycle.
  std::array<ChainKinematics, kMaxChains> kinematics;
  std::vector<fcl::Transform3d> X_S_robot_geometry;  ///< per robot body
  std::vector<fcl::Transform3d> X_S_obstacle_geometry;
  std::vector<Eigen::Vector3d> p_S_robot_center;  ///< bounding-sphere centres per robot body
  std::vector<double> body_speed_bound;           ///< m/s, per robot body, this cycle
  /// m, per robot body: a running bound of how far any point of the body has moved since construction (each
  /// placement adds its displacement from the previous one; attachShape adds a jump that voids old bounds).
  std::vector<double> body_travel;
  /// Per pair, its last exact distance (m, -inf: none yet) and the sum of its bodies' travel then: the
  /// distance now is at least that distance minus the travel since, which lets the scan skip the exact query
  /// of a pair that cannot be within its cutoff. Geometry only, so valid across parameter changes.
  std::vector<double> pair_distance_reference;
  std::vector<double> pair_travel_reference;
  std::vector<double> lambda_by_pair;  ///< warm start of PGS, by pair and manifold slot
  std::array<Contact, kMaxContacts> contacts;
  int contact_count = 0;
  /// Joint-limit rows of the constrained dynamics (issue 12, point 4), after the contacts' rows in J_N: scene
  /// joint and side (+1: its lower limit, -1: its upper), row_violation the gap to that limit (rad, m).
  int limit_row_count = 0;
  std::array<int, kMaxDof> limit_joint{};
  std::array<double, kMaxDof> limit_side{};
  ContactVector row_violation;  ///< C - rho_0 of every contact row (m), then each limit row's gap (rad, m)
  ContactJacobian J_N;
  SceneByContact Winv_JNt;
  DelassusMatrix G;
  ContactVector eta;
  ContactVector lambda;
  ContactVector mu;  ///< multipliers of the command's safety projection (contact rows, then joint rows)
  /// The command's projection (issue 12, point 3): this cycle's joint velocity box (acceleration, velocity and
  /// position limits with the scalings, rad/s), the rows of the joints whose box binds (joint, +1 lower / -1
  /// upper), W^-1 of each chain, and the LCP over the contacts and those rows.
  SceneVector qd_box_lo;
  SceneVector qd_box_hi;
  std::array<int, 2 * kMaxDof> box_row_joint{};
  std::array<double, 2 * kMaxDof> box_row_sign{};
  int box_rows = 0;
  std::array<ChainMatrix, kMaxChains> metric_inverse;
  SceneByContact Winv_Jt_command;
  DelassusMatrix G_command;
  ContactVector eta_command;
  PgsScratch pgs_scratch;  ///< the active-set refinement of both LCP solves
  std::array<ChainMatrix, kMaxChains> metric;
  std::array<Eigen::LLT<ChainMatrix>, kMaxChains> metric_factor;
  std::array<ChainJacobian, kMaxChains> J_tool;
  ChainMatrix M;
  SceneVector qd_desired;
  fcl::CollisionRequestd collision_request;  ///< penetration depth of overlapping pairs only
  fcl::CollisionResultd collision_result;
  /// The last command step() returned (the gate's fallback decelerates from it); valid once has_good_command.
  SceneVector last_good_q_command;
  SceneVector last_good_qd_command;
  bool has_good_command = false;
  std::array<ChainReach, kMaxChains> reach;  ///< per chain, from the model
  /// m, per chain: CLIK aims no farther from the chain's first joint than min(reach.safe, this); set to the tool's
  /// distance when the chain stalls short of its aim with no contact holding it, +inf again when it tracks.
  std::array<double, kMaxChains> stall_radius;
  std::array<Eigen::Vector3d, kMaxChains> p_S_aim;  ///< per chain, the position CLIK aimed at this cycle
  /// Per chain, the commanded tool progress towards the aim over what CLIK asked, smoothed over kEnterTime.
  std::array<double, kMaxChains> aim_progress_ratio;
  std::array<ChainTrackingState, kMaxChains> tracking;  ///< per chain, between cycles
};

/// One cycle. Never throws. `output` is fully written on return.
StepStatus step(const SceneModel& model, const ControllerConfig& config, Workspace& workspace, const StepInput& input,
                StepOutput& output) noexcept;

/// Runtime-attached shapes (a grasped object, a gripper): puts `geometry` (convex, in its frame G) at X_LG on
/// link `link` of chain `chain` in attachment slot `slot` (SceneSpec::attachment_slots per chain), or empties the
/// slot when `geometry` is null. Call between cycles, from the thread that calls step() (not in it: it may
/// allocate, and the slot's previous geometry is released here). Returns false for an unknown chain, link or slot.
bool attachShape(const SceneModel& model, Workspace& workspace, const std::string& chain, int slot, int link,
                 const Eigen::Isometry3d& X_LG, std::shared_ptr<const fcl::CollisionGeometryd> geometry);

/// Distance report of the scene at joint positions q without running the controller (for tests, tools and
/// the start-up search): fills workspace.contacts with every pair within `range` and returns the smallest
/// distance over all pairs (obstacle and self). Never throws.
double sceneMinimumDistance(const SceneModel& model, Workspace& workspace, const SceneVector& q, double range,
                            const DynamicObstacleSource* dynamic_obstacles = nullptr) noexcept;

}  // namespace cdik::core
