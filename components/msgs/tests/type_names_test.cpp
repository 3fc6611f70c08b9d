// Every generated type registers under the exact name ROS 2 uses on the DDS wire; a reader and a writer
// match only when their type names are equal, so a wrong name means silence, not an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "builtin_interfaces/msg/DurationPubSubTypes.h"
#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "cdik_msgs/msg/ChainStatusPubSubTypes.h"
#include "cdik_msgs/msg/ParameterUpdateResultPubSubTypes.h"
#include "cdik_msgs/msg/StatusPubSubTypes.h"
#include "geometry_msgs/msg/PointPubSubTypes.h"
#include "geometry_msgs/msg/PosePubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/QuaternionPubSubTypes.h"
#include "geometry_msgs/msg/TransformPubSubTypes.h"
#include "geometry_msgs/msg/TransformStampedPubSubTypes.h"
#include "geometry_msgs/msg/Vector3PubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "octomap_msgs/msg/OctomapWithPosePubSubTypes.h"
#include "rcl_interfaces/msg/FloatingPointRangePubSubTypes.h"
#include "rcl_interfaces/msg/IntegerRangePubSubTypes.h"
#include "rcl_interfaces/msg/ListParametersResultPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterDescriptorPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterEventPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterValuePubSubTypes.h"
#include "rcl_interfaces/msg/SetParametersResultPubSubTypes.h"
#include "rcl_interfaces/srv/DescribeParametersPubSubTypes.h"
#include "rcl_interfaces/srv/GetParameterTypesPubSubTypes.h"
#include "rcl_interfaces/srv/GetParametersPubSubTypes.h"
#include "rcl_interfaces/srv/ListParametersPubSubTypes.h"
#include "rcl_interfaces/srv/SetParametersAtomicallyPubSubTypes.h"
#include "rcl_interfaces/srv/SetParametersPubSubTypes.h"
#include "rmw_dds_common/msg/GidPubSubTypes.h"
#include "rmw_dds_common/msg/NodeEntitiesInfoPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "sensor_msgs/msg/CompressedImagePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/ColorRGBAPubSubTypes.h"
#include "std_msgs/msg/Float64MultiArrayPubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"
#include "std_msgs/msg/MultiArrayDimensionPubSubTypes.h"
#include "std_msgs/msg/MultiArrayLayoutPubSubTypes.h"
#include "std_msgs/msg/StringPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"
#include "visualization_msgs/msg/MarkerPubSubTypes.h"
#include "visualization_msgs/msg/MeshFilePubSubTypes.h"
#include "visualization_msgs/msg/UVCoordinatePubSubTypes.h"

namespace {

struct RegisteredName {
  std::string expected;  // the ROS 2 DDS name, written out by hand
  std::string actual;    // what the generated PubSubType reports
};

template <typename PubSubType>
RegisteredName NameOf(const char* expected) {
  PubSubType type;
  return {expected, type.getName()};
}

// One entry per generated PubSubType, written out so that each name is checked against a literal.
std::vector<RegisteredName> AllGeneratedTypes() {
  return {
      NameOf<builtin_interfaces::msg::dds_::Time_PubSubType>("builtin_interfaces::msg::dds_::Time_"),
      NameOf<builtin_interfaces::msg::dds_::Duration_PubSubType>("builtin_interfaces::msg::dds_::Duration_"),

      NameOf<std_msgs::msg::dds_::Header_PubSubType>("std_msgs::msg::dds_::Header_"),
      NameOf<std_msgs::msg::dds_::MultiArrayDimension_PubSubType>("std_msgs::msg::dds_::MultiArrayDimension_"),
      NameOf<std_msgs::msg::dds_::MultiArrayLayout_PubSubType>("std_msgs::msg::dds_::MultiArrayLayout_"),
      NameOf<std_msgs::msg::dds_::Float64MultiArray_PubSubType>("std_msgs::msg::dds_::Float64MultiArray_"),

      NameOf<geometry_msgs::msg::dds_::Point_PubSubType>("geometry_msgs::msg::dds_::Point_"),
      NameOf<geometry_msgs::msg::dds_::Quaternion_PubSubType>("geometry_msgs::msg::dds_::Quaternion_"),
      NameOf<geometry_msgs::msg::dds_::Pose_PubSubType>("geometry_msgs::msg::dds_::Pose_"),
      NameOf<geometry_msgs::msg::dds_::PoseStamped_PubSubType>("geometry_msgs::msg::dds_::PoseStamped_"),

      NameOf<sensor_msgs::msg::dds_::JointState_PubSubType>("sensor_msgs::msg::dds_::JointState_"),

      NameOf<octomap_msgs::msg::dds_::Octomap_PubSubType>("octomap_msgs::msg::dds_::Octomap_"),
      NameOf<octomap_msgs::msg::dds_::OctomapWithPose_PubSubType>("octomap_msgs::msg::dds_::OctomapWithPose_"),

      NameOf<rcl_interfaces::msg::dds_::ParameterValue_PubSubType>("rcl_interfaces::msg::dds_::ParameterValue_"),
      NameOf<rcl_interfaces::msg::dds_::Parameter_PubSubType>("rcl_interfaces::msg::dds_::Parameter_"),
      NameOf<rcl_interfaces::msg::dds_::ParameterEvent_PubSubType>("rcl_interfaces::msg::dds_::ParameterEvent_"),
      NameOf<rcl_interfaces::msg::dds_::SetParametersResult_PubSubType>(
          "rcl_interfaces::msg::dds_::SetParametersResult_"),
      NameOf<rcl_interfaces::msg::dds_::FloatingPointRange_PubSubType>(
          "rcl_interfaces::msg::dds_::FloatingPointRange_"),
      NameOf<rcl_interfaces::msg::dds_::IntegerRange_PubSubType>("rcl_interfaces::msg::dds_::IntegerRange_"),
      NameOf<rcl_interfaces::msg::dds_::ParameterDescriptor_PubSubType>(
          "rcl_interfaces::msg::dds_::ParameterDescriptor_"),
      NameOf<rcl_interfaces::msg::dds_::ListParametersResult_PubSubType>(
          "rcl_interfaces::msg::dds_::ListParametersResult_"),

      NameOf<rcl_interfaces::srv::dds_::ListParameters_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::ListParameters_Request_"),
      NameOf<rcl_interfaces::srv::dds_::ListParameters_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::ListParameters_Response_"),
      NameOf<rcl_interfaces::srv::dds_::GetParameters_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::GetParameters_Request_"),
      NameOf<rcl_interfaces::srv::dds_::GetParameters_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::GetParameters_Response_"),
      NameOf<rcl_interfaces::srv::dds_::SetParameters_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::SetParameters_Request_"),
      NameOf<rcl_interfaces::srv::dds_::SetParameters_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::SetParameters_Response_"),
      NameOf<rcl_interfaces::srv::dds_::SetParametersAtomically_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::SetParametersAtomically_Request_"),
      NameOf<rcl_interfaces::srv::dds_::SetParametersAtomically_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::SetParametersAtomically_Response_"),
      NameOf<rcl_interfaces::srv::dds_::DescribeParameters_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::DescribeParameters_Request_"),
      NameOf<rcl_interfaces::srv::dds_::DescribeParameters_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::DescribeParameters_Response_"),
      NameOf<rcl_interfaces::srv::dds_::GetParameterTypes_Request_PubSubType>(
          "rcl_interfaces::srv::dds_::GetParameterTypes_Request_"),
      NameOf<rcl_interfaces::srv::dds_::GetParameterTypes_Response_PubSubType>(
          "rcl_interfaces::srv::dds_::GetParameterTypes_Response_"),

      NameOf<rmw_dds_common::msg::dds_::Gid_PubSubType>("rmw_dds_common::msg::dds_::Gid_"),
      NameOf<rmw_dds_common::msg::dds_::NodeEntitiesInfo_PubSubType>("rmw_dds_common::msg::dds_::NodeEntitiesInfo_"),
      NameOf<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(
          "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"),

      NameOf<std_msgs::msg::dds_::String_PubSubType>("std_msgs::msg::dds_::String_"),
      NameOf<std_msgs::msg::dds_::ColorRGBA_PubSubType>("std_msgs::msg::dds_::ColorRGBA_"),
      NameOf<geometry_msgs::msg::dds_::Vector3_PubSubType>("geometry_msgs::msg::dds_::Vector3_"),
      NameOf<geometry_msgs::msg::dds_::Transform_PubSubType>("geometry_msgs::msg::dds_::Transform_"),
      NameOf<geometry_msgs::msg::dds_::TransformStamped_PubSubType>("geometry_msgs::msg::dds_::TransformStamped_"),
      NameOf<tf2_msgs::msg::dds_::TFMessage_PubSubType>("tf2_msgs::msg::dds_::TFMessage_"),
      NameOf<sensor_msgs::msg::dds_::CompressedImage_PubSubType>("sensor_msgs::msg::dds_::CompressedImage_"),
      NameOf<visualization_msgs::msg::dds_::UVCoordinate_PubSubType>("visualization_msgs::msg::dds_::UVCoordinate_"),
      NameOf<visualization_msgs::msg::dds_::MeshFile_PubSubType>("visualization_msgs::msg::dds_::MeshFile_"),
      NameOf<visualization_msgs::msg::dds_::Marker_PubSubType>("visualization_msgs::msg::dds_::Marker_"),
      NameOf<visualization_msgs::msg::dds_::MarkerArray_PubSubType>("visualization_msgs::msg::dds_::MarkerArray_"),

      NameOf<cdik_msgs::msg::dds_::ChainStatus_PubSubType>("cdik_msgs::msg::dds_::ChainStatus_"),
      NameOf<cdik_msgs::msg::dds_::Status_PubSubType>("cdik_msgs::msg::dds_::Status_"),
      NameOf<cdik_msgs::msg::dds_::ParameterUpdateResult_PubSubType>("cdik_msgs::msg::dds_::ParameterUpdateResult_"),
  };
}

TEST(TypeNames, EveryPubSubTypeHasItsRos2DdsName) {
  for (const RegisteredName& name : AllGeneratedTypes()) {
    EXPECT_EQ(name.actual, name.expected);
  }
}

// The DDS names the IDL tree promises by its layout: idl/<pkg>/msg/<T>.idl holds pkg::msg::dds_::T_ and
// idl/<pkg>/srv/<T>.idl holds pkg::srv::dds_::T_Request_ and T_Response_.
std::set<std::string> NamesImpliedByIdlTree() {
  namespace fs = std::filesystem;
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(fs::path(CDIK_SOURCE_DIR) / "idl")) {
    if (!entry.is_regular_file() || entry.path().extension() != ".idl") {
      continue;
    }
    const std::string type = entry.path().stem().string();
    const std::string kind = entry.path().parent_path().filename().string();
    const std::string package = entry.path().parent_path().parent_path().filename().string();
    const std::string scope = package + "::" + kind + "::dds_::";
    if (kind == "srv") {
      names.insert(scope + type + "_Request_");
      names.insert(scope + type + "_Response_");
    } else {
      names.insert(scope + type + "_");
    }
  }
  return names;
}

TEST(TypeNames, ListCoversEveryIdlFile) {
  // Without this, a type added to idl/ but not to the list above would go unchecked.
  const std::vector<RegisteredName> listed = AllGeneratedTypes();
  std::set<std::string> listed_names;
  for (const RegisteredName& name : listed) {
    listed_names.insert(name.expected);
  }
  EXPECT_EQ(listed_names.size(), listed.size()) << "two entries name the same type";
  EXPECT_EQ(listed_names, NamesImpliedByIdlTree());
  EXPECT_EQ(listed.size(), 50u);  // 38 messages + 6 services x 2
}

}  // namespace
