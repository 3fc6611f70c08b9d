// Figures of issue 4 on the real map (geb079, 0.08 m, 208,844-byte binary payload) around the ur10e_box robot:
//   Geb079PayloadToSnapshot  the worker's work per message: decode + crop + merge + tree (target median <= 10 ms)
//   OctomapReadBinaryData    octomap's own reader of the same payload, for comparison
//   CircumnavigationNextToGeb079  step() on the paper's task with the map's voxels around the robot as dynamic
//                            obstacles (target median <= 80 us, p99 <= 200 us); ...WithoutMap for comparison
//   SweepNextToGeb079        a harder case: the tool sweeps a circle through the voxels (contacts every cycle)
//   SwapsAt10HzUnderTheLoop  a 125 Hz loop thread for 10 s while maps arrive at 10 Hz: no cycle past its period
//   MemoryOver1000Swaps      resident and heap bytes after 100 and after 1,000 swaps (flat)
// Skips (prints a note and runs nothing) when ../shared is absent.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/obstacle_ingestor.hpp"
#include "cdik/obstacles/static_octomaps.hpp"
#include "support/octomap_fixtures.hpp"
#ifdef CDIK_HAVE_TOOLS
#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/tracker.hpp"
#endif

namespace {

using namespace cdik;
using Clock = std::chrono::steady_clock;

struct World {
  core::SceneFile scene;
  core::SceneModel model;
  obstacles::MapContext context;
  obstacles::OctomapMessage geb079;
};

const World& world() {
  static const World w = [] {
    World made{core::loadSceneFile("ur10e_box"), {}, {}, {}};
    made.model = core::buildScene(made.scene.spec);
    made.context.frames = obstacles::sceneFrameTable(made.scene, made.model);
    made.context.crop_S = obstacles::robotReachSpheres(made.model, 0.1);
    made.geb079 = obstacles::readOctomapFile(obstacles::testing::geb079Path()->string());
    made.geb079.frame_id = made.scene.scene_frame;
    made.geb079.origin_position_F = obstacles::testing::geb079Placement().translation();
    return made;
  }();
  return w;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1))];
}

void reportSpread(benchmark::State& state, const std::vector<double>& values, const std::string& unit) {
  state.counters["p50_" + unit] = percentile(values, 0.5);
  state.counters["p99_" + unit] = percentile(values, 0.99);
  state.counters["max_" + unit] = percentile(values, 1.0);
}

void Geb079PayloadToSnapshot(benchmark::State& state) {
  const World& w = world();
  std::vector<double> ms;
  obstacles::MapBuildStats stats;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    obstacles::MapBuildResult built = obstacles::buildObstacleMap(w.geb079, {}, w.context);
    obstacles::MapLayer layer;
    layer.field = std::move(built.field);
    auto snapshot = std::make_unique<obstacles::ObstacleSnapshot>(std::vector<obstacles::MapLayer>{layer},
                                                                  obstacles::HitSelection{});
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    benchmark::DoNotOptimize(snapshot.get());
    stats = built.stats;
  }
  reportSpread(state, ms, "ms");
  state.counters["occupied_leaves"] = static_cast<double>(stats.occupied_leaves);
  state.counters["boxes"] = static_cast<double>(stats.boxes);
  state.counters["decode_ms"] = stats.decode_ms;
  state.counters["merge_ms"] = stats.merge_ms;
}
BENCHMARK(Geb079PayloadToSnapshot)->Unit(benchmark::kMillisecond)->Iterations(200);

void OctomapReadBinaryData(benchmark::State& state) {
  const World& w = world();
  const std::string payload(w.geb079.data.begin(), w.geb079.data.end());
  for (auto _ : state) {
    std::istringstream stream(payload);
    octomap::OcTree tree(w.geb079.resolution);
    tree.readBinaryData(stream);
    benchmark::DoNotOptimize(tree.size());
  }
}
BENCHMARK(OctomapReadBinaryData)->Unit(benchmark::kMillisecond)->Iterations(5);

double threadCpuMicroseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e6 * static_cast<double>(now.tv_sec) + 1e-3 * static_cast<double>(now.tv_nsec);
}

/// Wraps a source and adds up the time spent in it (the map queries' share of a cycle).
class TimedSource final : public core::DynamicObstacleSource {
 public:
  explicit TimedSource(const core::DynamicObstacleSource& inner) : inner_(inner) {}
  int closestObstacles(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                       const Eigen::Vector3d& p_SoCenter_S, double radius, double max_distance, core::ObstacleHit* hits,
                       int max_hits, double& nearest_distance) const noexcept override {
    const Clock::time_point start = Clock::now();
    const int count =
        inner_.closestObstacles(geometry, X_SG, p_SoCenter_S, radius, max_distance, hits, max_hits, nearest_distance);
    spent_us += std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    return count;
  }
  mutable double spent_us = 0.0;

 private:
  const core::DynamicObstacleSource& inner_;
};

using Targets = std::vector<Eigen::Isometry3d>;

/// The tool sweeps a circle about the base through the map's voxels (as in the geb079 test), 20 s a lap.
Targets sweepTargets() {
  Targets targets;
  for (int k = 0; k < 2500; ++k) {
    const double angle = 2.0 * M_PI * k / 2500.0;
    Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
    X_ST.translation() = Eigen::Vector3d(1.05 * std::cos(angle), 1.05 * std::sin(angle), 0.3);
    X_ST.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    targets.push_back(X_ST);
  }
  return targets;
}

/// Wall-clock and thread-CPU percentiles per cycle (the CPU figures leave out preemption on a busy machine),
/// and the map queries' share.
void runLoop(benchmark::State& state, const core::DynamicObstacleSource* map, const Targets& targets,
             const core::SceneVector& q0) {
  std::optional<TimedSource> timed;
  if (map != nullptr) timed.emplace(*map);
  const core::DynamicObstacleSource* source = timed ? &*timed : nullptr;
  const World& w = world();
  core::Workspace workspace(w.model);
  core::StepInput input;
  core::StepOutput output;
  input.q = q0;
  input.qd = core::SceneVector::Zero(w.model.total_dof);
  input.dynamic_obstacles = source;
  std::vector<double> us;
  std::vector<double> cpu_us;
  std::vector<double> query_us;
  us.reserve(1 << 16);
  cpu_us.reserve(1 << 16);
  query_us.reserve(1 << 16);
  long k = 0;
  long contact_cycles = 0;
  long contacts = 0;
  long pgs_iterations = 0;
  long pgs_unconverged = 0;
  for (auto _ : state) {
    if (k > 0 && k % static_cast<long>(targets.size()) == 0) {
      input.q = q0;  // a new lap from the start state
      input.qd.setZero();
    }
    input.targets[0].valid = true;
    input.targets[0].X_ST = targets[static_cast<std::size_t>(k % static_cast<long>(targets.size()))];
    if (timed) timed->spent_us = 0.0;
    const double cpu_start = threadCpuMicroseconds();
    const Clock::time_point start = Clock::now();
    core::step(w.model, w.scene.config, workspace, input, output);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    cpu_us.push_back(threadCpuMicroseconds() - cpu_start);
    query_us.push_back(timed ? timed->spent_us : 0.0);
    input.q = output.q_command;
    input.qd = output.qd_command;
    contact_cycles += output.contact_count > 0 ? 1 : 0;
    contacts += output.contact_count;
    pgs_iterations += output.pgs.iterations;
    pgs_unconverged += output.pgs.converged ? 0 : 1;
    ++k;
  }
  reportSpread(state, us, "us");
  state.counters["p50_cpu_us"] = percentile(cpu_us, 0.5);
  state.counters["p99_cpu_us"] = percentile(cpu_us, 0.99);
  state.counters["p50_map_query_us"] = percentile(query_us, 0.5);
  state.counters["p99_map_query_us"] = percentile(query_us, 0.99);
  state.counters["cycles_with_contacts"] = static_cast<double>(contact_cycles) / static_cast<double>(k);
  state.counters["contacts_per_cycle"] = static_cast<double>(contacts) / static_cast<double>(k);
  state.counters["pgs_iterations_per_cycle"] = static_cast<double>(pgs_iterations) / static_cast<double>(k);
  state.counters["pgs_unconverged_cycles"] = static_cast<double>(pgs_unconverged) / static_cast<double>(k);
}

const obstacles::ObstacleSnapshot& geb079Snapshot() {
  static const obstacles::ObstacleSnapshot snapshot = [] {
    obstacles::MapLayer layer;
    layer.field = obstacles::buildObstacleMap(world().geb079, {}, world().context).field;
    return obstacles::ObstacleSnapshot({layer}, obstacles::HitSelection{});
  }();
  return snapshot;
}

void SweepNextToGeb079(benchmark::State& state) {
  runLoop(state, &geb079Snapshot(), sweepTargets(), world().model.chains[0].default_posture);
}
BENCHMARK(SweepNextToGeb079)->Unit(benchmark::kMicrosecond)->Iterations(12500);

void SweepWithoutMap(benchmark::State& state) {
  runLoop(state, nullptr, sweepTargets(), world().model.chains[0].default_posture);
}
BENCHMARK(SweepWithoutMap)->Unit(benchmark::kMicrosecond)->Iterations(12500);

#ifdef CDIK_HAVE_TOOLS
/// The paper's circumnavigation of ur10e_box (Table I: 40 mm/s, 10 mm clearance, its box primitive kept) run by
/// the offline tracker, as cdik-table1 does, with geb079's voxels around the robot (the placement puts them
/// within 16 mm of the links on this path). One iteration is one run; figures per cycle from step()'s own clock.
void circumnavigation(benchmark::State& state, const core::DynamicObstacleSource* map) {
  const World& w = world();
  tools::CircumnavigationOptions options;
  options.linear_speed = 0.04;
  const auto reference = tools::makeCircumnavigation(options);
  std::optional<TimedSource> timed;
  if (map != nullptr) timed.emplace(*map);
  tools::TrackerOptions tracker;
  tracker.dynamic_obstacles = timed ? &*timed : nullptr;
  std::vector<double> us;
  std::vector<double> query_us;
  double contacts = 0.0;
  double min_distance = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    tools::runTracker(w.model, w.scene.config, reference, tracker, [&](const tools::TrackedRow& row) {
      us.push_back(row.output->total_time_us);
      contacts += row.output->contact_count;
      min_distance = std::min(min_distance, row.output->chains[0].min_distance);
      if (timed) {
        query_us.push_back(timed->spent_us);
        timed->spent_us = 0.0;
      }
    });
  }
  reportSpread(state, us, "us");
  if (timed) {
    state.counters["p50_map_query_us"] = percentile(query_us, 0.5);
    state.counters["p99_map_query_us"] = percentile(query_us, 0.99);
  }
  state.counters["contacts_per_cycle"] = contacts / static_cast<double>(us.size());
  state.counters["min_distance_mm"] = 1e3 * min_distance;
}
void CircumnavigationNextToGeb079(benchmark::State& state) {
  circumnavigation(state, &geb079Snapshot());
}
BENCHMARK(CircumnavigationNextToGeb079)->Unit(benchmark::kMillisecond)->Iterations(3);
void CircumnavigationWithoutMap(benchmark::State& state) {
  circumnavigation(state, nullptr);
}
BENCHMARK(CircumnavigationWithoutMap)->Unit(benchmark::kMillisecond)->Iterations(3);
#endif

void SwapsAt10HzUnderTheLoop(benchmark::State& state) {
  const World& w = world();
  for (auto _ : state) {
    obstacles::ObstacleIngestor ingestor(w.context, obstacles::IngestorOptions{});
    std::atomic<bool> running{true};
    std::vector<double> compute_us;
    std::vector<double> acquire_us;
    std::vector<double> late_us;
    long swaps = 0;
    long past_period = 0;
    std::thread loop([&] {
      core::Workspace workspace(w.model);
      core::StepInput input;
      core::StepOutput output;
      input.q = w.model.chains[0].default_posture;
      input.qd = core::SceneVector::Zero(w.model.total_dof);
      const auto period = std::chrono::microseconds(8000);
      compute_us.reserve(2000);
      acquire_us.reserve(2000);
      late_us.reserve(2000);
      Clock::time_point next = Clock::now() + period;
      long k = 0;
      while (running.load()) {
        std::this_thread::sleep_until(next);
        const Clock::time_point start = Clock::now();
        late_us.push_back(std::chrono::duration<double, std::micro>(start - next).count());
        const obstacles::LoopObstacles view = ingestor.acquire(start, w.scene.config.obstacle_timeout);
        const Clock::time_point acquired = Clock::now();
        swaps += view.swapped ? 1 : 0;
        const double angle = 2.0 * M_PI * static_cast<double>(k++ % 2500) / 2500.0;
        input.targets[0].valid = true;
        input.targets[0].X_ST = Eigen::Isometry3d::Identity();
        input.targets[0].X_ST.translation() = Eigen::Vector3d(1.05 * std::cos(angle), 1.05 * std::sin(angle), 0.3);
        input.targets[0].X_ST.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
        input.dynamic_obstacles = view.source;
        input.hold = view.hold;
        core::step(w.model, w.scene.config, workspace, input, output);
        input.q = output.q_command;
        input.qd = output.qd_command;
        const Clock::time_point end = Clock::now();
        acquire_us.push_back(std::chrono::duration<double, std::micro>(acquired - start).count());
        compute_us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
        if (end > next + period) ++past_period;  // this cycle's command would be late for the next one
        next += period;
      }
    });
    for (int i = 0; i < 100; ++i) {  // 10 s at 10 Hz
      obstacles::OctomapMessage message = w.geb079;
      message.origin_position_F.x() += 0.01 * (i % 10);
      ingestor.submit(std::move(message));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    running = false;
    loop.join();
    reportSpread(state, compute_us, "cycle_us");
    state.counters["max_acquire_us"] = percentile(acquire_us, 1.0);
    state.counters["p99_wakeup_late_us"] = percentile(late_us, 0.99);
    state.counters["cycles"] = static_cast<double>(compute_us.size());
    state.counters["swaps"] = static_cast<double>(swaps);
    state.counters["cycles_past_period"] = static_cast<double>(past_period);
  }
}
BENCHMARK(SwapsAt10HzUnderTheLoop)->Unit(benchmark::kMillisecond)->Iterations(1);

double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  long resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double heapMiB() {
  return static_cast<double>(mallinfo2().uordblks) / (1024.0 * 1024.0);
}

void MemoryOver1000Swaps(benchmark::State& state) {
  const World& w = world();
  for (auto _ : state) {
    obstacles::ObstacleIngestor ingestor(w.context, obstacles::IngestorOptions{});
    double resident_100 = 0.0;
    double heap_100 = 0.0;
    long swaps = 0;
    for (int i = 1; i <= 1000; ++i) {
      obstacles::OctomapMessage message = w.geb079;
      message.origin_position_F.y() += 0.005 * (i % 20);
      ingestor.submit(std::move(message));
      ingestor.waitUntilIdle(std::chrono::seconds(5));
      while (!ingestor.acquire(Clock::now(), 0.0).swapped) std::this_thread::sleep_for(std::chrono::microseconds(200));
      ++swaps;
      if (i == 100) {
        resident_100 = residentMiB();
        heap_100 = heapMiB();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the worker frees the last retired snapshot
    state.counters["swaps"] = static_cast<double>(swaps);
    state.counters["rss_MiB_at_100"] = resident_100;
    state.counters["rss_MiB_at_1000"] = residentMiB();
    state.counters["heap_MiB_at_100"] = heap_100;
    state.counters["heap_MiB_at_1000"] = heapMiB();
  }
}
BENCHMARK(MemoryOver1000Swaps)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  if (!obstacles::testing::geb079Path()) {
    std::cout << "cdik_bench_obstacles: ../shared/data/octomap/geb079.bt not found (set CDIK_SHARED_DIR); skipped\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
