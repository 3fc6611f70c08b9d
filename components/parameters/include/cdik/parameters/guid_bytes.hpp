#pragma once
// A DDS GUID as the 16 bytes ROS 2 calls a gid: the 12-byte GUID prefix followed by the 4-byte entity id.

#include <fastdds/rtps/common/Guid.h>

#include <array>
#include <cstdint>
#include <string>

namespace cdik::parameters {

using GuidBytes = std::array<std::uint8_t, 16>;

GuidBytes guidBytes(const eprosima::fastrtps::rtps::GUID_t& guid);
eprosima::fastrtps::rtps::GUID_t guidFromBytes(const GuidBytes& bytes);

/// Fast DDS's own notation, "1.f.a2.c1.5b.d.0.0.1.0.0.0|0.0.1.4", for logs.
std::string formatGuid(const eprosima::fastrtps::rtps::GUID_t& guid);

}  // namespace cdik::parameters
