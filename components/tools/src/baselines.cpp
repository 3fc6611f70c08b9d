#include "cdik/tools/baselines.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cdik/core/distance/pair_distance.hpp"
#include "cdik/core/kinematics.hpp"

namespace cdik::tools {
namespace {

using Clock = std::chrono::steady_clock;
using PointJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, core::kMaxJointsPerChain>;

double microsecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::micro>(to - from).count();
}

/// The scene with nothing to collide: core::step() on it runs CLIK and the optimal controller, no contact.
core::SceneModel withoutCollisionPairs(const core::SceneModel& model) {
  core::SceneModel free = model;
  free.pairs.clear();
  free.obstacles.clear();
  return free;
}

/// Unit vector from b to a; the bounding spheres' centre line when the nearest points coincide (overlap).
Eigen::Vector3d separatingNormal(const Eigen::Vector3d& p_SoB_S, const Eigen::Vector3d& p_SoA_S,
                                 const Eigen::Vector3d& p_S_centre_b, const Eigen::Vector3d& p_S_centre_a) {
  const Eigen::Vector3d d = p_SoA_S - p_SoB_S;
  if (d.norm() > 1e-9) return d.normalized();
  const Eigen::Vector3d centres = p_S_centre_a - p_S_centre_b;
  return centres.norm() > 1e-12 ? Eigen::Vector3d(centres.normalized()) : Eigen::Vector3d::UnitZ();
}

}  // namespace

const char* toString(Method method) {
  switch (method) {
    case Method::kCdik:
      return "cdik";
    case Method::kClik:
      return "clik";
    case Method::kVelocityDamper:
      return "velocity-damper";
    case Method::kVelocityDamperJoint:
      return "velocity-damper-joint";
  }
  return "?";
}

Method parseMethod(const std::string& name) {
  for (const Method method : {Method::kCdik, Method::kClik, Method::kVelocityDamper, Method::kVelocityDamperJoint}) {
    if (name == toString(method)) return method;
  }
  throw std::invalid_argument("unknown method '" + name + "' (cdik, clik, velocity-damper, velocity-damper-joint)");
}

double pairClearance(const core::SceneModel& model, const core::ControllerConfig& config,
                     const core::CollisionPair& pair) {
  if (pair.kind == core::PairKind::kObstacle) return config.clearance;
  const int chain_a = model.robot_bodies[static_cast<std::size_t>(pair.body_a)].chain;
  const int chain_b = model.robot_bodies[static_cast<std::size_t>(pair.body_b)].chain;
  return chain_a == chain_b ? config.self_clearance : config.chain_clearance;
}

BaselineController::BaselineController(const core::SceneModel& model, Method method,
                                       const VelocityDamperOptions& damper)
    : model_(model),
      method_(method),
      tool_metric_(method == Method::kVelocityDamper),
      damper_(damper),
      free_model_(withoutCollisionPairs(model)),
      free_workspace_(free_model_),
      kinematics_(model.chains.size()),
      X_S_body_(model.robot_bodies.size()),
      p_S_body_centre_(model.robot_bodies.size()),
      p_S_obstacle_centre_(model.obstacles.size()) {
  if (method == Method::kCdik) throw std::invalid_argument("BaselineController: cdik is core::step() itself");
  if (!(damper.influence > 0.0) || !(damper.gain > 0.0) || damper.max_iterations < 1 || !(damper.tolerance > 0.0)) {
    throw std::invalid_argument(
        "BaselineController: the damper's influence, gain, iterations and tolerance must be > 0");
  }
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
    p_S_obstacle_centre_[o] = model.obstacles[o].X_LG * model.obstacles[o].p_GoCenter_G;
  }
}

void BaselineController::scanPairs(const core::ControllerConfig& config, const core::SceneVector& q,
                                   core::StepOutput& output) noexcept {
  for (std::size_t c = 0; c < model_.chains.size(); ++c) {
    const core::ChainModel& chain = model_.chains[c];
    core::forwardKinematics(chain, q.data() + chain.dof_offset, kinematics_[c]);
    core::ChainReport& report = output.chains[c];
    report.min_distance = std::numeric_limits<double>::infinity();
    report.min_self_distance = std::numeric_limits<double>::infinity();
    report.closest_pair = -1;
    report.closest_body_a = -1;
    report.closest_self_pair = -1;
    report.contact_count = 0;
    report.constraints_active = false;
  }
  for (std::size_t b = 0; b < model_.robot_bodies.size(); ++b) {
    const core::CollisionBody& body = model_.robot_bodies[b];
    X_S_body_[b] =
        kinematics_[static_cast<std::size_t>(body.chain)].X_SL[static_cast<std::size_t>(body.link)] * body.X_LG;
    p_S_body_centre_[b] = X_S_body_[b] * body.p_GoCenter_G;
  }
  const int N = model_.total_dof;
  // Room for the joint rows (two per joint) after the pairs' rows.
  const int pair_capacity = core::kMaxConstraintRows - 2 * N;
  A_.setZero(pair_capacity, N);
  b_.resize(pair_capacity);
  row_count_ = 0;
  PointJacobian Jv;
  for (std::size_t p = 0; p < model_.pairs.size(); ++p) {
    const core::CollisionPair& pair = model_.pairs[p];
    const bool self = pair.kind == core::PairKind::kSelf;
    const std::size_t ia = static_cast<std::size_t>(pair.body_a);
    const std::size_t ib = static_cast<std::size_t>(pair.body_b);
    const core::CollisionBody& a = model_.robot_bodies[ia];
    const core::CollisionBody& b = self ? model_.robot_bodies[ib] : model_.obstacles[ib];
    if (!a.geometry || !b.geometry) continue;  // an empty attachment slot (attachShape() fills it at run time)
    const Eigen::Isometry3d& X_SB = self ? X_S_body_[ib] : b.X_LG;
    const Eigen::Vector3d& p_S_centre_b = self ? p_S_body_centre_[ib] : p_S_obstacle_centre_[ib];
    const double d_s = pairClearance(model_, config, pair);
    const double d_i = d_s + damper_.influence;
    // Beyond the influence by their bounding spheres: the spheres' gap is the (lower bound of the) distance.
    double distance = (p_S_body_centre_[ia] - p_S_centre_b).norm() - a.bounding_radius - b.bounding_radius;
    bool measured = false;
    core::distance::PairDistanceResult exact;
    if (distance <= d_i && core::distance::supportsPairDistance(*a.geometry, *b.geometry)) {
      exact = core::distance::pairDistance(*a.geometry, X_S_body_[ia], p_S_body_centre_[ia], a.bounding_radius,
                                           *b.geometry, X_SB, d_i);
      distance = exact.overlapping ? 0.0 : exact.distance;
      measured = true;
      if (exact.overlapping) output.status = core::StepStatus::kPenetration;
    }
    core::ChainReport& report_a = output.chains[static_cast<std::size_t>(a.chain)];
    if (!self && distance < report_a.min_distance) {
      report_a.min_distance = distance;
      report_a.closest_pair = static_cast<int>(p);
      report_a.closest_body_a = pair.body_a;
    }
    if (self) {
      for (const int chain : {a.chain, b.chain}) {
        core::ChainReport& report = output.chains[static_cast<std::size_t>(chain)];
        if (distance < report.min_self_distance) {
          report.min_self_distance = distance;
          report.closest_self_pair = static_cast<int>(p);
        }
      }
    }
    if (!measured || !(distance < d_i)) continue;
    // The row: d_dot = n^T (v_a(p_a) - v_b(p_b)) >= -xi (d - d_s) / (d_i - d_s).
    int row = row_count_;
    if (row == pair_capacity) {
      // Full: this pair replaces the row with the loosest bound if its own is tighter.
      row = static_cast<int>(std::min_element(b_.data(), b_.data() + pair_capacity) - b_.data());
      if (!(-damper_.gain * (distance - d_s) / damper_.influence > b_[row])) continue;
      A_.row(row).setZero();
    } else {
      ++row_count_;
    }
    const Eigen::Vector3d n_S = separatingNormal(exact.p_B_S, exact.p_A_S, p_S_centre_b, p_S_body_centre_[ia]);
    const auto addPoint = [&](const core::CollisionBody& body, const Eigen::Vector3d& p_S, double sign) {
      const core::ChainModel& chain = model_.chains[static_cast<std::size_t>(body.chain)];
      core::pointJacobian(chain, kinematics_[static_cast<std::size_t>(body.chain)], body.link, p_S, Jv);
      for (int i = 0; i < chain.dof(); ++i) A_(row, chain.dof_offset + i) += sign * n_S.dot(Jv.col(i));
    };
    addPoint(a, exact.p_A_S, 1.0);
    if (self) addPoint(b, exact.p_B_S, -1.0);
    b_[row] = -damper_.gain * (distance - d_s) / damper_.influence;
    ++report_a.contact_count;
    if (self) ++output.chains[static_cast<std::size_t>(b.chain)].contact_count;
  }
  output.contact_count = row_count_;
}

void BaselineController::projectVelocity(const core::ControllerConfig& config, const core::SceneVector& qd_lo,
                                         const core::SceneVector& qd_hi, core::SceneVector& qd,
                                         core::StepOutput& output) noexcept {
  const int N = model_.total_dof;
  const int pair_rows = row_count_;
  const int rows = pair_rows + 2 * N;
  // The joint rows: qd_j >= lo_j and -qd_j >= -hi_j.
  core::ContactJacobian A(rows, N);
  A.topRows(pair_rows) = A_.topRows(pair_rows);
  A.bottomRows(2 * N).setZero();
  core::ContactVector bound(rows);
  bound.head(pair_rows) = b_.head(pair_rows);
  for (int j = 0; j < N; ++j) {
    A(pair_rows + 2 * j, j) = 1.0;
    bound[pair_rows + 2 * j] = qd_lo[j];
    A(pair_rows + 2 * j + 1, j) = -1.0;
    bound[pair_rows + 2 * j + 1] = -qd_hi[j];
  }
  // min (qd - qd_d)^T W (qd - qd_d) s.t. A qd >= bound. Its dual: qd = qd_d + W^-1 A^T lambda,
  // w = A qd - bound = G lambda - eta with G = A W^-1 A^T, eta = bound - A qd_d, 0 <= lambda perp w >= 0.
  // W is block diagonal, one block per chain: cdik's CDS metric J_T^T D J_T + epsilon M (motion_core.hpp), or I.
  Winv_At_.resize(N, rows);
  for (std::size_t c = 0; c < model_.chains.size(); ++c) {
    const core::ChainModel& chain = model_.chains[c];
    const int n = chain.dof();
    auto block = Winv_At_.middleRows(chain.dof_offset, n);
    block = A.middleCols(chain.dof_offset, n).transpose();
    if (!tool_metric_) continue;
    core::toolJacobian(chain, kinematics_[c], J_tool_);
    core::massMatrix(chain, kinematics_[c], M_);
    const double L2 = config.metric_orientation_length * config.metric_orientation_length;
    W_.resize(n, n);
    W_.noalias() = J_tool_.topRows<3>().transpose() * J_tool_.topRows<3>();
    W_.noalias() += L2 * (J_tool_.bottomRows<3>().transpose() * J_tool_.bottomRows<3>());
    W_ += config.metric_inertia_weight * M_;
    W_.diagonal().array() += 1e-9;  // as the core: definite for massless, singular chains
    factor_.compute(W_);
    for (int r = 0; r < rows; ++r) block.col(r) = factor_.solve(block.col(r));
  }
  G_.resize(rows, rows);
  G_.noalias() = A * Winv_At_;
  eta_.resize(rows);
  eta_.noalias() = bound - A * qd;
  lambda_.setZero(rows);
  output.pgs = core::solveLcpPgs(G_, eta_, damper_.max_iterations, damper_.tolerance, lambda_, &scratch_);
  if (!output.pgs.converged && output.status == core::StepStatus::kOk) {
    output.status = core::StepStatus::kSolverNotConverged;
  }
  qd.noalias() += Winv_At_ * lambda_;
  for (int r = 0; r < pair_rows; ++r) {
    if (!(lambda_[r] > 0.0)) continue;
    for (std::size_t c = 0; c < model_.chains.size(); ++c) {
      const core::ChainModel& chain = model_.chains[c];
      if (A.row(r).segment(chain.dof_offset, chain.dof()).squaredNorm() > 0.0)
        output.chains[c].constraints_active = true;
    }
  }
}

core::StepStatus BaselineController::step(const core::ControllerConfig& config, const core::StepInput& input,
                                          core::StepOutput& output) noexcept {
  const int N = model_.total_dof;
  const double dt = config.loopPeriod();
  // The CLIK velocity as cdik computes it: its step() on the scene without pairs predicts q_clik = q + T qd_d.
  const core::StepStatus clik_status = core::step(free_model_, config, free_workspace_, input, free_output_);
  const Clock::time_point clik_end = Clock::now();
  output.status = clik_status == core::StepStatus::kInvalidInput ? clik_status : core::StepStatus::kOk;
  output.pgs = core::PgsResult{};
  output.pgs.converged = true;
  output.safety_pgs = output.pgs;
  output.distance_queries = 0;
  output.manifold_queries = 0;
  output.ik_time_us = free_output_.ik_time_us;
  output.cds_time_us = 0.0;
  for (std::size_t c = 0; c < model_.chains.size(); ++c) {
    output.chains[c] = core::ChainReport{};
    output.chains[c].target_valid = free_output_.chains[c].target_valid;
  }
  const bool state_ok = input.q.size() == N && input.qd.size() == N && input.q.allFinite() && input.qd.allFinite();
  const core::SceneVector q = state_ok ? input.q : free_output_.q_command;
  core::SceneVector qd = state_ok ? core::SceneVector((free_output_.q_clik - q) / config.horizon)
                                  : core::SceneVector(core::SceneVector::Zero(N));
  // Per joint, the velocities that keep it within its velocity and (over one period) position limits.
  core::SceneVector qd_lo(N), qd_hi(N);
  for (const core::ChainModel& chain : model_.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const core::JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      const int j = chain.dof_offset + i;
      const double v_max = joint.velocity_max * config.velocity_scaling;
      qd_lo[j] = std::min(0.0, std::max(-v_max, (joint.position_min - q[j]) / dt));
      qd_hi[j] = std::max(0.0, std::min(v_max, (joint.position_max - q[j]) / dt));
    }
  }
  Clock::time_point damper_end = clik_end;
  if (method_ == Method::kVelocityDamper || method_ == Method::kVelocityDamperJoint) {
    scanPairs(config, q, output);
    projectVelocity(config, qd_lo, qd_hi, qd, output);
    damper_end = Clock::now();
    output.cds_time_us = microsecondsBetween(clik_end, damper_end);
  } else {
    // Plain CLIK: the velocity box alone, whose projection is the clamp.
    qd = qd.cwiseMax(qd_lo).cwiseMin(qd_hi);
  }
  output.q_command = q + dt * qd;
  output.qd_command = qd;
  output.qdd_command =
      state_ok ? core::SceneVector((qd - input.qd) / dt) : core::SceneVector(core::SceneVector::Zero(N));
  output.q_clik = free_output_.q_clik;
  output.q_predicted = free_output_.q_clik;
  core::ChainKinematics command_kinematics;
  for (std::size_t c = 0; c < model_.chains.size(); ++c) {
    const core::ChainModel& chain = model_.chains[c];
    core::forwardKinematics(chain, output.q_command.data() + chain.dof_offset, command_kinematics);
    output.X_ST_command[c] = command_kinematics.X_ST;
  }
  const Clock::time_point end = Clock::now();
  output.total_time_us = output.ik_time_us + output.cds_time_us + microsecondsBetween(damper_end, end);
  if (method_ == Method::kClik) {
    // What plain CLIK would not compute: the distances the tools report, outside its timing.
    scanPairs(config, q, output);
    output.contact_count = 0;
    for (auto& report : output.chains) report.contact_count = 0;
  }
  return output.status;
}

}  // namespace cdik::tools
