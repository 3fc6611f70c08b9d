// cdik-fuzz-seeds <folder> [<source folder>]: writes each fuzz target's seeds, small valid inputs, into
// <folder>/<target>/ (layouts: fuzz_inputs.hpp). The config seeds are deploy/cdik.yaml and two short configs, the
// scene seeds the embedded scenes; the byte seeds are serialized as their senders serialize them. The OctoMap
// decoder's (components/obstacles/fuzz) are those its test writes, for deploy/fuzz.sh.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdik/core/embedded_description.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/ros_dds/raw_payload.hpp"
#include "fuzz_inputs.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "rcl_interfaces/srv/SetParameters.h"
#include "rcl_interfaces/srv/SetParametersAtomically.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "support/octomap_fixtures.hpp"

namespace fs = std::filesystem;

namespace {

void writeFile(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writeText(const fs::path& file, const std::string& text) {
  writeFile(file, std::vector<std::uint8_t>(text.begin(), text.end()));
}

template <typename PubSubType, typename Message>
std::vector<std::uint8_t> serialize(Message message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) throw std::runtime_error("serialization failed");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

std::vector<std::uint8_t> poseSeed(std::uint8_t selector, const std::string& frame, std::int64_t stamp_ns) {
  geometry_msgs::msg::dds_::PoseStamped_ pose;
  pose.header().frame_id(frame);
  pose.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / 1'000'000'000));
  pose.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000));
  pose.pose().position().x(0.4);
  pose.pose().position().y(0.1);
  pose.pose().position().z(0.2);
  pose.pose().orientation().z(std::sqrt(0.5));
  pose.pose().orientation().w(std::sqrt(0.5));
  std::vector<std::uint8_t> bytes = {selector};
  const auto payload = serialize<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(pose);
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  return bytes;
}

void appendJointState(std::vector<std::uint8_t>& bytes, const std::vector<std::string>& names, bool velocities) {
  sensor_msgs::msg::dds_::JointState_ state;
  state.name(names);
  for (std::size_t i = 0; i < names.size(); ++i) {
    state.position().push_back(0.1 * static_cast<double>(i));
    if (velocities) state.velocity().push_back(-0.05 * static_cast<double>(i));
  }
  const auto payload = serialize<sensor_msgs::msg::dds_::JointState_PubSubType>(state);
  bytes.push_back(static_cast<std::uint8_t>(payload.size() & 0xffu));
  bytes.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
  bytes.insert(bytes.end(), payload.begin(), payload.end());
}

rcl_interfaces::msg::dds_::Parameter_ doubleParameter(const std::string& name, double value) {
  rcl_interfaces::msg::dds_::Parameter_ parameter;
  parameter.name(name);
  parameter.value().type(3);  // DOUBLE
  parameter.value().double_value(value);
  return parameter;
}

rcl_interfaces::msg::dds_::Parameter_ integerParameter(const std::string& name, std::int64_t value) {
  rcl_interfaces::msg::dds_::Parameter_ parameter;
  parameter.name(name);
  parameter.value().type(2);  // INTEGER
  parameter.value().integer_value(value);
  return parameter;
}

std::vector<std::uint8_t> octomapSeed(std::uint8_t selector, const cdik::obstacles::OctomapMessage& message) {
  std::vector<std::uint8_t> bytes = {selector};
  for (std::int8_t byte : message.data) bytes.push_back(static_cast<std::uint8_t>(byte));
  return bytes;
}

template <typename Request>
std::vector<std::uint8_t> parameterSeed(std::uint8_t selector, const Request& request) {
  const cdik::ros_dds::CycloneRequestHeader header{0x0123456789abcdefULL, 7};
  const bool cyclone = (selector & cdik::fuzz::kParameterCyclone) != 0;
  const cdik::ros_dds::RawPayload raw = cdik::ros_dds::encodeCdr(request, cyclone ? &header : nullptr);
  std::vector<std::uint8_t> bytes = {selector};
  bytes.insert(bytes.end(), raw.bytes.begin(), raw.bytes.end());
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: cdik-fuzz-seeds <folder> [<source folder>]\n";
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path source = argc > 2 ? fs::path(argv[2]) : fs::path(CDIK_SOURCE_DIR);
  try {
    // node_config: the documented example, and the smallest configs.
    std::ifstream example(source / "deploy" / "cdik.yaml");
    writeText(out / "node_config" / "cdik.yaml", std::string(std::istreambuf_iterator<char>(example), {}));
    writeText(out / "node_config" / "minimal.yaml", "scene: bimanual_ur5\nstate: {source: joint_states}\n");
    writeText(out / "node_config" / "flow.yaml",
              "{loop: {trigger: pose, sched_fifo: true, dds_priority: 40}, topics: {chains: {arm: {target_pose: "
              "/a/b}}}, parameters: {clearance: 0.02}, node: {ros_distro: humble}}\n");

    // scene_file: the embedded scenes and the pose target's scene.
    for (const std::string& name : cdik::core::embeddedSceneNames()) {
      writeText(out / "scene_file" / (name + ".yaml"), cdik::core::embeddedSceneYaml(name));
    }
    writeText(out / "scene_file" / "extends.yaml", cdik::fuzz::kPoseSceneYaml);

    // scene_urdf: the embedded robots, their collision meshes as cylinders (a mesh costs milliseconds to load).
    for (const std::string& robot : cdik::core::embeddedRobotNames()) {
      std::string urdf = cdik::core::embeddedRobotUrdf(robot, "package://cdik_description/meshes/" + robot + "/");
      for (std::size_t at = urdf.find("<mesh "); at != std::string::npos; at = urdf.find("<mesh ", at)) {
        urdf.replace(at, urdf.find("/>", at) + 2 - at, "<cylinder radius=\"0.06\" length=\"0.12\"/>");
      }
      writeText(out / "scene_urdf" / (robot + ".urdf"), urdf);
    }

    // pose_validation: poses in each kind of frame, fresh, stamped 0, and one for the stamp-free checks.
    const std::int64_t fresh = cdik::fuzz::kNowRealtimeNs - 5'000'000;
    const fs::path poses = out / "pose_validation";
    writeFile(poses / "world", poseSeed(0, "world", fresh));
    writeFile(poses / "empty_frame", poseSeed(cdik::fuzz::kPoseSecondChain, "", fresh));
    writeFile(poses / "fixed_frame", poseSeed(0, "table", fresh));
    writeFile(poses / "base_link", poseSeed(cdik::fuzz::kPoseSecondChain, "base_link", fresh));
    writeFile(poses / "chain_base", poseSeed(0, "right/base_link", fresh));
    writeFile(poses / "zero_stamp", poseSeed(0, "world", 0));
    writeFile(poses / "unchecked_stamp", poseSeed(cdik::fuzz::kPoseNoStampCheck, "left/base_link", 12345));

    // joint_state_validation: the whole scene, then a partial update; one arm with an unknown joint.
    const std::vector<std::string> joints = cdik::fuzz::jointStateSceneJoints();
    std::vector<std::uint8_t> states;
    appendJointState(states, joints, true);
    appendJointState(states, {joints[1], joints[7]}, false);
    writeFile(out / "joint_state_validation" / "complete_then_partial", states);
    std::vector<std::uint8_t> partial;
    appendJointState(partial, {joints[0], joints[1], joints[2], "left_gripper_joint", joints[3], joints[4], joints[5]},
                     true);
    writeFile(out / "joint_state_validation" / "one_arm", partial);

    // parameter_request: set_parameters and set_parameters_atomically, in both RMWs' layouts.
    rcl_interfaces::srv::dds_::SetParameters_Request_ set;
    set.parameters().push_back(doubleParameter("clearance", 0.02));
    set.parameters().push_back(integerParameter("pgs_max_iterations", 200));
    set.parameters().push_back(doubleParameter("horizon", 5.0));  // out of range: refused
    rcl_interfaces::srv::dds_::SetParametersAtomically_Request_ atomic;
    atomic.parameters().push_back(doubleParameter("position_gain", 30.0));
    atomic.parameters().push_back(doubleParameter("hold_timeout", 0.02));
    const fs::path requests = out / "parameter_request";
    writeFile(requests / "set_fastrtps", parameterSeed(0, set));
    writeFile(requests / "set_cyclone", parameterSeed(cdik::fuzz::kParameterCyclone, set));
    writeFile(requests / "atomically_fastrtps", parameterSeed(cdik::fuzz::kParameterAtomically, atomic));
    writeFile(requests / "atomically_cyclone",
              parameterSeed(cdik::fuzz::kParameterAtomically | cdik::fuzz::kParameterCyclone, atomic));

    // octomap_decoder: as test_decoder_fuzzing.cpp writes them (a selector byte, then the payload).
    namespace octomap_testing = cdik::obstacles::testing;
    octomap::OcTree tree(0.05);
    octomap_testing::fillBox(tree, {0.0, 0.0, 0.0}, {0.2, 0.1, 0.15});
    tree.updateNode(octomap::point3d(1.0f, -1.0f, 0.5f), true);
    tree.insertRay(octomap::point3d(0.0f, 0.0f, 0.0f), octomap::point3d(0.6f, 0.4f, 0.2f));
    writeFile(out / "octomap_decoder" / "binary", octomapSeed(0, octomap_testing::binaryMessage(tree)));
    writeFile(out / "octomap_decoder" / "full", octomapSeed(1, octomap_testing::fullMessage(tree)));
    octomap::ColorOcTree color(0.1);
    color.updateNode(octomap::point3d(0.3f, 0.2f, 0.1f), true);
    color.updateNode(octomap::point3d(-0.3f, 0.2f, 0.1f), false);
    writeFile(out / "octomap_decoder" / "color", octomapSeed(3, octomap_testing::fullMessage(color)));
  } catch (const std::exception& error) {
    std::cerr << "cdik-fuzz-seeds: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
