#include "cdik/core/ik_search.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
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

/// Solves every targeted chain of `targets` from q; true when all converge.
bool solveTargets(const SceneModel& model, const std::array<ChainTarget, kMaxChains>& targets,
                  const IkSearchOptions& options, SceneVector& q) {
  bool all_converged = true;
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    if (!targets[c].valid) continue;
    const ChainModel& chain = model.chains[c];
    all_converged = solveChain(chain, targets[c], options, q.data() + chain.dof_offset) && all_converged;
  }
  return all_converged;
}

bool isTargetedToolLink(const SceneModel& model, const std::array<ChainTarget, kMaxChains>& targets, int body) {
  const CollisionBody& collision_body = model.robot_bodies[static_cast<std::size_t>(body)];
  const ChainModel& chain = model.chains[static_cast<std::size_t>(collision_body.chain)];
  return collision_body.link == chain.dof() && targets[static_cast<std::size_t>(collision_body.chain)].valid;
}

constexpr double kCheckBeyond = 0.05;  // m beyond the largest clearance: pairs farther are not collected

/// Smallest (distance - needed clearance) over the pairs at q, m (capped at kCheckBeyond). The targeted
/// tool links' obstacle pairs need `tool_link_needed` (a negative value exempts them).
double clearanceMargin(const SceneModel& model, const ControllerConfig& config, Workspace& workspace,
                       const std::array<ChainTarget, kMaxChains>& targets, const SceneVector& q,
                       double tool_link_needed) {
  const double largest = std::max({config.clearance, config.self_clearance, config.chain_clearance});
  sceneMinimumDistance(model, workspace, q, largest + kCheckBeyond);
  double margin = kCheckBeyond;
  for (int k = 0; k < workspace.contact_count; ++k) {
    const Contact& contact = workspace.contacts[static_cast<std::size_t>(k)];
    double needed = config.self_clearance;
    if (contact.body_b >= 0 && model.robot_bodies[static_cast<std::size_t>(contact.body_a)].chain !=
                                   model.robot_bodies[static_cast<std::size_t>(contact.body_b)].chain) {
      needed = config.chain_clearance;
    }
    if (contact.body_b < 0) {
      needed = isTargetedToolLink(model, targets, contact.body_a) ? tool_link_needed : config.clearance;
      if (needed < 0.0) continue;
    }
    margin = std::min(margin, contact.distance - needed);
  }
  return margin;
}

/// The first poses thinned to one per path_step of travel (or path_step_angle of rotation) of any chain's
/// target, the first and the last always kept.
FirstPoses thinned(const SceneModel& model, const FirstPoses& poses, const IkSearchOptions& options) {
  FirstPoses kept;
  if (poses.empty()) return kept;
  kept.push_back(poses.front());
  for (std::size_t i = 1; i < poses.size(); ++i) {
    bool moved = i + 1 == poses.size();
    for (std::size_t c = 0; c < model.chains.size() && !moved; ++c) {
      const ChainTarget& last = kept.back()[c];
      const ChainTarget& now = poses[i][c];
      if (!last.valid || !now.valid) continue;
      const double travel = (now.X_ST.translation() - last.X_ST.translation()).norm();
      const double turn = rotationLog(now.X_ST.linear() * last.X_ST.linear().transpose()).norm();
      moved = travel > options.path_step || turn > options.path_step_angle;
    }
    if (moved) kept.push_back(poses[i]);
  }
  return kept;
}

struct Branch {
  SceneVector q;
  double min_distance = 0.0;
  double posture_distance = 0.0;
};

}  // namespace

std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const FirstPoses& first_poses, const IkSearchOptions& options,
                                                  std::string& why) {
  if (first_poses.empty()) {
    why = "no first pose";
    return std::nullopt;
  }
  const FirstPoses path = thinned(model, first_poses, options);
  // Only the chains targeted at the first pose are solved; a chain whose target appears later keeps its default.
  std::array<ChainTarget, kMaxChains> first = path.front();
  Workspace workspace(model);
  std::mt19937 rng(options.seed);
  SceneVector default_q(model.total_dof);
  for (const ChainModel& chain : model.chains) default_q.segment(chain.dof_offset, chain.dof()) = chain.default_posture;

  // 1. The distinct collision-free branches at the first pose.
  std::vector<Branch> branches;
  int converged = 0;
  double best_colliding_distance = -std::numeric_limits<double>::infinity();
  const int total_starts = 1 + options.random_starts;
  for (int start = 0; start < total_starts; ++start) {
    SceneVector q = default_q;
    if (start > 0) {
      // Random starts within the limits (and within +-pi of the default where the limits are wider).
      for (std::size_t c = 0; c < model.chains.size(); ++c) {
        const ChainModel& chain = model.chains[c];
        if (!first[c].valid) continue;
        for (int i = 0; i < chain.dof(); ++i) {
          const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
          const double low = std::max(joint.position_min, chain.default_posture[i] - M_PI);
          const double high = std::min(joint.position_max, chain.default_posture[i] + M_PI);
          q[chain.dof_offset + i] = std::uniform_real_distribution<double>(low, high)(rng);
        }
      }
    }
    if (!solveTargets(model, first, options, q)) continue;
    ++converged;
    if (clearanceMargin(model, config, workspace, first, q, 0.0) < 0.0) {
      best_colliding_distance = std::max(best_colliding_distance, sceneMinimumDistance(model, workspace, q, 1.0));
      continue;
    }
    const bool known = std::any_of(branches.begin(), branches.end(), [&](const Branch& branch) {
      return (branch.q - q).cwiseAbs().maxCoeff() < options.branch_separation;
    });
    if (!known) branches.push_back(Branch{q, sceneMinimumDistance(model, workspace, q, 1.0), (q - default_q).norm()});
  }
  if (branches.empty()) {
    std::ostringstream message;
    message << total_starts << " starts, " << converged << " converged";
    if (converged > 0)
      message << ", none keeps the clearance (best minimum distance " << best_colliding_distance << " m)";
    why = message.str();
    return std::nullopt;
  }
  std::sort(branches.begin(), branches.end(),
            [](const Branch& a, const Branch& b) { return a.posture_distance < b.posture_distance; });

  // 2. Each branch, nearest first, followed through the later poses; the first that keeps every clearance wins.
  std::optional<IkSearchResult> fallback;
  for (std::size_t rank = 0; rank < branches.size(); ++rank) {
    const Branch& branch = branches[rank];
    SceneVector q = branch.q;
    double path_margin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < path.size(); ++i) {
      std::array<ChainTarget, kMaxChains> targets = path[i];
      for (std::size_t c = 0; c < model.chains.size(); ++c) targets[c].valid = targets[c].valid && first[c].valid;
      const SceneVector previous = q;
      const bool followed = solveTargets(model, targets, options, q);
      if (!followed || (q - previous).cwiseAbs().maxCoeff() > options.max_joint_jump) {
        path_margin = -std::numeric_limits<double>::infinity();  // lost the target or jumped: the branch fails
        break;
      }
      path_margin = std::min(path_margin, clearanceMargin(model, config, workspace, first, q, -1.0));
    }
    if (path.size() == 1) path_margin = clearanceMargin(model, config, workspace, first, q, -1.0);
    IkSearchResult result;
    result.q = branch.q;
    result.q_latest = q;
    result.min_distance = branch.min_distance;
    result.posture_distance = branch.posture_distance;
    result.path_margin = path_margin;
    result.keeps_clearance_along_path = path_margin >= 0.0;
    result.branch_rank = static_cast<int>(rank);
    result.branches = static_cast<int>(branches.size());
    result.starts_tried = total_starts;
    result.solutions_found = converged;
    result.path_poses = static_cast<int>(path.size());
    if (result.keeps_clearance_along_path) return result;
    // 3. None keeps it: the one that comes least close (a lost target counts as the worst).
    if (!fallback || path_margin > fallback->path_margin) fallback = result;
  }
  if (std::isinf(fallback->path_margin)) fallback->q_latest = fallback->q;  // it could not follow: start at the first
  return fallback;
}

std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const std::array<ChainTarget, kMaxChains>& targets,
                                                  const IkSearchOptions& options, std::string& why) {
  return findCollisionFreeIk(model, config, FirstPoses{targets}, options, why);
}

}  // namespace cdik::core
