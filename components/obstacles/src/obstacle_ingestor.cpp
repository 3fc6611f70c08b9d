#include "cdik/obstacles/obstacle_ingestor.hpp"

#include <pthread.h>

#include <limits>

namespace cdik::obstacles {
namespace {

// How often the worker looks for a snapshot the loop retired (and so bounds how long a retired snapshot can
// hold up the next swap): a few ms against a map period of 100 ms.
constexpr std::chrono::milliseconds kRetiredPollPeriod{2};

}  // namespace

ObstacleIngestor::ObstacleIngestor(MapContext context, IngestorOptions options, std::vector<MapLayer> static_layers)
    : context_(std::move(context)), options_(std::move(options)), static_layers_(std::move(static_layers)) {
  options_.build.validate();
  latest_layers_ = static_layers_;
  current_ = new ObstacleSnapshot(static_layers_, options_.hits);
  worker_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "cdik-map-worker");  // names its CPU share in /proc and top -H
    run();
  });
}

ObstacleIngestor::~ObstacleIngestor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
  delete pending_.exchange(nullptr);
  delete retired_.exchange(nullptr);
  delete current_;
}

void ObstacleIngestor::submit(OctomapMessage message) {
  if (message.received == std::chrono::steady_clock::time_point{}) message.received = std::chrono::steady_clock::now();
  std::optional<OctomapMessage> replaced;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.submitted;
    if (mailbox_) {
      ++status_.superseded;
      replaced = std::move(mailbox_);  // freed below, outside the lock
    }
    mailbox_ = std::move(message);
  }
  wake_.notify_one();
}

LoopObstacles ObstacleIngestor::acquire(std::chrono::steady_clock::time_point now, double obstacle_timeout) noexcept {
  LoopObstacles view;
  // Only when the worker has freed the last retired snapshot: the loop never frees, and never waits.
  if (retired_.load(std::memory_order_acquire) == nullptr) {
    ObstacleSnapshot* fresh = pending_.exchange(nullptr, std::memory_order_acq_rel);
    if (fresh != nullptr) {
      retired_.store(current_, std::memory_order_release);
      current_ = fresh;
      view.swapped = true;
    }
  }
  view.source = current_;
  const MapLayer* dynamic = current_->dynamicLayer();
  if (dynamic != nullptr) {
    view.sequence = dynamic->sequence;
    view.stamp_ns = dynamic->stamp_ns;
    view.map_age = std::chrono::duration<double>(now - dynamic->received).count();
    view.stale = obstacle_timeout > 0.0 && view.map_age > obstacle_timeout;
    view.hold = view.stale && options_.stale_policy == StaleMapPolicy::kHold;
  } else {
    view.hold = options_.hold_until_first_map;
  }
  return view;
}

IngestorStatus ObstacleIngestor::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

bool ObstacleIngestor::waitUntilIdle(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_.wait_for(lock, timeout, [this] { return !mailbox_ && !busy_; });
}

void ObstacleIngestor::freeRetired() {
  delete retired_.exchange(nullptr, std::memory_order_acq_rel);
}

void ObstacleIngestor::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, kRetiredPollPeriod, [this] { return stop_ || mailbox_.has_value(); });
    if (stop_) return;
    if (!mailbox_) {
      lock.unlock();
      freeRetired();
      lock.lock();
      continue;
    }
    OctomapMessage message = std::move(*mailbox_);
    mailbox_.reset();
    busy_ = true;
    const std::uint64_t sequence = next_sequence_;
    lock.unlock();

    MapBuildResult built = buildObstacleMap(message, options_.build, context_);
    IngestEvent event;
    event.stats = built.stats;
    event.source = std::move(message.source);
    ObstacleSnapshot* superseded = nullptr;
    if (built.field) {
      std::vector<MapLayer> layers = static_layers_;
      layers.push_back({std::move(built.field), message.frame_id, false, sequence, message.received, message.stamp_ns});
      {
        const std::lock_guard<std::mutex> layers_lock(layers_mutex_);
        latest_layers_ = layers;
      }
      auto* snapshot = new ObstacleSnapshot(std::move(layers), options_.hits);
      freeRetired();
      superseded = pending_.exchange(snapshot, std::memory_order_acq_rel);
      event.accepted = true;
      event.sequence = sequence;
    } else {
      event.reason = std::move(built.error);
    }
    const bool replaced_unused = superseded != nullptr;
    delete superseded;
    message = OctomapMessage{};  // the payload is freed here, on the worker
    if (options_.on_event) {
      try {
        options_.on_event(event);
      } catch (...) {
        // A failing observer must not stop the ingestion.
      }
    }

    lock.lock();
    if (event.accepted) {
      ++next_sequence_;
      ++status_.accepted;
      status_.last_stats = event.stats;
      if (replaced_unused) ++status_.superseded;
    } else {
      ++status_.rejected;
      status_.last_rejection = event.reason;
    }
    busy_ = false;
    idle_.notify_all();
  }
}

std::vector<MapLayer> ObstacleIngestor::latestLayers() const {
  const std::lock_guard<std::mutex> lock(layers_mutex_);
  return latest_layers_;
}

}  // namespace cdik::obstacles
