#pragma once
// Takes OctoMap messages from any thread, turns them into snapshots on its own worker thread, and hands the
// newest complete snapshot to the control loop at a cycle boundary.
//
// Handoff (wait-free on the loop side: two atomic exchanges, no lock, no allocation, no free):
//   worker: builds snapshot N, frees what the loop retired, then pending <- N (a snapshot the loop never took
//           comes back from the exchange and is freed by the worker);
//   loop:   acquire(): if the retired slot is empty, take pending; the snapshot it replaces goes into the
//           retired slot, which only the worker empties (it polls every few ms), so nothing is freed on the loop
//           thread. Until the new map is complete the old one stays in force; a rejected map changes nothing.
// Staleness: a dynamic map older than obstacle_timeout (ControllerConfig, s; 0 = never) is reported stale, and
// under StaleMapPolicy::kHold the loop is told to hold the robot (StepInput::hold). Static maps never go stale.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cdik/obstacles/map_builder.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"

namespace cdik::obstacles {

enum class StaleMapPolicy : std::uint8_t {
  kKeepUsing,  ///< flag it, keep avoiding the old map
  kHold,       ///< flag it and hold the robot until a fresh map arrives
};

/// What the worker did with one message (reported on the worker thread).
struct IngestEvent {
  bool accepted = false;
  std::uint64_t sequence = 0;  ///< accepted maps: their sequence number (1, 2, ...)
  std::string reason;          ///< rejected maps: why
  std::string source;          ///< the message's OctomapMessage::source
  MapBuildStats stats;
};

struct IngestorOptions {
  MapBuildOptions build;
  HitSelection hits;
  StaleMapPolicy stale_policy = StaleMapPolicy::kHold;
  bool hold_until_first_map = false;                 ///< hold while no dynamic map has arrived yet
  std::function<void(const IngestEvent&)> on_event;  ///< optional; called on the worker thread
};

/// The loop's view at one cycle boundary.
struct LoopObstacles {
  const core::DynamicObstacleSource* source = nullptr;       ///< StepInput::dynamic_obstacles (never null)
  std::uint64_t sequence = 0;                                ///< the dynamic map in use (0: none yet)
  double map_age = std::numeric_limits<double>::infinity();  ///< s since that map arrived (inf: none)
  bool stale = false;                                        ///< map_age > obstacle_timeout (timeout > 0)
  bool hold = false;                                         ///< the policy asks the loop to hold the robot
  bool swapped = false;                                      ///< a new snapshot was taken at this boundary
  std::int64_t stamp_ns = 0;  ///< the dynamic map's header.stamp (OctomapMessage::stamp_ns; 0: none / unknown)
};

struct IngestorStatus {
  std::uint64_t submitted = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t superseded = 0;  ///< replaced by a newer message or map before it was used
  std::string last_rejection;
  MapBuildStats last_stats;  ///< of the last accepted map
};

class ObstacleIngestor {
 public:
  /// `static_layers`: maps loaded at start-up (static_octomaps.hpp), part of every snapshot. Starts the worker.
  ObstacleIngestor(MapContext context, IngestorOptions options, std::vector<MapLayer> static_layers = {});
  /// Stops the worker and frees every snapshot. The loop must no longer call acquire() or use its source.
  ~ObstacleIngestor();
  ObstacleIngestor(const ObstacleIngestor&) = delete;
  ObstacleIngestor& operator=(const ObstacleIngestor&) = delete;

  /// Any thread (a DDS callback): queues the message for the worker; a newer one replaces an unread one.
  void submit(OctomapMessage message);

  /// The loop thread only (one consumer), at the start of a cycle: the snapshot to use for this cycle and its
  /// state. `now`: the loop's steady-clock time; `obstacle_timeout`: s, 0 = never stale. Wait-free.
  LoopObstacles acquire(std::chrono::steady_clock::time_point now, double obstacle_timeout) noexcept;

  IngestorStatus status() const;

  /// Any thread but the loop's (it locks): the layers of the newest accepted snapshot, static maps included
  /// (the loop uses it from its next cycle on). For views of the maps (the node's markers).
  std::vector<MapLayer> latestLayers() const;

  /// Tests and tools: waits until every submitted message has been handled (and is pending or rejected).
  bool waitUntilIdle(std::chrono::milliseconds timeout) const;

 private:
  void run();
  void freeRetired();

  MapContext context_;
  IngestorOptions options_;
  std::vector<MapLayer> static_layers_;

  // Loop side.
  ObstacleSnapshot* current_ = nullptr;  // touched only by the loop thread (and the constructor/destructor)
  std::atomic<ObstacleSnapshot*> pending_{nullptr};
  std::atomic<ObstacleSnapshot*> retired_{nullptr};

  // Worker side.
  mutable std::mutex mutex_;
  mutable std::condition_variable wake_;
  mutable std::condition_variable idle_;
  std::optional<OctomapMessage> mailbox_;
  bool busy_ = false;
  bool stop_ = false;
  std::uint64_t next_sequence_ = 1;
  IngestorStatus status_;
  mutable std::mutex layers_mutex_;  // the worker and latestLayers() only, never the loop
  std::vector<MapLayer> latest_layers_;
  std::thread worker_;
};

}  // namespace cdik::obstacles
