#include "cdik/ros_dds/raw_payload.hpp"

#include <cstring>

namespace cdik::ros_dds {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPayloadPubSubType::RawPayloadPubSubType(const std::string& type_name, std::uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size;
  m_isGetKeyDefined = false;  // ROS topics are keyless
}

bool RawPayloadPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* raw = static_cast<const RawPayload*>(data);
  if (raw->bytes.size() < 4 || raw->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, raw->bytes.data(), raw->bytes.size());
  payload->length = static_cast<std::uint32_t>(raw->bytes.size());
  // Byte 1 of the encapsulation: 0x01 little-endian CDR, 0x00 big-endian.
  payload->encapsulation = raw->bytes[1] == 0x01 ? CDR_LE : CDR_BE;
  return true;
}

bool RawPayloadPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* raw = static_cast<RawPayload*>(data);
  raw->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawPayloadPubSubType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<std::uint32_t>(static_cast<const RawPayload*>(data)->bytes.size()); };
}

void* RawPayloadPubSubType::createData() {
  return new RawPayload();
}

void RawPayloadPubSubType::deleteData(void* data) {
  delete static_cast<RawPayload*>(data);
}

bool RawPayloadPubSubType::getKey(void*, InstanceHandle_t*, bool) {
  return false;
}

}  // namespace cdik::ros_dds
