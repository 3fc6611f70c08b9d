#pragma once
// The fields of an octomap_msgs/Octomap (or OctomapWithPose) message that cdik reads, as the DDS node hands
// them over (no DDS types here). See NOTES-ros2-wire.md: binary = writeBinaryData() bytes, full = writeData().

#include <Eigen/Geometry>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace cdik::obstacles {

struct OctomapMessage {
  /// header.frame_id: the frame F the map is given in (for OctomapWithPose, the outer header's frame, in which
  /// `origin` is expressed). Must be a frame the scene knows (scene_frames.hpp).
  std::string frame_id;
  /// OctomapWithPose.origin: pose of the octree's origin M in F (position in m, orientation a unit quaternion,
  /// as on the wire: checked, then normalised). Identity for a plain Octomap.
  Eigen::Vector3d origin_position_F = Eigen::Vector3d::Zero();
  Eigen::Quaterniond origin_orientation_F = Eigen::Quaterniond::Identity();
  bool binary = true;             ///< Octomap.binary
  std::string id;                 ///< Octomap.id: "OcTree" or "ColorOcTree"
  double resolution = 0.0;        ///< Octomap.resolution: voxel edge, m
  std::vector<std::int8_t> data;  ///< Octomap.data (int8[] on the wire), moved in
  /// When the message arrived (steady clock); a default value means "at submit()". The map's age counts from it.
  std::chrono::steady_clock::time_point received{};
  /// header.stamp (CLOCK_REALTIME ns; 0: unknown): when the publisher wrote it. Carried to the snapshot so the
  /// node can report how long a map took from its write to the loop's first cycle using it.
  std::int64_t stamp_ns = 0;
  /// Who sent it (the node: the DDS topic), for diagnostics only: carried unchanged to the IngestEvent, so a
  /// refusal names the input it came from when several feed one ingestor.
  std::string source;
};

}  // namespace cdik::obstacles
