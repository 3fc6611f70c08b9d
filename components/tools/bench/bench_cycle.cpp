// Cycle time of step() on the embedded scenes, with the operator moving along the circumnavigation
// (ur10e_box), a bimanual reach or a hand-over (bimanual_ur5). Prints Google Benchmark figures plus p50 / p99 counters
// of wall and CPU time, the interference-free floor, and the work per cycle.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <vector>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/tools/circumnavigation.hpp"

namespace {

using namespace cdik;

struct Scenario {
  core::SceneFile scene;
  core::SceneModel model;
  std::vector<std::array<core::ChainTarget, core::kMaxChains>> targets;  // one per cycle
  core::SceneVector q0;
};

Scenario makeUr10eBox() {
  Scenario s{core::loadSceneFile("ur10e_box"), {}, {}, {}};
  s.model = core::buildScene(s.scene.spec);
  for (const tools::PoseSample& sample : tools::makeCircumnavigation({})) {
    std::array<core::ChainTarget, core::kMaxChains> t{};
    t[0] = {sample.X_ST, true};
    s.targets.push_back(t);
  }
  std::string why;
  s.q0 = core::findCollisionFreeIk(s.model, s.scene.config, s.targets.front(), {}, why).value().q;
  return s;
}

Scenario makeBimanual() {
  Scenario s{core::loadSceneFile("bimanual_ur5"), {}, {}, {}};
  s.model = core::buildScene(s.scene.spec);
  core::SceneVector q(s.model.total_dof);
  core::Workspace ws(s.model);
  for (const auto& chain : s.model.chains) q.segment(chain.dof_offset, chain.dof()) = chain.default_posture;
  // Both tools move towards the central box and back: constraints become active on the way.
  core::sceneMinimumDistance(s.model, ws, q, 0.0);
  std::array<Eigen::Isometry3d, 2> start{ws.kinematics[0].X_ST, ws.kinematics[1].X_ST};
  const Eigen::Vector3d centre(0.55, 0.0, -0.10);
  for (int k = 0; k < 2500; ++k) {
    const double phase = 0.5 - 0.5 * std::cos(2.0 * M_PI * k / 1250.0);
    std::array<core::ChainTarget, core::kMaxChains> t{};
    for (int c = 0; c < 2; ++c) {
      t[static_cast<std::size_t>(c)].valid = true;
      t[static_cast<std::size_t>(c)].X_ST = start[static_cast<std::size_t>(c)];
      t[static_cast<std::size_t>(c)].X_ST.translation() +=
          phase * (centre - start[static_cast<std::size_t>(c)].translation());
    }
    s.targets.push_back(t);
  }
  s.q0 = q;
  return s;
}

/// The two grippers handed over face to face above the central box (as ClearanceKept.TwoGrippersHandedOver...):
/// pushed 4 cm into each other, then wiggled; the worst case of the pairs between the chains (manifold points
/// on gripper and wrist pairs, up to 46 contacts).
Scenario makeBimanualHandOver() {
  Scenario s{core::loadSceneFile("bimanual_ur5"), {}, {}, {}};
  s.model = core::buildScene(s.scene.spec);
  const Eigen::Matrix3d R_down = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int k = 0; k < 1000; ++k) {
    const double t = k * s.scene.config.loopPeriod();
    const double gap = std::max(-0.04, 0.30 - 0.12 * t);
    const double phase = t > 3.0 ? std::sin(M_PI * (t - 3.0)) : 0.0;
    std::array<core::ChainTarget, core::kMaxChains> targets{};
    for (int c = 0; c < 2; ++c) {
      const double side = c == 0 ? 1.0 : -1.0;  // left at +y, right at -y
      core::ChainTarget& target = targets[static_cast<std::size_t>(c)];
      target.valid = true;
      target.X_ST.linear() = Eigen::AngleAxisd(side * 0.1 * phase, Eigen::Vector3d::UnitX()) * R_down;
      target.X_ST.translation() = Eigen::Vector3d(0.45 + side * 0.03 * phase, side * (0.5 * gap + 0.03), 0.10);
    }
    s.targets.push_back(targets);
  }
  std::string why;
  s.q0 = core::findCollisionFreeIk(s.model, s.scene.config, s.targets.front(), {}, why).value().q;
  return s;
}

double threadCpuMicroseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e6 * static_cast<double>(now.tv_sec) + 1e-3 * static_cast<double>(now.tv_nsec);
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1))];
}

/// Wall time per cycle is what the targets are about, but on a shared 2-core host it carries other
/// processes' load. So this also reports the thread's CPU time per cycle, the "floor" (per cycle of the
/// scenario, the fastest of all passes over it: what the cycle costs without interference), and the work per
/// cycle (contacts, exact distance queries, PGS sweeps), which no load changes.
void runScenario(benchmark::State& state, const Scenario& s) {
  core::Workspace ws(s.model);
  core::StepInput input;
  core::StepOutput output;
  input.q = s.q0;
  input.qd = core::SceneVector::Zero(s.model.total_dof);
  std::vector<double> times, cpu_times;
  times.reserve(1 << 20);
  cpu_times.reserve(1 << 20);
  std::vector<double> floor(s.targets.size(), std::numeric_limits<double>::infinity());
  double contacts = 0.0, queries = 0.0, sweeps = 0.0, safety_sweeps = 0.0, max_sweeps = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    input.targets = s.targets[k];
    const double cpu_start = threadCpuMicroseconds();
    const auto start = std::chrono::steady_clock::now();
    core::step(s.model, s.scene.config, ws, input, output);
    const double wall = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    cpu_times.push_back(threadCpuMicroseconds() - cpu_start);
    times.push_back(wall);
    floor[k] = std::min(floor[k], wall);
    contacts += output.contact_count;
    queries += output.distance_queries;
    sweeps += output.pgs.iterations;
    safety_sweeps += output.safety_pgs.iterations;
    max_sweeps = std::max(max_sweeps, static_cast<double>(output.pgs.iterations));
    input.q = output.q_command;
    input.qd = output.qd_command;
    benchmark::DoNotOptimize(output.q_command.data());
    if (++k == s.targets.size()) {
      k = 0;
      input.q = s.q0;
      input.qd.setZero();
    }
  }
  if (times.empty()) return;
  const double cycles = static_cast<double>(times.size());
  state.counters["p50_us"] = percentile(times, 0.5);
  state.counters["p99_us"] = percentile(times, 0.99);
  state.counters["max_us"] = percentile(times, 1.0);
  state.counters["cpu_p50_us"] = percentile(cpu_times, 0.5);
  state.counters["cpu_p99_us"] = percentile(cpu_times, 0.99);
  floor.erase(std::remove(floor.begin(), floor.end(), std::numeric_limits<double>::infinity()), floor.end());
  state.counters["floor_p50_us"] = percentile(floor, 0.5);
  state.counters["floor_p99_us"] = percentile(floor, 0.99);
  state.counters["contacts"] = contacts / cycles;
  state.counters["queries"] = queries / cycles;
  state.counters["pgs_sweeps"] = sweeps / cycles;
  state.counters["pgs_sweeps_max"] = max_sweeps;
  state.counters["safety_sweeps"] = safety_sweeps / cycles;
}

void BM_StepUr10eBox(benchmark::State& state) {
  static const Scenario scenario = makeUr10eBox();
  runScenario(state, scenario);
}
BENCHMARK(BM_StepUr10eBox)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

void BM_StepBimanualUr5(benchmark::State& state) {
  static const Scenario scenario = makeBimanual();
  runScenario(state, scenario);
}
BENCHMARK(BM_StepBimanualUr5)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

void BM_StepBimanualHandOver(benchmark::State& state) {
  static const Scenario scenario = makeBimanualHandOver();
  runScenario(state, scenario);
}
BENCHMARK(BM_StepBimanualHandOver)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
