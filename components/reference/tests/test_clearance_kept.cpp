// step() judged by the reference (no distance code shared with the core's kernel) where a single nearest
// point per pair is not enough: a link pushed into the concave corner of an L-shaped mesh keeps the clearance
// to both walls (the mesh's further features), and two grippers handed over face to face keep the clearance
// between the chains (manifold contacts of the gripper-gripper pair), both without a violation below
// rho_0 - 0.3 mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/kinematics.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/core/tracking_monitor.hpp"
#include "cdik/reference/independent_distance.hpp"

namespace cdik::reference {
namespace {

constexpr double kTolerance = 3e-4;  // m below the clearance that counts as a violation (the bound)

core::ObstacleSpec boxObstacle(const std::string& name, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  core::ObstacleSpec box;
  box.name = name;
  box.shape.type = core::ShapeSpec::Type::kBox;
  box.shape.box_size = high - low;
  box.X_SG.translation() = 0.5 * (low + high);
  return box;
}

/// An L-shaped prism along x: a floor slab and a wall standing on its far edge, as one non-convex OBJ mesh.
/// Cross-section in (y, z): the floor spans [y_back, y_front] x [z_bottom, z_floor], the wall
/// [y_back, y_wall] x [z_bottom, z_top].
struct LShape {
  double x0 = -0.10, x1 = 0.45;
  double y_back = -0.95, y_wall = -0.80, y_front = -0.45;
  double z_bottom = 0.50, z_floor = 0.55, z_top = 0.85;

  std::string writeObj(const std::filesystem::path& path) const {
    const double section[6][2] = {{y_back, z_bottom}, {y_front, z_bottom}, {y_front, z_floor},
                                  {y_wall, z_floor},  {y_wall, z_top},     {y_back, z_top}};
    std::ofstream obj(path);
    for (const double x : {x0, x1}) {
      for (const auto& p : section) obj << "v " << x << ' ' << p[0] << ' ' << p[1] << '\n';
    }
    const int caps[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}};  // the L cut into four triangles
    for (const auto& t : caps) obj << "f " << t[0] + 1 << ' ' << t[2] + 1 << ' ' << t[1] + 1 << '\n';
    for (const auto& t : caps) obj << "f " << t[0] + 7 << ' ' << t[1] + 7 << ' ' << t[2] + 7 << '\n';
    for (int i = 0; i < 6; ++i) {
      const int j = (i + 1) % 6;
      obj << "f " << i + 1 << ' ' << j + 1 << ' ' << j + 7 << "\nf " << i + 1 << ' ' << j + 7 << ' ' << i + 7 << '\n';
    }
    return path.string();
  }
  core::ObstacleSpec floor() const { return boxObstacle("floor", {x0, y_back, z_bottom}, {x1, y_front, z_floor}); }
  core::ObstacleSpec wall() const { return boxObstacle("wall", {x0, y_back, z_bottom}, {x1, y_wall, z_top}); }
};

/// step() from q0 for `cycles` cycles towards targets_at(k); each command measured by the reference (`figures`)
/// and handed to each(output, measured). A cycle that is not kOk ends it with a fatal failure.
template <typename Targets, typename Each>
void driveAndMeasure(const core::SceneModel& model, const core::ControllerConfig& config, const core::SceneVector& q0,
                     int cycles, IndependentDistance& independent, unsigned figures, Targets&& targets_at,
                     Each&& each) {
  core::Workspace workspace(model);
  core::StepInput input;
  core::StepOutput output;
  input.q = q0;
  input.qd = core::SceneVector::Zero(model.total_dof);
  for (int k = 0; k < cycles; ++k) {
    input.targets = targets_at(k);
    core::step(model, config, workspace, input, output);
    ASSERT_EQ(output.status, core::StepStatus::kOk) << "cycle " << k;
    input.q = output.q_command;
    input.qd = output.qd_command;
    const SceneDistance measured = independent.at(output.q_command, figures);
    ASSERT_EQ(measured.uncovered_pairs, 0);
    each(output, measured);
  }
}

TEST(ClearanceKept, ALinkInTheCornerOfAnLShapedMeshKeepsItToBothWalls) {
  const LShape shape;
  core::SceneFile scene = core::loadSceneFile("ur10e_box");
  scene.spec.obstacles.erase(scene.spec.obstacles.begin());  // the box: the L takes its place
  core::SceneSpec judged = scene.spec;                       // the same walls as two boxes, for the reference
  core::ObstacleSpec mesh;
  mesh.name = "corner";
  mesh.shape.type = core::ShapeSpec::Type::kMesh;
  mesh.shape.mesh_uri = shape.writeObj(std::filesystem::path(::testing::TempDir()) / "cdik_l_shape.obj");
  scene.spec.obstacles.push_back(mesh);
  judged.obstacles.push_back(shape.floor());
  judged.obstacles.push_back(shape.wall());
  const core::SceneModel model = core::buildScene(scene.spec);
  const core::SceneModel judge_model = core::buildScene(judged);
  ASSERT_EQ(judge_model.obstacles[judge_model.obstacles.size() - 2].name, "floor");
  IndependentDistance independent(judge_model);
  const core::ControllerConfig& config = scene.config;

  // From the default posture (tool 12 cm above the floor, 11 cm from the wall) into the corner and beyond it,
  // in 4 s, then pressed there for 4 s.
  const core::SceneVector q0 = model.chains[0].default_posture;
  core::ChainKinematics start;
  core::forwardKinematics(model.chains[0], q0.data(), start);
  const Eigen::Vector3d p_start = start.X_ST.translation();
  const Eigen::Vector3d p_beyond(p_start.x(), -0.85, 0.45);
  double floor_min = SceneDistance::kFar, wall_min = SceneDistance::kFar;
  double floor_last = 0.0, wall_last = 0.0;
  const auto targets_at = [&](int k) {
    std::array<core::ChainTarget, core::kMaxChains> targets{};
    targets[0].valid = true;
    targets[0].X_ST = start.X_ST;
    targets[0].X_ST.translation() = p_start + std::min(1.0, k / 500.0) * (p_beyond - p_start);
    return targets;
  };
  driveAndMeasure(model, config, q0, 1000, independent, SceneDistance::kPerObstacle, targets_at,
                  [&](const core::StepOutput&, const SceneDistance& measured) {
                    floor_last = measured.min_obstacle_distance[judge_model.obstacles.size() - 2];
                    wall_last = measured.min_obstacle_distance[judge_model.obstacles.size() - 1];
                    floor_min = std::min(floor_min, floor_last);
                    wall_min = std::min(wall_min, wall_last);
                  });
  if (HasFatalFailure()) return;
  // In the corner, held by both walls at the clearance (before: by the nearest only; the other came to 8.0 mm).
  EXPECT_NEAR(floor_last, config.clearance, 1e-3);
  EXPECT_NEAR(wall_last, config.clearance, 1e-3);
  EXPECT_GE(floor_min, config.clearance - kTolerance);
  EXPECT_GE(wall_min, config.clearance - kTolerance);
}

/// The tool pointing down, turned by `roll` about x, at p.
core::ChainTarget pointingDown(const Eigen::Vector3d& p, double roll) {
  core::ChainTarget target;
  target.valid = true;
  target.X_ST.linear() =
      (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  target.X_ST.translation() = p;
  return target;
}

TEST(ClearanceKept, TwoGrippersHandedOverFaceToFaceKeepTheChainClearance) {
  const core::SceneFile scene = core::loadSceneFile("bimanual_ur5");
  const core::SceneModel model = core::buildScene(scene.spec);
  const core::ControllerConfig& config = scene.config;
  IndependentDistance independent(model);
  // Both grippers (9 x 6 x 14 cm boxes) pointing down above the central box, their 9 x 14 cm side faces 30 cm
  // apart; the operators bring them together until the targets overlap by 4 cm, then wiggle them against each
  // other, shifted along x and rolled about it (flat faces: with one contact point each would pivot into
  // the clearance).
  const double height = 0.10, x = 0.45, half_width = 0.03;
  auto targets_at = [&](double t) {
    const double gap = std::max(-0.04, 0.30 - 0.12 * t);  // between the faces' targets
    const double phase = t > 3.0 ? std::sin(M_PI * (t - 3.0)) : 0.0;
    std::array<core::ChainTarget, core::kMaxChains> targets{};
    targets[0] = pointingDown({x + 0.03 * phase, 0.5 * gap + half_width, height}, 0.1 * phase);
    targets[1] = pointingDown({x - 0.03 * phase, -0.5 * gap - half_width, height}, -0.1 * phase);
    return targets;
  };
  std::string why;
  const auto start = core::findCollisionFreeIk(model, config, targets_at(0.0), {}, why);
  ASSERT_TRUE(start) << why;
  double chain_min = SceneDistance::kFar, obstacle_min = SceneDistance::kFar;
  int violations = 0, blocked_cycles = 0, max_contacts = 0;
  std::vector<double> cycle_us;
  driveAndMeasure(
      model, config, start->q, 1000, independent, SceneDistance::kBetweenChains,
      [&](int k) { return targets_at(k * config.loopPeriod()); },
      [&](const core::StepOutput& output, const SceneDistance& measured) {
        cycle_us.push_back(output.total_time_us);
        max_contacts = std::max(max_contacts, output.contact_count);
        if (output.chains[0].condition == core::TrackingCondition::kBlocked) ++blocked_cycles;
        chain_min = std::min(chain_min, measured.min_chain_distance);
        if (measured.min_chain_distance < config.chain_clearance - kTolerance) ++violations;
        for (const double d : measured.min_distance) obstacle_min = std::min(obstacle_min, d);
      });
  if (HasFatalFailure()) return;
  EXPECT_EQ(violations, 0) << "closest " << chain_min << " m, chain_clearance " << config.chain_clearance;
  EXPECT_GE(obstacle_min, config.clearance - kTolerance);
  EXPECT_LT(chain_min, config.chain_clearance + 1e-3) << "the grippers never met";
  EXPECT_GT(blocked_cycles, 0) << "each hand should be held by the other";
  std::sort(cycle_us.begin(), cycle_us.end());
  std::printf(
      "hand-over: closest %.5f m (chain_clearance %.3f), cycle median %.1f us, max %.1f us, up to %d contacts\n",
      chain_min, config.chain_clearance, cycle_us[cycle_us.size() / 2], cycle_us.back(), max_contacts);
}

}  // namespace
}  // namespace cdik::reference
