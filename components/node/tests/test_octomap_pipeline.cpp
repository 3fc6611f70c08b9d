// OctomapPipeline (the obstacle seam over components/obstacles) and the start-up settle, on the embedded
// ur10e_box scene, without DDS: maps go in as the map intake hands them over, the loop takes them at cycle
// boundaries, refusals reach the RejectionReporter with their reason, staleness is reported, static maps load.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "cdik/node/node_config.hpp"
#include "cdik/node/octomap_pipeline.hpp"
#include "cdik/node/startup_settle.hpp"
#include "loop_test_support.hpp"
#include "map_sample_support.hpp"
#include "support/octomap_fixtures.hpp"

namespace cdik::node {
namespace {

using testing::LoopFixture;
using testing::ur10eBox;

class RecordingReporter final : public RejectionReporter {
 public:
  void reportRejection(const std::string& input, const std::string& reason) override {
    std::lock_guard<std::mutex> lock(mutex);
    seen.push_back(input + ": " + reason);
  }
  std::vector<std::string> all() {
    std::lock_guard<std::mutex> lock(mutex);
    return seen;
  }
  std::mutex mutex;
  std::vector<std::string> seen;
};

// A 4 cm slab in front of the box's +y face, across the first part of the circumnavigation (the tool moves up
// that face from z = -0.18 m): the path runs through it.
const Eigen::Vector3d kSlabMin(0.06, -0.68, -0.10);
const Eigen::Vector3d kSlabMax(0.24, -0.64, 0.02);

obstacles::OctomapMessage slabMessage(const std::string& frame = "world") {
  octomap::OcTree tree(0.02);
  obstacles::testing::fillBox(tree, kSlabMin, kSlabMax);
  return obstacles::testing::binaryMessage(tree, frame);
}

struct PipelineFixture {
  RecordingReporter reporter;
  OctomapPipeline pipeline{ObstaclePipelineContext{&ur10eBox().scene, &ur10eBox().model, &reporter}, {}};

  /// Submits and waits until the worker has handled it.
  void submit(const obstacles::OctomapMessage& message, std::int64_t received_ns, std::int64_t stamp_ns = 0,
              const std::string& topic = "/octomap_binary") {
    pipeline.submit(testing::mapSampleOf(message, received_ns, stamp_ns, topic));
    ASSERT_TRUE(pipeline.ingestor().waitUntilIdle(std::chrono::seconds(10)));
  }
};

TEST(OctomapPipeline, AMapIsInUseAtTheNextCycleBoundaryWithItsAgeAndStamp) {
  PipelineFixture f;
  const std::int64_t t0 = 1'000'000'000'000LL;
  EXPECT_EQ(f.pipeline.acquire(t0, 1.0).version, 0u);
  EXPECT_EQ(f.pipeline.acquire(t0, 1.0).map_age_s, -1.0);
  f.submit(slabMessage(), t0, 123456789);
  const ObstacleView view = f.pipeline.acquire(t0 + 250'000'000, 1.0);
  EXPECT_EQ(view.version, 1u);
  EXPECT_NEAR(view.map_age_s, 0.25, 1e-9);
  EXPECT_EQ(view.stamp_ns, 123456789);
  EXPECT_FALSE(view.stale);
  ASSERT_NE(view.source, nullptr);
  EXPECT_TRUE(f.reporter.all().empty());
}

TEST(OctomapPipeline, BadMapsAreReportedWithTheirReasonAndThePreviousMapStays) {
  PipelineFixture f;
  const std::int64_t t0 = 1'000'000'000'000LL;
  f.submit(slabMessage(), t0);
  ASSERT_EQ(f.pipeline.acquire(t0, 1.0).version, 1u);

  f.submit(slabMessage("odom"), t0 + 100'000'000);
  obstacles::OctomapMessage truncated = slabMessage();
  truncated.data.resize(truncated.data.size() / 2);
  f.submit(truncated, t0 + 200'000'000);
  obstacles::OctomapMessage wrong_id = slabMessage();
  wrong_id.id = "OcTreeStamped";
  f.submit(wrong_id, t0 + 300'000'000, 0, "/octomap_full");

  const ObstacleView view = f.pipeline.acquire(t0 + 400'000'000, 1.0);
  EXPECT_EQ(view.version, 1u) << "a refused map replaced the map in use";
  EXPECT_NEAR(view.map_age_s, 0.4, 1e-9) << "the age is the first map's";
  const auto seen = f.reporter.all();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_NE(seen[0].find("/octomap_binary: frame 'odom' is not a frame of the scene"), std::string::npos) << seen[0];
  EXPECT_NE(seen[1].find("ends before the tree is complete"), std::string::npos) << seen[1];
  EXPECT_NE(seen[2].find("OcTreeStamped"), std::string::npos) << seen[2];
  EXPECT_EQ(seen[2].rfind("/octomap_full: ", 0), 0u) << "reported under another topic than its own: " << seen[2];
  for (const std::string& text : seen) EXPECT_NE(text.find("the previous map stays in use"), std::string::npos);
  EXPECT_EQ(f.pipeline.ingestor().status().rejected, 3u);
}

TEST(OctomapPipeline, StaleIsReportedAndTheLoopAppliesOnStale) {
  for (const StaleMapPolicy policy : {StaleMapPolicy::kKeep, StaleMapPolicy::kHold}) {
    PipelineFixture f;
    ControlLoop::Settings settings;
    settings.on_stale = policy;
    LoopFixture loop(settings, &f.pipeline);
    const auto& path = ur10eBox().path;
    std::int64_t now = 1'000'000'000'000LL;
    f.submit(slabMessage(), now);
    for (int k = 0; k < 10; ++k, now += 8'000'000) {
      loop.poseArrives(path.front().X_ST, now);
      loop.loop.runCycle(now, CycleTrigger::kTimer, now);
    }
    EXPECT_EQ(loop.snapshot().map_version, 1u);
    EXPECT_FALSE(loop.snapshot().map_stale);
    EXPECT_EQ(loop.snapshot().state, NodeState::kTracking);
    now += 1'500'000'000;  // the map is now older than obstacle_timeout (1 s)
    loop.poseArrives(path.front().X_ST, now);
    loop.loop.runCycle(now, CycleTrigger::kTimer, now);
    EXPECT_TRUE(loop.snapshot().map_stale);
    if (policy == StaleMapPolicy::kHold) {
      EXPECT_EQ(loop.snapshot().state, NodeState::kHolding);
      EXPECT_EQ(loop.snapshot().hold_reason, HoldReason::kMapStale);
    } else {
      EXPECT_EQ(loop.snapshot().state, NodeState::kTracking);
    }
    // A fresh map ends it.
    f.submit(slabMessage(), now);
    now += 8'000'000;
    loop.poseArrives(path.front().X_ST, now);
    loop.loop.runCycle(now, CycleTrigger::kTimer, now);
    EXPECT_EQ(loop.snapshot().map_version, 2u);
    EXPECT_FALSE(loop.snapshot().map_stale);
    EXPECT_EQ(loop.snapshot().state, NodeState::kTracking);
    bool in_use = false;
    bool stale = false;
    bool fresh = false;
    LoopEvent event;
    while (loop.loop.events().pop(event)) {
      in_use = in_use || event.kind == LoopEvent::Kind::kMapInUse;
      stale = stale || event.kind == LoopEvent::Kind::kMapStale;
      fresh = fresh || event.kind == LoopEvent::Kind::kMapFresh;
    }
    EXPECT_TRUE(in_use && stale && fresh);
  }
}

TEST(OctomapPipeline, TheSlabPushesTheToolOutAlongThePath) {
  // The same circumnavigation with and without the map: with it the tool keeps the clearance from the slab.
  constexpr std::size_t kStartTransientCycles = 60;
  auto run = [](ObstacleProvider* provider, PipelineFixture* f) {
    LoopFixture loop({}, provider);
    const auto& path = ur10eBox().path;
    std::int64_t now = 1'000'000'000'000LL;
    if (f != nullptr) f->submit(slabMessage(), now);
    double min_distance = INFINITY;
    double max_error = 0.0;
    for (std::size_t k = 0; k < 700 && k < path.size(); ++k, now += 8'000'000) {
      loop.poseArrives(path[k].X_ST, now);
      loop.loop.runCycle(now, CycleTrigger::kTimer, now);
      // The fixture's start (the IK of the first pose) touches the box: its push-out is the first ~0.4 s.
      if (k >= kStartTransientCycles)
        min_distance = std::min(min_distance, loop.snapshot().chains[0].report.min_distance);
      max_error = std::max(max_error, loop.snapshot().chains[0].position_error_m);
    }
    return std::make_pair(min_distance, max_error);
  };
  const auto without = run(nullptr, nullptr);
  PipelineFixture f;
  const auto with = run(&f.pipeline, &f);
  const double clearance = ur10eBox().scene.config.clearance;
  // 2 cm voxels: the slab's faces lie on the grid, so the map is the slab exactly (tolerance: 0.5 mm, as the
  // paper-figure acceptance allows 0.3 mm on primitives).
  EXPECT_GE(with.first, clearance - 5e-4);
  EXPECT_GT(with.second, without.second + 0.02) << "the 4 cm slab did not push the tool out";
}

TEST(OctomapPipeline, StaticMapsOfTheSceneFileLoadAtStartUp) {
  const auto dir = std::filesystem::temp_directory_path() / ("cdik_node_static_maps_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  octomap::OcTree tree(0.02);
  obstacles::testing::fillBox(tree, kSlabMin, kSlabMax);
  ASSERT_TRUE(tree.writeBinary((dir / "slab.bt").string()));
  {
    std::ofstream out(dir / "scene.yaml");
    out << core::embeddedSceneYaml("ur10e_box") << "\noctomaps:\n  - file: slab.bt\n    frame: world\n";
  }
  const core::SceneFile scene = core::loadSceneFile((dir / "scene.yaml").string());
  const core::SceneModel model = core::buildScene(scene.spec);
  RecordingReporter reporter;
  OctomapPipeline pipeline(ObstaclePipelineContext{&scene, &model, &reporter}, {});
  EXPECT_EQ(pipeline.staticMapCount(), 1u);
  const ObstacleView view = pipeline.acquire(1'000'000'000, 1.0);
  EXPECT_EQ(view.version, 0u) << "static maps are no dynamic map";
  EXPECT_FALSE(view.stale);
  ASSERT_NE(view.source, nullptr);
  // The settle sees it: the start state keeps the clearance from the slab.
  std::array<core::ChainTarget, core::kMaxChains> targets{};
  targets[0] = {ur10eBox().path.front().X_ST, true};
  const SettleResult settled =
      settleStartState(model, scene.config, ur10eBox().q_start, targets, view.source, 5e-5, 1250);
  EXPECT_GE(settled.min_distance, scene.config.clearance - 5e-4);

  {
    std::ofstream out(dir / "bad.yaml");
    out << core::embeddedSceneYaml("ur10e_box") << "\noctomaps:\n  - file: missing.bt\n";
  }
  const core::SceneFile bad = core::loadSceneFile((dir / "bad.yaml").string());
  try {
    OctomapPipeline failing(ObstaclePipelineContext{&bad, &model, &reporter}, {});
    ADD_FAILURE() << "a missing static map was accepted";
  } catch (const NodeConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("missing.bt"), std::string::npos) << error.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(StartupSettle, TheIkStartOnTheBoxSurfaceIsPushedOutToTheClearanceAtRest) {
  // The IK start of the circumnavigation's first pose has the tool's last link on the box (the demo's 2.65 mm).
  const auto& box = ur10eBox();
  core::Workspace workspace(box.model);
  const double before = core::sceneMinimumDistance(box.model, workspace, box.q_start, 1.0);
  ASSERT_LT(before, box.scene.config.clearance - 0.001) << "the fixture's start no longer needs settling";
  std::array<core::ChainTarget, core::kMaxChains> targets{};
  targets[0] = {box.path.front().X_ST, true};
  const SettleResult settled = settleStartState(box.model, box.scene.config, box.q_start, targets, nullptr);
  EXPECT_TRUE(settled.settled);
  EXPECT_GE(settled.min_distance, box.scene.config.clearance - 1e-4);
  EXPECT_LT(settled.max_speed, 1e-3);
  const double after = core::sceneMinimumDistance(box.model, workspace, settled.q, 1.0);
  EXPECT_GE(after, box.scene.config.clearance - 1e-4);
}

}  // namespace
}  // namespace cdik::node
