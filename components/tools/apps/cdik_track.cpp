// cdik-track: offline tracking of a sampled trajectory with the real-time step() (or a baseline, baselines.hpp),
// in simulated time.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <limits>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/reference/independent_distance.hpp"
#include "cdik/tools/baselines.hpp"
#include "cdik/tools/track_output.hpp"
#include "cdik/tools/tracker.hpp"
#include "cdik/tools/trajectory_csv.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cdik-track: run cdik's control loop offline on a sampled trajectory"};
  std::string scene_name = "ur10e_box", trajectory_path, out_path;
  double clearance = -1.0, settle = 2.0, first_poses_window = 0.5, stamp_jitter = 0.0;
  std::vector<double> initial_q;
  app.add_option("--scene", scene_name, "scene file or embedded scene name (ur10e_box, bimanual_ur5)");
  app.add_option("--trajectory", trajectory_path, "input CSV: t,chain,x,y,z,qx,qy,qz,qw")->required();
  app.add_option("--out", out_path, "output CSV, one row per cycle per chain")->required();
  app.add_option("--clearance", clearance, "obstacle clearance rho_0 in m (overrides the scene's)");
  app.add_option("--settle", settle, "seconds of tracking the first sample before t = 0")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--first-poses-window", first_poses_window,
                 "s of first samples the start IK's branch keeps every link's clearance along (0: the first alone)")
      ->check(CLI::Range(0.0, 30.0));
  app.add_option("--stamp-jitter", stamp_jitter,
                 "s: standard deviation of a noise on the stamps the target's velocity is estimated from")
      ->check(CLI::Range(0.0, 0.01));
  app.add_option("--initial-q", initial_q, "start joint positions of the whole scene, rad (else a collision-free IK)")
      ->delimiter(',');
  std::string method_name = "cdik";
  app.add_option("--method", method_name,
                 "what commands the robot: cdik, clik, velocity-damper, velocity-damper-joint (baselines.hpp)");
  cdik::tools::VelocityDamperOptions damper;
  app.add_option("--damper-influence", damper.influence, "velocity damper: d_i - d_s, m")->check(CLI::PositiveNumber);
  app.add_option("--damper-gain", damper.gain, "velocity damper: xi, the approach speed allowed at d_i, m/s")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    cdik::core::SceneFile scene = cdik::core::loadSceneFile(scene_name);
    if (clearance >= 0.0) {
      const auto* spec = cdik::core::findParameterSpec("clearance");
      const std::string problem = cdik::core::checkParameterValue(*spec, clearance);
      if (!problem.empty()) throw std::invalid_argument("--clearance: " + problem);
      scene.config.clearance = clearance;
    }
    const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
    std::vector<std::string> chains;
    for (const auto& chain : model.chains) chains.push_back(chain.name);
    const auto samples = cdik::tools::readTrajectoryCsv(trajectory_path, chains);
    cdik::tools::TrackerOptions options;
    options.settle = settle;
    options.first_poses_window = first_poses_window;
    options.stamp_jitter = stamp_jitter;
    options.method = cdik::tools::parseMethod(method_name);
    options.damper = damper;
    if (!initial_q.empty())
      options.initial_q =
          Eigen::Map<const Eigen::VectorXd>(initial_q.data(), static_cast<Eigen::Index>(initial_q.size()));
    std::ofstream out(out_path);
    if (!out) throw std::runtime_error("cannot write " + out_path);
    cdik::tools::writeTrackHeader(out, model);
    const double end = samples.back().t;
    // Every commanded state measured again by cdik_reference, independent of the controller's kernel.
    cdik::reference::IndependentDistance independent(model);
    cdik::reference::SceneDistance measured;
    double measured_t = -1e300;
    double independent_minimum = std::numeric_limits<double>::infinity();
    double own_minimum = std::numeric_limits<double>::infinity();
    const auto summary = cdik::tools::runTracker(
        model, scene.config, samples, options,
        [&](const cdik::tools::TrackedRow& row) {
          if (row.t != measured_t) {  // once per cycle, for all its chains
            measured =
                independent.at(row.output->q_command, chains.size() > 1 ? cdik::reference::SceneDistance::kBetweenChains
                                                                        : cdik::reference::SceneDistance::kPerChain);
            measured_t = row.t;
          }
          const auto chain = static_cast<std::size_t>(row.chain);
          independent_minimum = std::min(independent_minimum, measured.min_distance[chain]);
          own_minimum = std::min(own_minimum, row.output->chains[chain].min_distance);
          writeTrackRow(out, model, row, measured.min_distance[chain],
                        chains.size() > 1 ? measured.min_chain_distance : std::numeric_limits<double>::quiet_NaN());
        },
        [&](double t) { std::cerr << "cdik-track: t = " << t << " / " << end << " s\r" << std::flush; });
    std::cerr << "\n";
    std::cout << "cdik-track: " << method_name << ", scene " << scene.source << ", clearance " << scene.config.clearance
              << " m, " << summary.cycles << " cycles (" << summary.non_ok_cycles << " not ok)\n"
              << "cdik-track: start state (" << summary.initial_q_origin << "): ["
              << summary.initial_q.transpose().format(Eigen::IOFormat(6, 0, ", ", ", ")) << "] rad, minimum distance "
              << summary.initial_min_distance << " m\n"
              << "cdik-track: minimum obstacle distance " << independent_minimum
              << " m (cdik_reference, at the commanded states), " << own_minimum << " m (the controller's own)\n"
              << "cdik-track: wrote " << out_path << "\n";
  } catch (const std::exception& error) {
    std::cerr << "cdik-track: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
