#include "cdik/core/ik_search.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <random>
#include <sstream>

namespace cdik::core {
namespace {

/// Damped Newton iterations of one chain towards its target; true when both tolerances are met.
bool solveChain(const ChainModel& chain, const ChainTarget& target, const IkSearchOptions& options, double* q) {
  ChainKinematics kinematics;
  ChainJacobian J;
  const int n = chain.dof();
  for (int iteration = 0; iteration < options.iterations_per_start; ++iteration) {
    forwardKinematics(chain, q, kinematics);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = target.X_ST.translation() - kinematics.X_ST.translation();
    error.tail<3>() = rotationLog(target.X_ST.linear() * kinematics.X_ST.linear().transpose());
    if (error.head<3>().norm() < options.position_tolerance && error.tail<3>().norm() < options.orientation_tolerance) {
      return true;
    }
    toolJacobian(chain, kinematics, J);
    Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    JJt.diagonal().array() += 1e-6;
    const ChainVector dq = J.transpose() * JJt.ldlt().solve(error);
    const double largest = dq.cwiseAbs().maxCoeff();
    const double scale = largest > 0.5 ? 0.5 / largest : 1.0;  // keep Newton steps in the linear region
    for (int i = 0; i < n; ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      q[i] = std::clamp(q[i] + scale * dq[i], joint.position_min, joint.position_max);
    }
  }
  return false;
}

}  // namespace

std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const std::array<ChainTarget, kMaxChains>& targets,
                                                  const IkSearchOptions& options, std::string& why) {
  Workspace workspace(model);
  std::mt19937 rng(options.seed);
  std::optional<IkSearchResult> best;
  int converged = 0;
  double best_colliding_distance = -std::numeric_limits<double>::infinity();
  SceneVector default_q(model.total_dof);
  for (const ChainModel& chain : model.chains) default_q.segment(chain.dof_offset, chain.dof()) = chain.default_posture;
  const int total_starts = 1 + options.random_starts;
  for (int start = 0; start < total_starts; ++start) {
    SceneVector q = default_q;
    bool all_converged = true;
    for (std::size_t c = 0; c < model.chains.size(); ++c) {
      const ChainModel& chain = model.chains[c];
      if (!targets[c].valid) continue;
      if (start > 0) {
        // Random starts within the limits (and within +-pi of the default where the limits are wider).
        for (int i = 0; i < chain.dof(); ++i) {
          const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
          const double low = std::max(joint.position_min, chain.default_posture[i] - M_PI);
          const double high = std::min(joint.position_max, chain.default_posture[i] + M_PI);
          q[chain.dof_offset + i] = std::uniform_real_distribution<double>(low, high)(rng);
        }
      }
      all_converged = solveChain(chain, targets[c], options, q.data() + chain.dof_offset) && all_converged;
    }
    if (!all_converged) continue;
    ++converged;
    const double distance = sceneMinimumDistance(model, workspace, q, 0.05);
    bool clear = true;
    // No pair may overlap, and every pair must keep its clearance except those of a targeted chain's last
    // link: a target on an obstacle's surface (as an operator's touch) cannot be reached at the clearance, and
    // the controller pushes that link out to it during the settle time.
    for (int k = 0; k < workspace.contact_count; ++k) {
      const Contact& contact = workspace.contacts[static_cast<std::size_t>(k)];
      const CollisionBody& body = model.robot_bodies[static_cast<std::size_t>(contact.body_a)];
      const ChainModel& chain = model.chains[static_cast<std::size_t>(body.chain)];
      const bool tool_link = body.link == chain.dof() && targets[static_cast<std::size_t>(body.chain)].valid;
      const double needed = contact.body_b >= 0 ? config.self_clearance : (tool_link ? 0.0 : config.clearance);
      if (contact.distance < needed) clear = false;
    }
    if (!clear) {
      best_colliding_distance = std::max(best_colliding_distance, distance);
      continue;
    }
    const double posture_distance = (q - default_q).norm();
    if (!best || posture_distance < best->posture_distance) {
      best = IkSearchResult{q, distance, posture_distance, start + 1, 0};
    }
  }
  if (best) {
    best->starts_tried = total_starts;
    best->solutions_found = converged;
    return best;
  }
  std::ostringstream message;
  message << total_starts << " starts, " << converged << " converged";
  if (converged > 0)
    message << ", none keeps the clearance (best minimum distance " << best_colliding_distance << " m)";
  why = message.str();
  return std::nullopt;
}

}  // namespace cdik::core
