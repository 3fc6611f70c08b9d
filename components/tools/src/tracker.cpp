#include "cdik/tools/tracker.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/target_motion.hpp"

namespace cdik::tools {

TrackerSummary runTracker(const core::SceneModel& model, const core::ControllerConfig& config,
                          const std::vector<PoseSample>& samples, const TrackerOptions& options,
                          const std::function<void(const TrackedRow&)>& on_row,
                          const std::function<void(double)>& on_progress) {
  const std::size_t chain_count = model.chains.size();
  // Per chain, the indices of its samples in time order.
  std::vector<std::vector<std::size_t>> by_chain(chain_count);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t c = 0; c < chain_count; ++c) {
      if (model.chains[c].name == samples[i].chain) by_chain[c].push_back(i);
    }
  }
  // The first poses: at every sample time within the window, each chain's latest sample so far.
  core::FirstPoses first_poses;
  double first_time = std::numeric_limits<double>::infinity();
  for (const auto& indices : by_chain) {
    if (!indices.empty()) first_time = std::min(first_time, samples[indices.front()].t);
  }
  std::vector<std::size_t> next(chain_count, 0);
  std::array<core::ChainTarget, core::kMaxChains> latest{};
  for (;;) {
    double t = std::numeric_limits<double>::infinity();  // the next sample time of any chain
    for (std::size_t c = 0; c < chain_count; ++c) {
      if (next[c] < by_chain[c].size()) t = std::min(t, samples[by_chain[c][next[c]]].t);
    }
    if (!std::isfinite(t) || (!first_poses.empty() && t > first_time + options.first_poses_window)) break;
    for (std::size_t c = 0; c < chain_count; ++c) {
      while (next[c] < by_chain[c].size() && samples[by_chain[c][next[c]]].t <= t) {
        latest[c].valid = true;
        latest[c].X_ST = samples[by_chain[c][next[c]]].X_ST;
        ++next[c];
      }
    }
    first_poses.push_back(latest);
  }
  TrackerSummary summary;
  if (options.initial_q) {
    if (options.initial_q->size() != model.total_dof) {
      throw std::invalid_argument("initial q has " + std::to_string(options.initial_q->size()) +
                                  " values, the scene has " + std::to_string(model.total_dof) + " joints");
    }
    summary.initial_q = *options.initial_q;
    summary.initial_q_origin = "given";
  } else {
    std::string why;
    const auto ik = core::findCollisionFreeIk(model, config, first_poses, core::IkSearchOptions{}, why);
    if (!ik) throw std::runtime_error("no collision-free start state for the first samples: " + why);
    summary.initial_q = ik->q;
    summary.initial_q_origin =
        "collision-free IK (" + std::to_string(ik->starts_tried) + " starts, " + std::to_string(ik->solutions_found) +
        " converged; branch " + std::to_string(ik->branch_rank + 1) + " of " + std::to_string(ik->branches) +
        " by nearness to the default posture, " + (ik->keeps_clearance_along_path ? "keeps" : "does not keep") +
        " the clearance along the first " + std::to_string(ik->path_poses) + " poses)";
  }
  core::Workspace workspace(model);
  std::unique_ptr<BaselineController> baseline;
  if (options.method != Method::kCdik)
    baseline = std::make_unique<BaselineController>(model, options.method, options.damper);
  summary.initial_min_distance = core::sceneMinimumDistance(model, workspace, summary.initial_q, 1.0);

  const double dt = config.loopPeriod();
  double end_time = options.end_time;
  if (end_time < 0.0) end_time = samples.empty() ? 0.0 : samples.back().t;
  core::StepInput input;
  input.q = summary.initial_q;
  input.qd = core::SceneVector::Zero(model.total_dof);
  input.dynamic_obstacles = options.dynamic_obstacles;
  core::StepOutput output;
  std::vector<std::size_t> cursor(chain_count, 0);
  // The stamps the velocity is estimated from: the samples' times, with the jitter of options.stamp_jitter.
  std::vector<double> stamps(samples.size());
  std::vector<core::TargetVelocityEstimator> velocity(chain_count);
  std::vector<std::size_t> seen(chain_count, samples.size());  // the sample each chain's velocity has last taken
  std::mt19937 jitter_random(12);
  std::normal_distribution<double> jitter(0.0, options.stamp_jitter > 0.0 ? options.stamp_jitter : 1.0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    stamps[i] = samples[i].t + (options.stamp_jitter > 0.0 ? jitter(jitter_random) : 0.0);
  }
  const long settle_cycles = static_cast<long>(std::llround(options.settle / dt));
  const long run_cycles = static_cast<long>(std::floor(end_time / dt + 1e-9)) + 1;
  for (long k = -settle_cycles; k < run_cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (std::size_t c = 0; c < chain_count; ++c) {
      if (by_chain[c].empty()) continue;
      // The latest sample with time <= now (the first one before it starts).
      while (cursor[c] + 1 < by_chain[c].size() && samples[by_chain[c][cursor[c] + 1]].t <= t + 1e-12) ++cursor[c];
      const std::size_t latest_index = by_chain[c][cursor[c]];
      input.targets[c].valid = true;
      input.targets[c].X_ST = samples[latest_index].X_ST;
      // The velocity as the node takes it: from the samples seen so far, by their stamps.
      if (samples[latest_index].t <= t + 1e-12 && latest_index != seen[c]) {
        seen[c] = latest_index;
        velocity[c].add(samples[latest_index].X_ST, std::llround(stamps[latest_index] * 1e9));
        velocity[c].velocity(config.max_tool_speed, config.max_tool_angular_speed, input.targets[c].v_S,
                             input.targets[c].w_S);
      }
    }
    const core::StepStatus status =
        baseline ? baseline->step(config, input, output) : core::step(model, config, workspace, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    if (k < 0) continue;
    ++summary.cycles;
    if (status != core::StepStatus::kOk) ++summary.non_ok_cycles;
    for (std::size_t c = 0; c < chain_count; ++c) on_row(TrackedRow{t, static_cast<int>(c), &output});
    if (on_progress && k % 1250 == 0) on_progress(t);
  }
  return summary;
}

}  // namespace cdik::tools
