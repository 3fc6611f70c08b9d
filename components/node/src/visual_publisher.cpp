#include "cdik/node/visual_publisher.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "cdik/node/clock.hpp"
#include "cdik/node/octomap_pipeline.hpp"
#include "cdik/node/visual_markers.hpp"
#include "cdik/ros_dds/zero_padded_type.hpp"
#include "cdik/visual/robot_description.hpp"
#include "std_msgs/msg/StringPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"
#include "visualization_msgs_humble/msg/MarkerArrayPubSubTypes.h"

namespace cdik::node {

namespace {

namespace gm = geometry_msgs::msg::dds_;

void setStamp(builtin_interfaces::msg::dds_::Time_& time, std::int64_t ns) {
  time.sec(static_cast<std::int32_t>(ns / kNanosPerSecond));
  time.nanosec(static_cast<std::uint32_t>(ns % kNanosPerSecond));
}

void setTransform(gm::TransformStamped_& out, const visual::FrameTransform& frame, std::int64_t stamp_ns) {
  setStamp(out.header().stamp(), stamp_ns);
  out.header().frame_id(frame.parent);
  out.child_frame_id(frame.child);
  const Eigen::Quaterniond q(frame.X_PC.linear());
  out.transform().translation().x(frame.X_PC.translation().x());
  out.transform().translation().y(frame.X_PC.translation().y());
  out.transform().translation().z(frame.X_PC.translation().z());
  out.transform().rotation().x(q.x());
  out.transform().rotation().y(q.y());
  out.transform().rotation().z(q.z());
  out.transform().rotation().w(q.w());
}

/// What identifies the maps drawn: each layer's box field (a new map is a new field).
std::vector<const void*> mapIdentity(const std::vector<obstacles::MapLayer>& layers) {
  std::vector<const void*> identity;
  for (const obstacles::MapLayer& layer : layers) identity.push_back(layer.field.get());
  return identity;
}

}  // namespace

VisualPublisher::VisualPublisher(VisualWriters writers, const core::SceneFile& scene, const core::SceneModel& model,
                                 VisualSettings settings, MapLayersSource map_layers)
    : writers_(writers),
      scene_(scene),
      model_(model),
      settings_(settings),
      map_layers_(std::move(map_layers)),
      frames_(scene, model),
      robot_description_(visual::sceneRobotDescription(scene, model)),
      moving_(frames_.initialDynamicTransforms()) {
  tf_.transforms().resize(moving_.size());
}

VisualPublisher::~VisualPublisher() {
  stop();
}

void VisualPublisher::start() {
  std_msgs::msg::dds_::String_ description;
  description.data(robot_description_);
  if (!writers_.robot_description->write(&description)) spdlog::warn("/robot_description: write() failed");
  tf2_msgs::msg::dds_::TFMessage_ fixed;
  const std::int64_t now = realtimeNs();
  for (const visual::FrameTransform& frame : frames_.staticTransforms()) {
    fixed.transforms().emplace_back();
    setTransform(fixed.transforms().back(), frame, now);
  }
  // Each obstacle's frame, for tools that place things relative to it.
  for (const core::ObstacleSpec& obstacle : scene_.spec.obstacles) {
    fixed.transforms().emplace_back();
    setTransform(fixed.transforms().back(), {scene_.scene_frame, "obstacles/" + obstacle.name, obstacle.X_SG}, now);
  }
  if (!writers_.tf_static->write(&fixed)) spdlog::warn("/tf_static: write() failed");
  spdlog::info("visual topics: /robot_description ({} bytes), {} static and {} moving frames, markers at {:.0f} Hz",
               robot_description_.size(), fixed.transforms().size(), moving_.size(), settings_.rate_hz);
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "cdik-visual");
    run();
  });
}

void VisualPublisher::attachLoop(ControlLoop* loop) {
  loop_.store(loop, std::memory_order_release);
}

void VisualPublisher::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void VisualPublisher::run() {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / settings_.rate_hz));
  auto next = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    ControlLoop* loop = loop_.load(std::memory_order_acquire);
    if (loop != nullptr) loop->requestVisualSnapshot();  // the loop fills one at its next cycle
    next += period;
    if (wake_.wait_until(lock, next, [this] { return stopping_; })) break;
    if (next < std::chrono::steady_clock::now()) next = std::chrono::steady_clock::now();  // no catch-up burst
    lock.unlock();
    const std::int64_t now = monotonicNs();
    const bool map_due = now - map_drawn_ns_ > static_cast<std::int64_t>(settings_.map_period_s * 1e9);
    publishOnce(map_due);
    lock.lock();
  }
}

bool VisualPublisher::publishOnce(bool with_map) {
  ControlLoop* loop = loop_.load(std::memory_order_acquire);
  if (loop == nullptr) return false;
  if (!loop->visualSnapshots().update()) return false;
  const VisualSnapshot& snapshot = loop->visualSnapshots().front();

  frames_.dynamicTransforms(snapshot.q_command, moving_);
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    setTransform(tf_.transforms()[i], moving_[i], snapshot.command_stamp_ns);
  }
  if (!writers_.tf->write(&tf_)) spdlog::warn("/tf: write() failed");

  markers_.markers().clear();
  const std::string& frame = scene_.scene_frame;
  visual_markers::addContacts(snapshot, frame, markers_);
  visual_markers::addTargets(snapshot, frame, markers_);
  const std::vector<obstacles::MapLayer> layers = map_layers_ ? map_layers_() : std::vector<obstacles::MapLayer>{};
  const std::vector<const void*> identity = mapIdentity(layers);
  if (with_map || identity != drawn_maps_) {
    const std::vector<std::string> left_out =
        visual_markers::addObstacles(scene_, frame, snapshot.command_stamp_ns, markers_);
    if (!left_out.empty() && map_drawn_ns_ == 0) {
      spdlog::warn("/cdik/markers: {} mesh obstacle(s) not drawn (their file was not found), e.g. {}", left_out.size(),
                   left_out.front());
    }
    const std::size_t drawn = visual_markers::addMapBoxes(layers, static_cast<std::size_t>(settings_.max_map_boxes),
                                                          frame, snapshot.command_stamp_ns, markers_);
    std::size_t total = 0;
    for (const obstacles::MapLayer& layer : layers) total += layer.field ? layer.field->boxes().size() : 0;
    if (identity != drawn_maps_ && drawn < total) {
      spdlog::info("/cdik/markers: {} of the maps' {} boxes drawn (visual.max_map_boxes), the nearest", drawn, total);
    }
    drawn_maps_ = identity;
    map_drawn_ns_ = monotonicNs();
  }
  writeMarkers();
  return true;
}

void VisualPublisher::writeMarkers() {
  bool written = false;
  if (writers_.humble_markers) {
    visual_markers::toHumble(markers_, humble_markers_);
    written = writers_.markers->write(&humble_markers_);
  } else {
    written = writers_.markers->write(&markers_);
  }
  if (!written) spdlog::warn("/cdik/markers: write() failed");
}

}  // namespace cdik::node

namespace cdik::node {

namespace {

/// The type supports outlive the writers: owned with the publisher.
class NodeVisualOutput final : public VisualOutput {
 public:
  explicit NodeVisualOutput(const VisualContext& context) {
    const NodeConfig& config = *context.config;
    const NodeConfig::Visual& visual = config.visual;
    VisualWriters writers;
    writers.robot_description =
        context.create_writer(visual.robot_description_topic, string_type_, visual.robot_description_writer);
    writers.tf_static = context.create_writer(visual.tf_static_topic, tf_type_, visual.tf_static_writer);
    writers.tf = context.create_writer(visual.tf_topic, tf_type_, visual.tf_writer);
    writers.humble_markers = config.node.ros_distro == ros_dds::RosDistro::kHumble;
    if (writers.humble_markers) {
      // Humble's layout under the one DDS name both layouts share (visualization_msgs_humble/msg/Marker.idl).
      marker_type_ = eprosima::fastdds::dds::TypeSupport(
          new ros_dds::ZeroPaddedPubSubType<visualization_msgs_humble::msg::dds_::MarkerArray_PubSubType>());
      marker_type_->setName("visualization_msgs::msg::dds_::MarkerArray_");
    }
    writers.markers = context.create_writer(visual.markers_topic, marker_type_, visual.markers_writer);
    MapLayersSource maps;
    if (auto* octomap = dynamic_cast<OctomapPipeline*>(context.obstacles)) {
      maps = [octomap] { return octomap->mapLayers(); };
    }
    VisualSettings settings;
    settings.rate_hz = visual.rate;
    settings.map_period_s = visual.map_period;
    settings.max_map_boxes = visual.max_map_boxes;
    publisher_ = std::make_unique<VisualPublisher>(writers, *context.scene, *context.model, settings, std::move(maps));
  }

  void start() override { publisher_->start(); }
  void attachLoop(ControlLoop* loop) override { publisher_->attachLoop(loop); }
  void stop() override { publisher_->stop(); }

 private:
  // Zero-padded: the frame names and the markers' strings vary in length from sample to sample.
  eprosima::fastdds::dds::TypeSupport string_type_{new std_msgs::msg::dds_::String_PubSubType()};
  eprosima::fastdds::dds::TypeSupport tf_type_{
      new ros_dds::ZeroPaddedPubSubType<tf2_msgs::msg::dds_::TFMessage_PubSubType>()};
  eprosima::fastdds::dds::TypeSupport marker_type_{
      new ros_dds::ZeroPaddedPubSubType<visualization_msgs::msg::dds_::MarkerArray_PubSubType>()};
  std::unique_ptr<VisualPublisher> publisher_;
};

}  // namespace

VisualOutputFactory visualOutputFactory() {
  return [](const VisualContext& context) -> std::unique_ptr<VisualOutput> {
    try {
      return std::make_unique<NodeVisualOutput>(context);
    } catch (const std::runtime_error& error) {
      throw NodeConfigError(context.config->source + ": visual: " + error.what());
    }
  };
}

}  // namespace cdik::node
