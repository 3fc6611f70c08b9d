// The report's baselines (baselines.hpp), judged by cdik_reference: plain CLIK drives the tool into the box, the
// velocity damper stops it at the clearance, and without any pair the damper is plain CLIK to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/reference/independent_distance.hpp"
#include "cdik/tools/baselines.hpp"
#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/tracker.hpp"

namespace cdik::tools {
namespace {

/// The circumnavigation's start pose (on the box's +y face, tool z into it) moved out by 5 cm for 1 s, then in
/// to 3 cm inside the box over 2 s, held there 1 s.
std::vector<PoseSample> pushIntoTheBox() {
  const Eigen::Isometry3d X_ST_face = makeCircumnavigation({}).front().X_ST;
  std::vector<PoseSample> samples;
  for (int k = 0; k <= 500; ++k) {
    const double t = k / 125.0;
    const double s = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
    PoseSample sample;
    sample.t = t;
    sample.chain = "arm";
    sample.X_ST = X_ST_face;
    sample.X_ST.translation().y() += 0.05 - 0.08 * s;
    samples.push_back(sample);
  }
  return samples;
}

struct TrackedRun {
  double min_distance = std::numeric_limits<double>::infinity();  ///< independent, m
  double final_distance = 0.0;
  double max_cds_us = 0.0;
  std::vector<core::SceneVector> q_commands;
};

TrackedRun track(const core::SceneModel& model, const core::ControllerConfig& config, Method method,
                 const std::vector<PoseSample>& samples) {
  TrackerOptions options;
  options.method = method;
  reference::IndependentDistance independent(model);
  TrackedRun run;
  runTracker(model, config, samples, options, [&](const TrackedRow& row) {
    const double d = independent.at(row.output->q_command).min_distance[0];
    run.min_distance = std::min(run.min_distance, d);
    run.final_distance = d;
    run.max_cds_us = std::max(run.max_cds_us, row.output->cds_time_us);
    run.q_commands.push_back(row.output->q_command);
  });
  return run;
}

TEST(Baselines, MethodNamesRoundTrip) {
  for (const Method method : {Method::kCdik, Method::kClik, Method::kVelocityDamper, Method::kVelocityDamperJoint}) {
    EXPECT_EQ(parseMethod(toString(method)), method);
  }
  EXPECT_THROW(parseMethod("collision-ik"), std::invalid_argument);
}

TEST(Baselines, PlainClikEntersTheBoxTheDamperStopsAtTheClearance) {
  const core::SceneFile scene = core::loadSceneFile("ur10e_box");
  const core::SceneModel model = core::buildScene(scene.spec);
  const auto samples = pushIntoTheBox();
  const TrackedRun clik = track(model, scene.config, Method::kClik, samples);
  EXPECT_LT(clik.final_distance, 1e-4) << "plain CLIK has no collision handling: the tool follows into the box";
  EXPECT_EQ(clik.max_cds_us, 0.0);
  const double clearance = scene.config.clearance;
  for (const Method method : {Method::kVelocityDamper, Method::kVelocityDamperJoint}) {
    const TrackedRun damper = track(model, scene.config, method, samples);
    EXPECT_GE(damper.min_distance, clearance - 3e-4) << toString(method);
    // At rest against the box: the allowed approach decays to 0 at the clearance.
    EXPECT_LT(damper.final_distance, clearance + 1e-3) << toString(method);
    EXPECT_GT(damper.max_cds_us, 0.0) << toString(method);
  }
  const TrackedRun cdik = track(model, scene.config, Method::kCdik, samples);
  EXPECT_GE(cdik.min_distance, clearance - 3e-4);
}

TEST(Baselines, WithoutPairsTheDamperIsPlainClik) {
  core::SceneFile scene = core::loadSceneFile("ur10e_box");
  scene.spec.obstacles.clear();
  scene.spec.self_collision = false;
  const core::SceneModel model = core::buildScene(scene.spec);
  ASSERT_TRUE(model.pairs.empty());
  const auto samples = pushIntoTheBox();  // the box is gone: a free move
  const TrackedRun clik = track(model, scene.config, Method::kClik, samples);
  for (const Method method : {Method::kVelocityDamper, Method::kVelocityDamperJoint}) {
    const TrackedRun damper = track(model, scene.config, method, samples);
    ASSERT_EQ(clik.q_commands.size(), damper.q_commands.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < clik.q_commands.size(); ++k) {
      worst = std::max(worst, (clik.q_commands[k] - damper.q_commands[k]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-12) << toString(method);
  }
}

}  // namespace
}  // namespace cdik::tools
