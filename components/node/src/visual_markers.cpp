#include "cdik/node/visual_markers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "cdik/core/resource_path.hpp"

namespace cdik::node::visual_markers {

namespace {

namespace vm = visualization_msgs::msg::dds_;
namespace gm = geometry_msgs::msg::dds_;

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

vm::Marker_ marker(const std::string& ns, std::int32_t id, std::int32_t type, const std::string& frame,
                   std::int64_t stamp_ns) {
  vm::Marker_ m;
  m.header().frame_id(frame);
  m.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / kNanosPerSecond));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % kNanosPerSecond));
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(kAdd);
  m.pose().orientation().w(1.0);
  m.scale().x(1.0);
  m.scale().y(1.0);
  m.scale().z(1.0);
  return m;
}

void deleteAll(const std::string& ns, const std::string& frame, std::int64_t stamp_ns, vm::MarkerArray_& markers) {
  vm::Marker_ m = marker(ns, 0, 0, frame, stamp_ns);
  m.action(kDeleteAll);
  markers.markers().push_back(std::move(m));
}

void setPose(gm::Pose_& pose, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  pose.position().x(X.translation().x());
  pose.position().y(X.translation().y());
  pose.position().z(X.translation().z());
  pose.orientation().x(q.x());
  pose.orientation().y(q.y());
  pose.orientation().z(q.z());
  pose.orientation().w(q.w());
}

gm::Point_ point(const Eigen::Vector3d& p) {
  gm::Point_ out;
  out.x(p.x());
  out.y(p.y());
  out.z(p.z());
  return out;
}

void setColour(vm::Marker_& m, float r, float g, float b, float a) {
  m.color().r(r);
  m.color().g(g);
  m.color().b(b);
  m.color().a(a);
}

}  // namespace

std::vector<std::string> addObstacles(const core::SceneFile& scene, const std::string& frame, std::int64_t stamp_ns,
                                      vm::MarkerArray_& markers) {
  deleteAll("obstacles", frame, stamp_ns, markers);
  std::vector<std::string> left_out;
  std::int32_t id = 0;
  for (const core::ObstacleSpec& obstacle : scene.spec.obstacles) {
    const core::ShapeSpec& shape = obstacle.shape;
    vm::Marker_ m = marker("obstacles", id++, kCube, frame, stamp_ns);
    setPose(m.pose(), obstacle.X_SG);
    setColour(m, 0.55F, 0.57F, 0.62F, 0.8F);
    switch (shape.type) {
      case core::ShapeSpec::Type::kBox:
        m.scale().x(shape.box_size.x());
        m.scale().y(shape.box_size.y());
        m.scale().z(shape.box_size.z());
        break;
      case core::ShapeSpec::Type::kSphere:
        m.type(kSphere);
        m.scale().x(2.0 * shape.radius);
        m.scale().y(2.0 * shape.radius);
        m.scale().z(2.0 * shape.radius);
        break;
      case core::ShapeSpec::Type::kCylinder:
        m.type(kCylinder);
        m.scale().x(2.0 * shape.radius);
        m.scale().y(2.0 * shape.radius);
        m.scale().z(shape.length);
        break;
      case core::ShapeSpec::Type::kMesh:
        try {
          m.type(kMeshResource);
          m.mesh_resource("file://" + core::resolveResourceUri(shape.mesh_uri, ""));
          m.scale().x(shape.mesh_scale.x());
          m.scale().y(shape.mesh_scale.y());
          m.scale().z(shape.mesh_scale.z());
        } catch (const std::runtime_error&) {
          left_out.push_back(obstacle.name);
          continue;
        }
        break;
    }
    m.text(obstacle.name);
    markers.markers().push_back(std::move(m));
  }
  return left_out;
}

std::size_t addMapBoxes(const std::vector<obstacles::MapLayer>& layers, std::size_t max_boxes, const std::string& frame,
                        std::int64_t stamp_ns, vm::MarkerArray_& markers) {
  deleteAll("octomap", frame, stamp_ns, markers);
  // The nearest boxes first when there are more than max_boxes: what the robots can reach matters most.
  struct Drawn {
    std::size_t layer;
    const obstacles::MapBox* box;
    double distance_sq;
  };
  std::vector<Drawn> boxes;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    if (!layers[l].field) continue;
    const Eigen::Isometry3d& X_SM = layers[l].field->X_SM();
    for (const obstacles::MapBox& box : layers[l].field->boxes()) {
      boxes.push_back({l, &box, (X_SM * box.center_M).squaredNorm()});
    }
  }
  if (boxes.size() > max_boxes) {
    std::nth_element(boxes.begin(), boxes.begin() + static_cast<std::ptrdiff_t>(max_boxes), boxes.end(),
                     [](const Drawn& a, const Drawn& b) { return a.distance_sq < b.distance_sq; });
    boxes.resize(max_boxes);
  }
  // One CUBE_LIST per layer and box size (a CUBE_LIST has one scale); sizes to 0.1 mm.
  std::map<std::pair<std::size_t, std::array<long, 3>>, vm::Marker_> lists;
  for (const Drawn& drawn : boxes) {
    const Eigen::Vector3d size = 2.0 * drawn.box->half_M;
    const std::array<long, 3> key{std::lround(size.x() * 1e4), std::lround(size.y() * 1e4),
                                  std::lround(size.z() * 1e4)};
    auto found = lists.find({drawn.layer, key});
    if (found == lists.end()) {
      vm::Marker_ m = marker("octomap", static_cast<std::int32_t>(lists.size()), kCubeList, frame, stamp_ns);
      setPose(m.pose(), layers[drawn.layer].field->X_SM());
      m.scale().x(size.x());
      m.scale().y(size.y());
      m.scale().z(size.z());
      setColour(m, 0.35F, 0.45F, 0.85F, 0.6F);
      m.text(layers[drawn.layer].name);
      found = lists.emplace(std::make_pair(drawn.layer, key), std::move(m)).first;
    }
    found->second.points().push_back(point(drawn.box->center_M));
  }
  for (auto& [key, m] : lists) markers.markers().push_back(std::move(m));
  return boxes.size();
}

std::array<float, 3> closenessColour(double distance, double rho0) {
  // 0 at (or inside) the clearance, 1 at twice it.
  const double t = rho0 > 0.0 ? std::clamp(distance / rho0 - 1.0, 0.0, 1.0) : 1.0;
  if (t < 0.5) return {1.0F, static_cast<float>(2.0 * t), 0.0F};  // red -> yellow
  return {static_cast<float>(2.0 * (1.0 - t)), 1.0F, 0.0F};       // yellow -> green
}

void addContacts(const VisualSnapshot& snapshot, const std::string& frame, vm::MarkerArray_& markers) {
  const std::int64_t stamp_ns = snapshot.command_stamp_ns;
  deleteAll("contacts", frame, stamp_ns, markers);
  deleteAll("distances", frame, stamp_ns, markers);
  for (int i = 0; i < snapshot.contact_count; ++i) {
    const VisualContact& contact = snapshot.contacts[static_cast<std::size_t>(i)];
    const std::array<float, 3> colour = closenessColour(contact.distance, contact.clearance);
    vm::Marker_ arrow = marker("contacts", i, kArrow, frame, stamp_ns);
    arrow.points().push_back(point(contact.p_SoB_S));
    arrow.points().push_back(point(contact.p_SoA_S));
    arrow.scale().x(0.003);  // shaft diameter, m
    arrow.scale().y(0.008);  // head diameter
    arrow.scale().z(0.006);  // head length
    setColour(arrow, colour[0], colour[1], colour[2], 1.0F);
    markers.markers().push_back(std::move(arrow));
    vm::Marker_ label = marker("distances", i, kTextViewFacing, frame, stamp_ns);
    Eigen::Isometry3d X_SText = Eigen::Isometry3d::Identity();
    X_SText.translation() = 0.5 * (contact.p_SoA_S + contact.p_SoB_S) + Eigen::Vector3d(0.0, 0.0, 0.02);
    setPose(label.pose(), X_SText);
    label.scale().z(0.02);  // text height, m
    setColour(label, colour[0], colour[1], colour[2], 1.0F);
    char text[32];
    std::snprintf(text, sizeof(text), "%.1f mm", contact.distance * 1e3);
    label.text(text);
    markers.markers().push_back(std::move(label));
  }
}

void addTargets(const VisualSnapshot& snapshot, const std::string& frame, vm::MarkerArray_& markers) {
  const std::int64_t stamp_ns = snapshot.command_stamp_ns;
  deleteAll("targets", frame, stamp_ns, markers);
  for (int c = 0; c < snapshot.chain_count; ++c) {
    const auto index = static_cast<std::size_t>(c);
    vm::Marker_ tool = marker("targets", 3 * c, kSphere, frame, stamp_ns);
    setPose(tool.pose(), snapshot.X_ST_command[index]);
    tool.scale().x(0.02);
    tool.scale().y(0.02);
    tool.scale().z(0.02);
    setColour(tool, 0.1F, 0.8F, 0.2F, 0.9F);
    markers.markers().push_back(std::move(tool));
    if (!snapshot.has_target[index]) continue;
    vm::Marker_ target = marker("targets", 3 * c + 1, kSphere, frame, stamp_ns);
    setPose(target.pose(), snapshot.X_ST_target[index]);
    target.scale().x(0.02);
    target.scale().y(0.02);
    target.scale().z(0.02);
    setColour(target, 0.15F, 0.35F, 1.0F, 0.9F);
    markers.markers().push_back(std::move(target));
    vm::Marker_ line = marker("targets", 3 * c + 2, kLineList, frame, stamp_ns);
    line.points().push_back(point(snapshot.X_ST_command[index].translation()));
    line.points().push_back(point(snapshot.X_ST_target[index].translation()));
    line.scale().x(0.002);  // line width, m
    setColour(line, 0.15F, 0.35F, 1.0F, 0.9F);
    markers.markers().push_back(std::move(line));
  }
}

void toHumble(const vm::MarkerArray_& markers, visualization_msgs_humble::msg::dds_::MarkerArray_& humble) {
  humble.markers().resize(markers.markers().size());
  for (std::size_t i = 0; i < markers.markers().size(); ++i) {
    const vm::Marker_& from = markers.markers()[i];
    visualization_msgs_humble::msg::dds_::Marker_& to = humble.markers()[i];
    to.header(from.header());
    to.ns(from.ns());
    to.id(from.id());
    to.type(from.type());
    to.action(from.action());
    to.pose(from.pose());
    to.scale(from.scale());
    to.color(from.color());
    to.lifetime(from.lifetime());
    to.frame_locked(from.frame_locked());
    to.points(from.points());
    to.colors(from.colors());
    to.text(from.text());
    to.mesh_resource(from.mesh_resource());
    to.mesh_use_embedded_materials(from.mesh_use_embedded_materials());
  }
}

}  // namespace cdik::node::visual_markers
