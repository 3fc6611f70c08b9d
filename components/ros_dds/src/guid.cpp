#include "cdik/ros_dds/guid.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace cdik::ros_dds {

using eprosima::fastrtps::rtps::GUID_t;

GuidBytes guidBytes(const GUID_t& guid) {
  GuidBytes bytes{};
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, bytes.begin());
  std::copy(guid.entityId.value, guid.entityId.value + 4, bytes.begin() + 12);
  return bytes;
}

GUID_t guidFromBytes(const GuidBytes& bytes) {
  GUID_t guid;
  std::copy(bytes.begin(), bytes.begin() + 12, guid.guidPrefix.value);
  std::copy(bytes.begin() + 12, bytes.end(), guid.entityId.value);
  return guid;
}

std::string formatGuid(const GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

std::string guidHex(const GUID_t& guid) {
  std::string text;
  char byte[3];
  for (auto value : guid.guidPrefix.value) {
    std::snprintf(byte, sizeof(byte), "%02x", value);
    text += byte;
  }
  text += '.';
  for (auto value : guid.entityId.value) {
    std::snprintf(byte, sizeof(byte), "%02x", value);
    text += byte;
  }
  return text;
}

Vendor vendorOf(const eprosima::fastrtps::rtps::VendorId_t& vendor_id) {
  // RTPS vendor ids (OMG's list): eProsima 01.0f, Eclipse Cyclone DDS 01.10.
  if (vendor_id[0] == 0x00 && vendor_id[1] == 0x00) return Vendor::kUnknown;
  if (vendor_id[0] == 0x01 && vendor_id[1] == 0x0f) return Vendor::kEProsima;
  if (vendor_id[0] == 0x01 && vendor_id[1] == 0x10) return Vendor::kCyclone;
  return Vendor::kOther;
}

const char* vendorName(Vendor vendor) {
  switch (vendor) {
    case Vendor::kEProsima:
      return "eProsima Fast DDS";
    case Vendor::kCyclone:
      return "Eclipse Cyclone DDS";
    case Vendor::kOther:
      return "another vendor";
    case Vendor::kUnknown:
    default:
      return "unknown vendor";
  }
}

}  // namespace cdik::ros_dds
