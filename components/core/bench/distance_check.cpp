// The distance kernel against the reference (tests/support/reference_distance.hpp) over millions of random and
// adversarial pairs of every kind: prints, per kind, the pairs drawn, how many were separated (certified by the
// reference), the largest overestimate and the largest error. Exits 1 when either passes the kernel's
// guarantee (1e-6 m) or a pair is disputed.
//   cdik-distance-check [--pairs N] [--threads T] [--seed S]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "support/distance_cases.hpp"

int main(int argc, char** argv) {
  long pairs = 1000000;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  unsigned seed = 1;
  CLI::App app{"The distance kernel against its reference"};
  app.add_option("--pairs", pairs, "pairs of each kind")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
  app.add_option("--seed", seed, "first random seed (one per thread and kind)");
  std::vector<std::string> kinds;
  app.add_option("--kinds", kinds, "only these kinds (hull-hull, hull-box, hull-sphere, hull-cylinder, hull-mesh)")
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  bool ok = true;
  std::printf("%-14s %10s %10s %10s %10s %18s %14s\n", "kind", "pairs", "separated", "overlap", "disputed",
              "max overestimate", "max error");
  for (const auto kind : cdik::core::testing::kDistancePairKinds) {
    const std::string name = cdik::core::testing::distancePairKindName(kind);
    if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), name) == kinds.end()) continue;
    std::vector<cdik::core::testing::DistanceCaseStats> per_thread(static_cast<std::size_t>(threads));
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] {
        cdik::core::testing::DistanceCases cases(
            seed + 1000u * static_cast<unsigned>(t) + 17u * static_cast<unsigned>(kind), CDIK_SHARED_DIR);
        cases.run(kind, pairs / threads + (t < pairs % threads ? 1 : 0), per_thread[static_cast<std::size_t>(t)]);
      });
    }
    for (auto& worker : workers) worker.join();
    cdik::core::testing::DistanceCaseStats total;
    for (const auto& stats : per_thread) total.add(stats);
    std::printf("%-14s %10ld %10ld %10ld %10ld %15.3e m %11.3e m\n", cdik::core::testing::distancePairKindName(kind),
                total.pairs, total.separated, total.overlapping_agreed, total.uncertified_disputed,
                total.max_overestimate, total.max_error);
    if (!total.worst.empty()) std::printf("    largest error: %s\n", total.worst.c_str());
    ok = ok && total.max_overestimate <= 1e-6 && total.max_error <= 1e-6 && total.uncertified_disputed == 0;
  }
  std::fflush(stdout);
  return ok ? 0 : 1;
}
