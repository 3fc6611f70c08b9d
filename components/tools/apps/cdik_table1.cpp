// cdik-table1: regenerates the paper's Table I (obstacle circumnavigation on ur10e_box at 125 Hz, T = 0.2 s)
// with cdik's controller, in the paper's format (median +- IQR), plus the figures the paper leaves out; with
// --methods also for the baselines of baselines.hpp (plain CLIK, the velocity damper) on the same path.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "cdik/core/embedded_description.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/reference/independent_distance.hpp"
#include "cdik/tools/baselines.hpp"
#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/track_output.hpp"
#include "cdik/tools/tracker.hpp"
#include "cdik/tools/tracking_metrics.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cdik-table1: the paper's Table I, regenerated"};
  std::vector<double> clearances_mm = {5, 10, 15};
  std::string out_dir, real_meshes;
  double speed = 0.04;
  app.add_option("--clearances", clearances_mm, "clearances rho_0 in mm")->delimiter(',');
  app.add_option("--out-dir", out_dir, "write the reference and the tracked CSV of each run here");
  app.add_option("--real-meshes", real_meshes,
                 "folder that holds ur_description/ (e.g. ../shared/data): use the real UR10e collision meshes");
  std::vector<std::string> overrides;
  app.add_option("--param", overrides, "override a controller parameter: name=value (repeatable)");
  app.add_option("--speed", speed, "mean reference speed along the faces, m/s")->check(CLI::PositiveNumber);
  std::vector<double> box_center, box_size;
  app.add_option("--box-center", box_center, "another box: its centre x,y,z in the robot base frame, m")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--box-size", box_size, "another box: its edge lengths x,y,z, m")->delimiter(',')->expected(3);
  std::string timing = "cosine";
  app.add_option("--timing", timing, "each segment's rest-to-rest timing")
      ->check(CLI::IsMember({"cosine", "minimum-jerk"}));
  double stamp_jitter = 0.0;
  app.add_option("--stamp-jitter", stamp_jitter,
                 "s: standard deviation of a noise on the stamps the target's velocity is estimated from")
      ->check(CLI::Range(0.0, 0.01));
  std::vector<std::string> method_names = {"cdik"};
  app.add_option("--methods", method_names,
                 "what commands the robot: cdik, clik, velocity-damper, velocity-damper-joint (baselines.hpp)")
      ->delimiter(',');
  cdik::tools::VelocityDamperOptions damper;
  app.add_option("--damper-influence", damper.influence, "velocity damper: d_i - d_s, m")->check(CLI::PositiveNumber);
  app.add_option("--damper-gain", damper.gain, "velocity damper: xi, the approach speed allowed at d_i, m/s")
      ->check(CLI::PositiveNumber);
  std::string summary_csv;
  app.add_option("--summary-csv", summary_csv,
                 "append one row per method and clearance (the header first when the file is new or empty)");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<cdik::tools::Method> methods;
    for (const std::string& name : method_names) methods.push_back(cdik::tools::parseMethod(name));
    cdik::core::SceneFile scene = cdik::core::loadSceneFile("ur10e_box");
    std::string meshes = "embedded convex meshes";
    if (!real_meshes.empty()) {
      const std::string previous = std::getenv("CDIK_PACKAGE_PATH") ? std::getenv("CDIK_PACKAGE_PATH") : "";
      setenv("CDIK_PACKAGE_PATH", (real_meshes + (previous.empty() ? "" : ":" + previous)).c_str(), 1);
      scene.spec.chains.at(0).urdf_xml =
          cdik::core::embeddedRobotUrdf("ur10e", "package://ur_description/meshes/ur10e/collision/");
      meshes = "real UR10e meshes (convex hulls) from " + real_meshes;
    }
    for (const std::string& assignment : overrides) {
      const std::size_t equals = assignment.find('=');
      const auto* spec = cdik::core::findParameterSpec(assignment.substr(0, equals));
      if (equals == std::string::npos || spec == nullptr)
        throw std::invalid_argument("--param " + assignment + ": unknown");
      const double value = std::stod(assignment.substr(equals + 1));
      const std::string problem = cdik::core::checkParameterValue(*spec, value);
      if (!problem.empty()) throw std::invalid_argument("--param: " + problem);
      cdik::core::setParameterValue(scene.config, *spec, value);
    }
    cdik::tools::CircumnavigationOptions reference_options;
    reference_options.linear_speed = speed;
    reference_options.timing =
        timing == "cosine" ? cdik::tools::SegmentTiming::kCosine : cdik::tools::SegmentTiming::kMinimumJerk;
    std::string box = "ur10e_box";
    if (!box_center.empty() || !box_size.empty()) {
      // The scene's box moved and resized; the path goes around the new one.
      auto found = std::find_if(scene.spec.obstacles.begin(), scene.spec.obstacles.end(),
                                [](const cdik::core::ObstacleSpec& obstacle) { return obstacle.name == "box"; });
      if (found == scene.spec.obstacles.end()) throw std::logic_error("ur10e_box has no obstacle 'box'");
      if (!box_center.empty()) reference_options.box_center_S = Eigen::Vector3d(box_center.data());
      if (!box_size.empty()) reference_options.box_size = Eigen::Vector3d(box_size.data());
      found->X_SG.translation() = reference_options.box_center_S;
      found->shape.box_size = reference_options.box_size;
      std::ostringstream description;
      description << "ur10e_box with the box " << reference_options.box_size.transpose() << " m at "
                  << reference_options.box_center_S.transpose();
      box = description.str();
    }
    const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
    const auto reference = cdik::tools::makeCircumnavigation(reference_options);
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      cdik::tools::writeTrajectoryCsv(out_dir + "/circumnavigation.csv", reference);
    }
    std::ofstream summary;
    if (!summary_csv.empty()) {
      const bool fresh = !std::filesystem::exists(summary_csv) || std::filesystem::file_size(summary_csv) == 0;
      summary.open(summary_csv, std::ios::app);
      if (!summary) throw std::runtime_error("cannot write " + summary_csv);
      if (fresh) {
        summary
            << "method,clearance_mm,e_p_median_mm,e_p_iqr_mm,e_v_median_mm_s,e_v_iqr_mm_s,angle_median_deg,"
               "min_distance_independent_mm,min_distance_own_mm,violation_cycles,overlap_cycles,cycle_p50_us,"
               "cycle_p99_us,ik_p50_us,ik_p99_us,cds_p50_us,cds_p99_us,cycles,not_ok_cycles,over_acceleration_cycles\n";
      }
    }
    cdik::reference::IndependentDistance independent(model);
    for (const cdik::tools::Method method : methods) {
      const std::string method_name = cdik::tools::toString(method);
      std::cout << std::defaultfloat << std::setprecision(6) << "TABLE I (" << method_name
                << "): obstacle circumnavigation, " << box << ", " << meshes << ", 125 Hz, T = " << scene.config.horizon
                << " s, reference " << reference.back().t << " s at " << speed * 1e3 << " mm/s mean, " << timing
                << " segments\n";
      // The minimum distance twice: by cdik_reference at each commanded state (independent of the controller's
      // distance kernel, the figure to trust) and as the controller reported it.
      std::cout << "CLEARANCE | e_p (mm)        | e_v (mm/s)      | angle (deg)     | min dist (mm) ref / own"
                   " | cycle us (med/p99)\n";
      for (double clearance_mm : clearances_mm) {
        const auto run_start = std::chrono::steady_clock::now();
        cdik::core::ControllerConfig config = scene.config;
        config.clearance = clearance_mm * 1e-3;
        config.validate();
        std::vector<cdik::tools::TrackingPoint> points;
        std::vector<double> cycle_us, ik_us, cds_us;
        // A cycle whose independent distance is below the clearance by more than the tests' 0.3 mm; one where some
        // pair overlaps.
        long violation_cycles = 0, overlap_cycles = 0;
        std::ofstream tracked;
        if (!out_dir.empty()) {
          // cdik's files keep the names they had before the baselines: tracked_<mm>mm.csv.
          const std::string prefix = method == cdik::tools::Method::kCdik ? "" : method_name + "_";
          tracked.open(out_dir + "/tracked_" + prefix + std::to_string(static_cast<int>(clearance_mm)) + "mm.csv");
          cdik::tools::writeTrackHeader(tracked, model);
        }
        std::size_t cursor = 0;
        // Per step status, the cycles; and, from consecutive commands (not from the controller's report), the cycles
        // whose velocity change exceeds a joint's acceleration limit.
        std::map<std::string, long> statuses;
        long over_acceleration = 0;
        double worst_acceleration_ratio = 0.0;
        cdik::core::SceneVector qd_previous;
        cdik::tools::TrackerOptions tracker_options;
        tracker_options.stamp_jitter = stamp_jitter;
        tracker_options.method = method;
        tracker_options.damper = damper;
        cdik::tools::runTracker(model, config, reference, tracker_options, [&](const cdik::tools::TrackedRow& row) {
          while (cursor + 1 < reference.size() && reference[cursor + 1].t <= row.t + 1e-12) ++cursor;
          cdik::tools::TrackingPoint point;
          point.t = row.t;
          point.X_ST_reference = reference[cursor].X_ST;
          point.X_ST_achieved = row.output->X_ST_command[0];
          point.min_distance = row.output->chains[0].min_distance;
          const cdik::reference::SceneDistance measured = independent.at(row.output->q_command);
          point.independent_min_distance = measured.min_distance[0];
          points.push_back(point);
          if (measured.min_distance[0] < config.clearance - 3e-4) ++violation_cycles;
          if (measured.overlapping_pairs > 0) ++overlap_cycles;
          cycle_us.push_back(row.output->total_time_us);
          ik_us.push_back(row.output->ik_time_us);
          cds_us.push_back(row.output->cds_time_us);
          ++statuses[cdik::core::toString(row.output->status)];
          if (qd_previous.size() == row.output->qd_command.size()) {
            double ratio = 0.0;
            for (const auto& chain : model.chains) {
              for (int i = 0; i < chain.dof(); ++i) {
                const int j = chain.dof_offset + i;
                const double limit =
                    chain.joints[static_cast<std::size_t>(i)].acceleration_max * config.acceleration_scaling;
                ratio = std::max(ratio,
                                 std::abs(row.output->qd_command[j] - qd_previous[j]) / (config.loopPeriod() * limit));
              }
            }
            worst_acceleration_ratio = std::max(worst_acceleration_ratio, ratio);
            if (ratio > 1.0 + 1e-9) ++over_acceleration;
          }
          qd_previous = row.output->qd_command;
          if (tracked.is_open()) writeTrackRow(tracked, model, row, point.independent_min_distance);
        });
        const auto metrics = cdik::tools::computeTrackingMetrics(points);
        const auto percentiles = [](std::vector<double>& values) {
          std::sort(values.begin(), values.end());
          return std::make_pair(values[values.size() / 2],
                                values[static_cast<std::size_t>(0.99 * static_cast<double>(values.size() - 1))]);
        };
        const auto [p50, p99] = percentiles(cycle_us);
        const auto [ik_p50, ik_p99] = percentiles(ik_us);
        const auto [cds_p50, cds_p99] = percentiles(cds_us);
        std::cout << std::fixed << std::setprecision(2) << std::setw(9) << clearance_mm << " | " << std::setw(6)
                  << metrics.position_error_mm.median << " +- " << std::setw(5) << metrics.position_error_mm.iqr
                  << " | " << std::setw(6) << metrics.velocity_error_mm_s.median << " +- " << std::setw(5)
                  << metrics.velocity_error_mm_s.iqr << " | " << std::setw(6) << metrics.angular_error_deg.median
                  << " +- " << std::setw(5) << metrics.angular_error_deg.iqr << " | " << std::setw(13)
                  << metrics.independent_min_distance_mm << " / " << std::setw(5) << metrics.min_distance_mm << " | "
                  << std::setprecision(1) << p50 << " / " << p99 << "\n";
        std::cout << "          cycles by status:";
        for (const auto& [status, count] : statuses) std::cout << " " << status << " " << count << ";";
        std::cout << " over an acceleration limit (from consecutive commands): " << over_acceleration << ", worst "
                  << std::setprecision(3) << worst_acceleration_ratio << " x the limit\n";
        long not_ok = 0;
        for (const auto& [status, count] : statuses) not_ok += status == "ok" ? 0 : count;
        if (summary.is_open()) {
          summary << std::setprecision(6) << std::defaultfloat << method_name << ',' << clearance_mm << ','
                  << metrics.position_error_mm.median << ',' << metrics.position_error_mm.iqr << ','
                  << metrics.velocity_error_mm_s.median << ',' << metrics.velocity_error_mm_s.iqr << ','
                  << metrics.angular_error_deg.median << ',' << metrics.independent_min_distance_mm << ','
                  << metrics.min_distance_mm << ',' << violation_cycles << ',' << overlap_cycles << ',' << p50 << ','
                  << p99 << ',' << ik_p50 << ',' << ik_p99 << ',' << cds_p50 << ',' << cds_p99 << ',' << points.size()
                  << ',' << not_ok << ',' << over_acceleration << '\n';
        }
        std::cerr << std::defaultfloat << std::setprecision(6) << "cdik-table1: " << method_name << " at "
                  << clearance_mm << " mm: " << points.size() << " cycles in " << std::fixed << std::setprecision(1)
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count() << " s\n";
      }
    }
    std::cout << "(paper, Table I: 5 +- 1.1, 9.8 +- 0.3, 15 +- 1.2 mm; e_v 0.3 +- 2.2, 0.5 +- 4.7, 0.9 +- 7.1 mm/s)\n";
  } catch (const std::exception& error) {
    std::cerr << "cdik-table1: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
