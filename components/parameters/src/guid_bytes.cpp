#include "cdik/parameters/guid_bytes.hpp"

#include <algorithm>
#include <sstream>

namespace cdik::parameters {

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

}  // namespace cdik::parameters
