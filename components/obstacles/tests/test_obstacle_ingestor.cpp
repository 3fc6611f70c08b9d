// The ingestor: maps built on the worker, swapped into a loop running at 125 Hz without stalling it, the old
// snapshot freed off the loop thread, rejected maps leaving the previous one in force, and map age / timeout.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/sphere.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/obstacle_ingestor.hpp"
#include "support/octomap_fixtures.hpp"
#include "support/sanitizer.hpp"

namespace cdik::obstacles {
namespace {

using Clock = std::chrono::steady_clock;

MapContext worldContext() {
  MapContext context;
  context.frames["world"] = Eigen::Isometry3d::Identity();
  return context;
}

OctomapMessage blockAt(const Eigen::Vector3d& min, double size, double resolution = 0.04) {
  octomap::OcTree tree(resolution);
  testing::fillBox(tree, min, min + Eigen::Vector3d::Constant(size));
  return testing::binaryMessage(tree);
}

int hitsAt(const core::DynamicObstacleSource& source, const Eigen::Vector3d& p, double max_distance) {
  const fcl::Sphered ball(0.02);
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = p;
  std::array<core::ObstacleHit, 4> hits;
  double nearest = 0.0;
  return source.closestObstacles(ball, X, p, 0.02, max_distance, hits.data(), 4, nearest);
}

TEST(ObstacleIngestor, StartsWithTheStaticMapsAndAddsTheDynamicOne) {
  MapLayer fixed;
  fixed.field = buildObstacleMap(blockAt({1.0, 0.0, 0.0}, 0.2), {}, worldContext()).field;
  fixed.is_static = true;
  ObstacleIngestor ingestor(worldContext(), IngestorOptions{}, {fixed});
  LoopObstacles view = ingestor.acquire(Clock::now(), 1.0);
  ASSERT_NE(view.source, nullptr);
  EXPECT_EQ(view.sequence, 0u);
  EXPECT_FALSE(view.hold);
  EXPECT_EQ(hitsAt(*view.source, {0.95, 0.1, 0.1}, 0.1), 1);
  EXPECT_EQ(hitsAt(*view.source, {-0.95, 0.1, 0.1}, 0.1), 0);

  ingestor.submit(blockAt({-1.2, 0.0, 0.0}, 0.2));
  ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
  view = ingestor.acquire(Clock::now(), 1.0);
  EXPECT_TRUE(view.swapped);
  EXPECT_EQ(view.sequence, 1u);
  EXPECT_EQ(hitsAt(*view.source, {0.95, 0.1, 0.1}, 0.1), 1) << "the static map stays";
  EXPECT_EQ(hitsAt(*view.source, {-0.95, 0.1, 0.1}, 0.1), 1);
}

TEST(ObstacleIngestor, RejectedMapsLeaveThePreviousInForce) {
  std::vector<IngestEvent> events;
  std::mutex events_mutex;
  IngestorOptions options;
  options.on_event = [&](const IngestEvent& event) {
    std::lock_guard<std::mutex> lock(events_mutex);
    events.push_back(event);
  };
  ObstacleIngestor ingestor(worldContext(), options);
  OctomapMessage good = blockAt({0.5, 0.0, 0.0}, 0.2);
  good.source = "/octomap_binary";
  ingestor.submit(std::move(good));
  ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
  OctomapMessage bad = blockAt({-0.5, 0.0, 0.0}, 0.2);
  bad.data.pop_back();
  bad.source = "/octomap_full";
  ingestor.submit(std::move(bad));
  ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
  OctomapMessage elsewhere = blockAt({-0.5, 0.0, 0.0}, 0.2);
  elsewhere.frame_id = "map";
  ingestor.submit(std::move(elsewhere));
  ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
  const LoopObstacles view = ingestor.acquire(Clock::now(), 1.0);
  EXPECT_EQ(view.sequence, 1u);
  EXPECT_EQ(hitsAt(*view.source, {0.45, 0.1, 0.1}, 0.1), 1);
  EXPECT_EQ(hitsAt(*view.source, {-0.55, 0.1, 0.1}, 0.1), 0);
  const IngestorStatus status = ingestor.status();
  EXPECT_EQ(status.accepted, 1u);
  EXPECT_EQ(status.rejected, 2u);
  EXPECT_NE(status.last_rejection.find("frame 'map'"), std::string::npos);
  std::lock_guard<std::mutex> lock(events_mutex);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(events[0].accepted);
  EXPECT_NE(events[1].reason.find("ends before the tree is complete"), std::string::npos);
  // Each event names its own message's source (the node reports a refusal under the topic it came on).
  EXPECT_EQ(events[0].source, "/octomap_binary");
  EXPECT_EQ(events[1].source, "/octomap_full");
  EXPECT_EQ(events[2].source, "");
}

TEST(ObstacleIngestor, StaleMapsAreFlaggedAndHeldByPolicy) {
  for (const StaleMapPolicy policy : {StaleMapPolicy::kHold, StaleMapPolicy::kKeepUsing}) {
    IngestorOptions options;
    options.stale_policy = policy;
    options.hold_until_first_map = true;
    ObstacleIngestor ingestor(worldContext(), options);
    EXPECT_TRUE(ingestor.acquire(Clock::now(), 0.5).hold) << "no map yet";
    OctomapMessage message = blockAt({0.5, 0.0, 0.0}, 0.2);
    const Clock::time_point received = Clock::now();
    message.received = received;
    ingestor.submit(std::move(message));
    ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
    LoopObstacles fresh = ingestor.acquire(received + std::chrono::milliseconds(100), 0.5);
    EXPECT_NEAR(fresh.map_age, 0.1, 1e-9);
    EXPECT_FALSE(fresh.stale);
    EXPECT_FALSE(fresh.hold);
    const LoopObstacles old = ingestor.acquire(received + std::chrono::milliseconds(600), 0.5);
    EXPECT_TRUE(old.stale);
    EXPECT_EQ(old.hold, policy == StaleMapPolicy::kHold);
    EXPECT_FALSE(ingestor.acquire(received + std::chrono::seconds(60), 0.0).stale) << "timeout 0: never stale";
  }
}

TEST(ObstacleIngestor, MapsSwapUnderARunningLoop) {
  const core::SceneFile scene = core::loadSceneFile("ur10e_box");
  const core::SceneModel model = core::buildScene(scene.spec);
  MapContext context;
  context.frames = sceneFrameTable(scene, model);
  context.crop_S = robotReachSpheres(model, 0.1);
  ObstacleIngestor ingestor(context, IngestorOptions{});
  std::atomic<bool> running{true};
  std::atomic<long> cycles{0};
  std::atomic<long> swaps{0};
  std::atomic<long> overruns{0};
  std::atomic<std::uint64_t> last_sequence{0};
  std::atomic<bool> sequence_went_back{false};
  std::atomic<double> worst_acquire_us{0.0};
  std::thread loop([&] {
    core::Workspace workspace(model);
    core::StepInput input;
    core::StepOutput output;
    input.q = model.chains[0].default_posture;
    input.qd = core::SceneVector::Zero(model.total_dof);
    const auto period = std::chrono::microseconds(8000);
    Clock::time_point next = Clock::now();
    while (running.load()) {
      const Clock::time_point start = Clock::now();
      const LoopObstacles view = ingestor.acquire(start, scene.config.obstacle_timeout);
      const double acquire_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
      if (acquire_us > worst_acquire_us.load()) worst_acquire_us = acquire_us;
      if (view.swapped) ++swaps;
      if (view.sequence < last_sequence.load()) sequence_went_back = true;
      last_sequence = view.sequence;
      input.dynamic_obstacles = view.source;
      input.hold = view.hold;
      core::step(model, scene.config, workspace, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
      if (Clock::now() - start > period) ++overruns;
      ++cycles;
      next += period;
      std::this_thread::sleep_until(next);
    }
  });
  // Maps at 20 Hz for 2 s, alternating where the block is; every fifth one broken.
  for (int i = 0; i < 40; ++i) {
    OctomapMessage message = blockAt({i % 2 ? 0.3 : -0.5, -0.3, 0.2}, 0.16);
    if (i % 5 == 4) message.id = "CountingOcTree";
    ingestor.submit(std::move(message));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  running = false;
  loop.join();
  const IngestorStatus status = ingestor.status();
  EXPECT_EQ(status.rejected, 8u);
  EXPECT_EQ(status.submitted, 40u);
  EXPECT_GE(status.accepted, 25u);
  EXPECT_LE(status.accepted + status.rejected, 40u);
  EXPECT_GE(swaps.load(), 20) << "most accepted maps reach the loop";
  EXPECT_EQ(last_sequence.load(), status.accepted) << "the newest map is the one in use";
  EXPECT_FALSE(sequence_went_back.load());
#ifndef CDIK_UNDER_SANITIZER
  // No cycle over the period, and two atomic exchanges per acquire (the margin is for preemption). Not under a
  // sanitizer: its instrumentation on a loaded 2-core host made one acquire 2 ms, and one cycle of 264 overrun
  // the 8 ms period (fresh-clone ASan runs), which says nothing about the code; the plain build keeps both.
  EXPECT_EQ(overruns.load(), 0);
  EXPECT_LT(worst_acquire_us.load(), 500.0);
#endif
  std::printf("worst acquire %.1f us over %ld cycles\n", worst_acquire_us.load(), cycles.load());
  EXPECT_GT(cycles.load(), 200);
}

}  // namespace
}  // namespace cdik::obstacles
