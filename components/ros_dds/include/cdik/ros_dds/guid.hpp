#pragma once
// DDS GUIDs as ROS 2 sees them: a gid is the 12-byte GUID prefix followed by the 4-byte entity id (16 bytes;
// Humble's Gid message pads it to 24 with zeros, node_graph.hpp). Also the two notations used in logs.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/VendorId_t.hpp>

#include <array>
#include <cstdint>
#include <string>

namespace cdik::ros_dds {

using GuidBytes = std::array<std::uint8_t, 16>;

GuidBytes guidBytes(const eprosima::fastrtps::rtps::GUID_t& guid);
eprosima::fastrtps::rtps::GUID_t guidFromBytes(const GuidBytes& bytes);

/// Fast DDS's own notation, "1.f.a2.c1.5b.d.0.0.1.0.0.0|0.0.1.4".
std::string formatGuid(const eprosima::fastrtps::rtps::GUID_t& guid);

/// 32 hex digits with a '.' before the entity id, "010fa2c15b0d000001000000.00000104".
std::string guidHex(const eprosima::fastrtps::rtps::GUID_t& guid);

/// The DDS vendors cdik tells apart (RTPS vendor ids): their ROS 2 RMWs put services differently on the wire.
enum class Vendor { kUnknown, kEProsima, kCyclone, kOther };
Vendor vendorOf(const eprosima::fastrtps::rtps::VendorId_t& vendor_id);
const char* vendorName(Vendor vendor);

}  // namespace cdik::ros_dds
