// The loop side allocates nothing: closestObstacles on every kind of map and pose, and the ingestor's
// acquire() with swaps. Heap allocations are counted by replacing malloc (glibc's __libc_* underneath) and the
// global operator new, which is why this is its own executable. Skipped under sanitizers (they own malloc).
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/obstacle_ingestor.hpp"
#include "support/query_fixtures.hpp"
#include "support/sanitizer.hpp"

#ifndef CDIK_UNDER_SANITIZER
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};
void note() {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  note();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) {
  __libc_free(pointer);
}
}

void* operator new(std::size_t size) {
  note();
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return operator new(size, std::nothrow);
}
void operator delete(void* p) noexcept {
  __libc_free(p);
}
void operator delete[](void* p) noexcept {
  __libc_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  __libc_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  __libc_free(p);
}
#endif

namespace cdik::obstacles {
namespace {

/// Counts the heap allocations of `work` on this thread.
template <class Work>
long allocationsOf(Work&& work) {
#ifdef CDIK_UNDER_SANITIZER
  work();
  return -1;
#else
  g_allocations = 0;
  t_counting = true;
  work();
  t_counting = false;
  return g_allocations.load();
#endif
}

class AllocationFree : public ::testing::Test {
 protected:
  void SetUp() override {
#ifdef CDIK_UNDER_SANITIZER
    GTEST_SKIP() << "allocation counting is off under sanitizers";
#endif
    // The counter itself must see allocations: a std::vector growing is one.
    ASSERT_GT(allocationsOf([] {
                std::vector<int> v(100);
                (void)v;
              }),
              0);
  }
};

std::shared_ptr<const BoxField> mixedField() {
  octomap::OcTree tree(0.04);
  testing::fillBox(tree, {-0.6, 0.4, -0.4}, {0.6, 0.44, 0.6});
  testing::fillBox(tree, {0.16, -0.48, -0.32}, {0.48, -0.16, 0.0});
  for (int i = 0; i < 60; ++i) tree.updateNode(octomap::point3d(-0.3f + 0.01f * i, 0.1f, 0.3f + 0.005f * i), true);
  Eigen::Isometry3d X_SM = Eigen::Isometry3d::Identity();
  X_SM.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return testing::fieldOf(tree, X_SM);
}

TEST_F(AllocationFree, ClosestObstaclesOnEveryKindOfPose) {
  const ObstacleSnapshot snapshot = testing::snapshotOf(mixedField());
  const auto hull = testing::linkHull(0.3, 0.05);
  const fcl::Sphered ball(0.05);
  const fcl::Boxd box(0.1, 0.05, 0.2);
  const std::array<const fcl::CollisionGeometryd*, 3> shapes = {hull.get(), &ball, &box};
  std::array<core::ObstacleHit, 4> hits;
  int with_hits = 0;
  int penetrating = 0;
  const long allocations = allocationsOf([&] {
    for (int k = 0; k < 3000; ++k) {
      fcl::Transform3d X_SG = fcl::Transform3d::Identity();
      X_SG.linear() = Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
      X_SG.translation() = Eigen::Vector3d(-0.7 + 0.0005 * k, 0.35 - 0.0003 * k, -0.2 + 0.0002 * k);
      double nearest = 0.0;
      const int count = snapshot.closestObstacles(*shapes[static_cast<std::size_t>(k % 3)], X_SG, X_SG.translation(),
                                                  0.2, 0.03, hits.data(), 4, nearest);
      with_hits += count > 0 ? 1 : 0;
      penetrating += nearest < 0.0 ? 1 : 0;
    }
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(with_hits, 100);
  EXPECT_GT(penetrating, 10);
}

TEST_F(AllocationFree, AcquireAndSwap) {
  MapContext context;
  context.frames["world"] = Eigen::Isometry3d::Identity();
  ObstacleIngestor ingestor(context, IngestorOptions{});
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.0, 0.0, 0.0}, {0.2, 0.2, 0.2});
  int swaps = 0;
  for (int i = 0; i < 20; ++i) {
    ingestor.submit(testing::binaryMessage(tree));
    ASSERT_TRUE(ingestor.waitUntilIdle(std::chrono::seconds(5)));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the worker frees the retired snapshot
    const long allocations = allocationsOf([&] {
      const LoopObstacles view = ingestor.acquire(std::chrono::steady_clock::now(), 1.0);
      swaps += view.swapped ? 1 : 0;
    });
    EXPECT_EQ(allocations, 0);
  }
  EXPECT_EQ(swaps, 20);
}

TEST_F(AllocationFree, StepWithTheMapNearTheRobot) {
  const core::SceneFile scene = core::loadSceneFile("ur10e_box");
  const core::SceneModel model = core::buildScene(scene.spec);
  octomap::OcTree tree(0.04);
  testing::fillBox(tree, {0.5, -0.4, -0.3}, {1.2, 0.4, -0.2});  // a shelf under the tool's sweep
  MapContext context;
  context.frames = sceneFrameTable(scene, model);
  const MapBuildResult built = buildObstacleMap(testing::binaryMessage(tree), {}, context);
  ASSERT_TRUE(built.field) << built.error;
  const ObstacleSnapshot snapshot = testing::snapshotOf(built.field);
  core::Workspace workspace(model);
  core::StepInput input;
  core::StepOutput output;
  input.q = model.chains[0].default_posture;
  input.qd = core::SceneVector::Zero(model.total_dof);
  input.dynamic_obstacles = &snapshot;
  core::step(model, scene.config, workspace, input, output);  // locates the tool
  const Eigen::Isometry3d start = output.X_ST_command[0];
  int contacts = 0;
  const long allocations = allocationsOf([&] {
    for (int k = 0; k < 500; ++k) {
      input.targets[0].valid = true;
      input.targets[0].X_ST = start;
      input.targets[0].X_ST.translation() += Eigen::Vector3d(0.3, 0.0, -0.5) * std::min(1.0, k / 250.0);
      core::step(model, scene.config, workspace, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
      contacts += workspace.contact_count;
    }
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(contacts, 0) << "the sweep should reach the shelf";
  RecordProperty("contacts", contacts);
}

}  // namespace
}  // namespace cdik::obstacles
