#pragma once

// ROS 2 type hashes (RIHS01, REP 2011) of the DDS types cdik puts on the wire. Iron and later RMWs announce
// "typehash=RIHS01_<64 hex>;" in the USER_DATA of each DataWriter and DataReader; Jazzy's rmw_cyclonedds warns
// about every endpoint without one. The table is generated at build time from idl/ by
// components/ros_dds/type_hash/ros_type_hash.py, with rosidl_generator_type_description's algorithm.
//
// Service endpoints carry the hash of their own message, as both Jazzy RMWs do: the request writer and reader
// that of "<Srv>_Request", the reply writer and reader that of "<Srv>_Response" (not the service type's hash).

#include <string>
#include <string_view>

namespace cdik::ros_dds {

/// "RIHS01_<64 hex>": the ROS 2 type hash a Jazzy RMW puts in the USER_DATA of an endpoint of this DDS type
/// ("std_msgs::msg::dds_::String_", "rcl_interfaces::srv::dds_::SetParameters_Request_"); empty when unknown.
/// Does not allocate; the view points at static storage.
std::string_view rosTypeHash(std::string_view dds_type_name);

/// "typehash=RIHS01_...;" for an endpoint's USER_DATA, or empty when the type has no known hash.
std::string typeHashUserData(std::string_view dds_type_name);

}  // namespace cdik::ros_dds
