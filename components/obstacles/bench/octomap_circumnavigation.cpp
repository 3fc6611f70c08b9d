// cdik-octomap-table: the acceptance run of issue 4. The paper's circumnavigation (Table I, ur10e_box) with the
// box given as an OctoMap instead of a primitive: an OcTree of the 0.36 x 0.24 x 0.36 m box centred at
// (0, -0.8, 0) at 2 cm and 1 cm voxels, sent through the same path as a DDS message (binary payload -> decode ->
// crop -> merge -> snapshot), the `box` obstacle removed from the scene (the pedestal kept), tracked by the
// offline tracker with the snapshot as its dynamic obstacles. Prints the median position error and the minimum
// distance per clearance, against the targets: min distance >= rho0 - (res/2 + 0.5 mm), median error within
// res/2 + 0.5 mm of rho0. Exit status 1 when a target is missed.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/map_builder.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"
#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/tracker.hpp"
#include "cdik/tools/tracking_metrics.hpp"
#include "support/octomap_fixtures.hpp"

int main(int argc, char** argv) {
  using namespace cdik;
  CLI::App app{"cdik-octomap-table: the circumnavigation with the box as an OctoMap"};
  std::vector<double> clearances_mm = {5, 10, 15};
  std::vector<double> resolutions_mm = {20, 10};
  double speed = 0.04;
  bool full = false;
  double shift_mm = 0.0;
  app.add_option("--clearances", clearances_mm, "clearances rho_0 in mm")->delimiter(',');
  app.add_option("--resolutions", resolutions_mm, "voxel edges in mm")->delimiter(',');
  app.add_option("--speed", speed, "mean reference speed along the faces, m/s")->check(CLI::PositiveNumber);
  app.add_flag("--full", full, "send the map as a full (not binary) payload");
  app.add_option("--shift-mm", shift_mm,
                 "move the box (reference and map) by this much along x, y and z, off the voxel grid");
  CLI11_PARSE(app, argc, argv);
  try {
    const core::SceneFile scene = core::loadSceneFile("ur10e_box");
    const core::SceneModel model_with_box = core::buildScene(scene.spec);
    core::SceneSpec spec = scene.spec;
    spec.obstacles.erase(std::remove_if(spec.obstacles.begin(), spec.obstacles.end(),
                                        [](const core::ObstacleSpec& o) { return o.name == "box"; }),
                         spec.obstacles.end());
    const core::SceneModel model = core::buildScene(spec);
    tools::CircumnavigationOptions reference_options;
    reference_options.linear_speed = speed;
    reference_options.box_center_S += Eigen::Vector3d::Constant(shift_mm * 1e-3);
    const auto reference = tools::makeCircumnavigation(reference_options);
    obstacles::MapContext context;
    context.frames = obstacles::sceneFrameTable(scene, model);
    context.crop_S = obstacles::robotReachSpheres(model, 0.1);

    std::cout << "Circumnavigation with the box as an OctoMap (" << (full ? "full" : "binary")
              << " payload), ur10e_box without its box primitive, 125 Hz, T = " << scene.config.horizon << " s, "
              << speed * 1e3 << " mm/s mean, box centre " << reference_options.box_center_S.transpose() << " m\n";
    std::cout << "RES (mm) | CLEARANCE | boxes | e_p median (mm) | target (mm)     | min dist (mm) | target (mm) | "
                 "cycle us (med/p99) | result\n";
    bool all_pass = true;
    for (const double resolution_mm : resolutions_mm) {
      const double resolution = resolution_mm * 1e-3;
      const octomap::OcTree tree =
          obstacles::testing::boxTree(resolution, reference_options.box_center_S, reference_options.box_size);
      const obstacles::OctomapMessage message = full ? obstacles::testing::fullMessage(tree, scene.scene_frame)
                                                     : obstacles::testing::binaryMessage(tree, scene.scene_frame);
      const obstacles::MapBuildResult built = obstacles::buildObstacleMap(message, {}, context);
      if (!built.field) throw std::runtime_error("the box map was rejected: " + built.error);
      obstacles::MapLayer layer;
      layer.field = built.field;
      const obstacles::ObstacleSnapshot snapshot({layer}, obstacles::HitSelection{});
      for (const double clearance_mm : clearances_mm) {
        core::ControllerConfig config = scene.config;
        config.clearance = clearance_mm * 1e-3;
        config.validate();
        // The same start state as Table I: collision-free IK against the scene with its box primitive.
        std::array<core::ChainTarget, core::kMaxChains> first{};
        first[0] = {reference.front().X_ST, true};
        std::string why;
        const auto ik = core::findCollisionFreeIk(model_with_box, config, first, core::IkSearchOptions{}, why);
        if (!ik) throw std::runtime_error("no collision-free start state: " + why);
        tools::TrackerOptions options;
        options.initial_q = ik->q;
        options.dynamic_obstacles = &snapshot;
        std::vector<tools::TrackingPoint> points;
        std::vector<double> cycle_us;
        std::size_t cursor = 0;
        tools::runTracker(model, config, reference, options, [&](const tools::TrackedRow& row) {
          while (cursor + 1 < reference.size() && reference[cursor + 1].t <= row.t + 1e-12) ++cursor;
          tools::TrackingPoint point;
          point.t = row.t;
          point.X_ST_reference = reference[cursor].X_ST;
          point.X_ST_achieved = row.output->X_ST_command[0];
          point.min_distance = row.output->chains[0].min_distance;
          points.push_back(point);
          cycle_us.push_back(row.output->total_time_us);
        });
        const auto metrics = tools::computeTrackingMetrics(points);
        std::sort(cycle_us.begin(), cycle_us.end());
        const double tolerance_mm = resolution_mm / 2.0 + 0.5;
        const double min_target_mm = clearance_mm - tolerance_mm;
        const bool min_ok = metrics.min_distance_mm >= min_target_mm;
        const bool error_ok = std::abs(metrics.position_error_mm.median - clearance_mm) <= tolerance_mm;
        all_pass = all_pass && min_ok && error_ok;
        std::cout << std::fixed << std::setprecision(2) << std::setw(8) << resolution_mm << " | " << std::setw(9)
                  << clearance_mm << " | " << std::setw(5) << built.stats.boxes << " | " << std::setw(15)
                  << metrics.position_error_mm.median << " | " << std::setw(6) << clearance_mm - tolerance_mm << " .. "
                  << std::setw(6) << clearance_mm + tolerance_mm << " | " << std::setw(13) << metrics.min_distance_mm
                  << " | >= " << std::setw(8) << min_target_mm << " | " << std::setw(8) << std::setprecision(1)
                  << cycle_us[cycle_us.size() / 2] << " / " << std::setw(7)
                  << cycle_us[static_cast<std::size_t>(0.99 * static_cast<double>(cycle_us.size() - 1))] << " | "
                  << (min_ok && error_ok ? "pass" : "FAIL") << "\n";
      }
    }
    std::cout << (all_pass ? "all targets met\n" : "TARGETS MISSED\n");
    return all_pass ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "cdik-octomap-table: error: " << error.what() << "\n";
    return 2;
  }
}
