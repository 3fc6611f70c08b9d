// Proves that step() does not touch the heap after construction: every malloc/calloc/realloc (operator new
// goes through malloc) of the process is counted while 10,000 cycles run, the distance kernel's convex and
// mesh (BVH) queries included.
// A separate executable, because replacing malloc must not affect the other tests. Skipped under ASan,
// which owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/mesh_io.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define CDIK_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CDIK_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef CDIK_COUNT_ALLOCATIONS
#define CDIK_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

#if CDIK_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);

void* malloc(size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
}
#endif

namespace cdik::core {
namespace {

/// What the counted cycles exercised.
struct Exercised {
  long contact_cycles = 0;
  long mesh_feature_cycles = 0;    ///< with a further feature of a mesh obstacle (Contact::feature > probes)
  long chain_manifold_cycles = 0;  ///< with a manifold point of a pair between chains
  long box_row_cycles = 0;         ///< whose safety projection had rows for joints' acceleration boxes
  long limit_push_cycles = 0;      ///< whose constrained dynamics had a joint-limit row pushing back
};

/// Runs `cycles` cycles of a scene along a target path; returns the heap allocations counted during them.
long allocationsOver(const SceneModel& model, const ControllerConfig& config, const SceneVector& q0,
                     const std::vector<std::array<ChainTarget, kMaxChains>>& path, int cycles, Exercised& exercised) {
  Workspace ws(model);
  StepInput input;
  StepOutput output;
  input.q = q0;
  input.qd = SceneVector::Zero(model.total_dof);
  // Warm-up outside the count: first-use allocations inside FCL's result vectors are part of construction.
  for (int k = 0; k < 100; ++k) {
    input.targets = path[static_cast<std::size_t>(k) % path.size()];
    step(model, config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
  }
  exercised = Exercised{};
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < cycles; ++k) {
    input.targets = path[static_cast<std::size_t>(k) % path.size()];
    step(model, config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    if (output.contact_count > 0) ++exercised.contact_cycles;
    bool mesh_feature = false, chain_manifold = false;
    for (int i = 0; i < ws.contact_count; ++i) {
      const Contact& contact = ws.contacts[static_cast<std::size_t>(i)];
      mesh_feature = mesh_feature || contact.feature > kManifoldProbes;
      chain_manifold = chain_manifold || (contact.feature > 0 && contact.body_b >= 0 &&
                                          model.robot_bodies[static_cast<std::size_t>(contact.body_a)].chain !=
                                              model.robot_bodies[static_cast<std::size_t>(contact.body_b)].chain);
    }
    exercised.mesh_feature_cycles += mesh_feature ? 1 : 0;
    exercised.chain_manifold_cycles += chain_manifold ? 1 : 0;
    exercised.box_row_cycles += ws.box_rows > 0 ? 1 : 0;
    bool limit_push = false;
    for (int r = 0; r < ws.limit_row_count; ++r) limit_push = limit_push || ws.lambda[ws.contact_count + r] > 0.0;
    exercised.limit_push_cycles += limit_push ? 1 : 0;
  }
  g_counting = false;
  return g_allocations.load();
}

/// The tool pressing on the front face of ur10e_box's box and sliding along it; the box as given, or as a
/// triangle mesh (non-convex path: the kernel walks its BVH).
void expectNoAllocationPressingOnTheBox(bool box_as_mesh) {
  SceneFile scene = loadSceneFile("ur10e_box");
  if (box_as_mesh) {
    TriangleMesh box;
    const Eigen::Vector3d half(0.18, 0.12, 0.18);
    for (int i = 0; i < 8; ++i) {
      box.vertices.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                (i & 4) ? half.z() : -half.z());
    }
    box.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                     {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    const std::string path = (std::filesystem::temp_directory_path() / "cdik_alloc_box_mesh.stl").string();
    writeBinaryStl(path, box);
    for (ObstacleSpec& obstacle : scene.spec.obstacles) {
      if (obstacle.name != "box") continue;
      obstacle.shape = ShapeSpec{};
      obstacle.shape.type = ShapeSpec::Type::kMesh;
      obstacle.shape.mesh_uri = path;
    }
  }
  const SceneModel model = buildScene(scene.spec);
  // The tool presses on the front face of the box and slides along it: contacts in most cycles.
  std::vector<std::array<ChainTarget, kMaxChains>> path;
  for (int k = 0; k < 1000; ++k) {
    std::array<ChainTarget, kMaxChains> targets{};
    targets[0].valid = true;
    targets[0].X_ST.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    targets[0].X_ST.translation() = Eigen::Vector3d(0.12 * std::sin(2 * M_PI * k / 1000.0), -0.675, 0.05);
    path.push_back(targets);
  }
  std::string why;
  const auto start = findCollisionFreeIk(model, scene.config, path.front(), {}, why);
  ASSERT_TRUE(start) << why;
  Exercised exercised;
  const long allocations = allocationsOver(model, scene.config, start->q, path, 10000, exercised);
  EXPECT_GT(exercised.contact_cycles, 9000) << "the test must exercise the contact path";
  if (box_as_mesh) {
    EXPECT_GT(exercised.mesh_feature_cycles, 0) << "... and a mesh's further features";
  }
  EXPECT_EQ(allocations, 0) << "step() allocated " << allocations << " times in 10,000 cycles";
  if (box_as_mesh) return;
  // At a fifth of the acceleration limits the safety projection also has rows for joints' boxes (and, where
  // the contacts ask more, solves again within the velocity limits alone).
  ControllerConfig slow = scene.config;
  slow.acceleration_scaling = 0.2;
  const long slow_allocations = allocationsOver(model, slow, start->q, path, 10000, exercised);
  EXPECT_GT(exercised.box_row_cycles, 0) << "the test must exercise the projection's joint rows";
  EXPECT_EQ(slow_allocations, 0) << "step() allocated " << slow_allocations << " times in 10,000 cycles";
  // The shoulder pan limited to 3 cm of the slide: joint-limit rows that push back, with their proximal passes.
  SceneModel limited = model;
  limited.chains[0].joints[0].position_min = start->q[0] - 0.05;
  limited.chains[0].joints[0].position_max = start->q[0] + 0.05;
  const long limited_allocations = allocationsOver(limited, scene.config, start->q, path, 10000, exercised);
  EXPECT_GT(exercised.limit_push_cycles, 0) << "the test must exercise the limit rows";
  EXPECT_EQ(limited_allocations, 0) << "step() allocated " << limited_allocations << " times in 10,000 cycles";
}

TEST(StepAllocations, NoHeapAllocationOver10000CyclesWithContacts) {
  if (!CDIK_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is disabled under AddressSanitizer";
  expectNoAllocationPressingOnTheBox(false);
}

TEST(StepAllocations, NoHeapAllocationAgainstATriangleMesh) {
  if (!CDIK_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is disabled under AddressSanitizer";
  expectNoAllocationPressingOnTheBox(true);
}

TEST(StepAllocations, NoHeapAllocationInTheBimanualScene) {
  if (!CDIK_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is disabled under AddressSanitizer";
  const SceneFile scene = loadSceneFile("bimanual_ur5");
  const SceneModel model = buildScene(scene.spec);
  SceneVector q0(model.total_dof);
  for (const ChainModel& chain : model.chains) q0.segment(chain.dof_offset, chain.dof()) = chain.default_posture;
  Workspace ws(model);
  sceneMinimumDistance(model, ws, q0, 0.0);
  const Eigen::Vector3d centre(0.55, 0.0, -0.10);
  std::vector<std::array<ChainTarget, kMaxChains>> path;
  for (int k = 0; k < 1000; ++k) {
    const double phase = 0.5 - 0.5 * std::cos(2.0 * M_PI * k / 1000.0);
    std::array<ChainTarget, kMaxChains> targets{};
    for (std::size_t c = 0; c < 2; ++c) {
      targets[c].valid = true;
      targets[c].X_ST = ws.kinematics[c].X_ST;
      targets[c].X_ST.translation() += phase * (centre - ws.kinematics[c].X_ST.translation());
    }
    path.push_back(targets);
  }
  Exercised exercised;
  const long allocations = allocationsOver(model, scene.config, q0, path, 10000, exercised);
  EXPECT_GT(exercised.contact_cycles, 1000);
  EXPECT_GT(exercised.chain_manifold_cycles, 100) << "the hands meet: manifold points between the chains";
  EXPECT_EQ(allocations, 0);
}

TEST(StepAllocations, NoHeapAllocationTowardsATargetOutOfReach) {
  // The honest edges' paths: a target 10 m away for 2 s (the reach clamp, the slowdown near the stretched
  // posture and its probe, the out-of-reach report), then the default tool pose for 2 s, over and over.
  if (!CDIK_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is disabled under AddressSanitizer";
  const SceneFile scene = loadSceneFile("ur10e_box");
  const SceneModel model = buildScene(scene.spec);
  const SceneVector q0 = model.chains[0].default_posture;
  Workspace ws(model);
  sceneMinimumDistance(model, ws, q0, 0.0);
  std::vector<std::array<ChainTarget, kMaxChains>> path;
  for (int k = 0; k < 500; ++k) {
    std::array<ChainTarget, kMaxChains> targets{};
    targets[0].valid = true;
    targets[0].X_ST = ws.kinematics[0].X_ST;
    if (k < 250) targets[0].X_ST.translation() = Eigen::Vector3d(10.0, 0.0, 0.5);
    path.push_back(targets);
  }
  Exercised exercised;
  const long allocations = allocationsOver(model, scene.config, q0, path, 10000, exercised);
  EXPECT_EQ(allocations, 0) << "step() allocated " << allocations << " times in 10,000 cycles";
}

}  // namespace
}  // namespace cdik::core
