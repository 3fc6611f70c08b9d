#pragma once
// A topic type that carries a sample's serialized bytes (CDR encapsulation included) untouched, under the DDS
// type name of the message it holds: for endpoints whose payload layout depends on the peer and is only known
// once the sample's writer is (rmw_cyclonedds prepends a request header to service payloads, rmw_fastrtps does
// not: service_server.hpp). Encoding and decoding stay with fastcdr and the generated types (encodeCdr /
// decodeCdr below); this type only moves bytes.

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace cdik::ros_dds {

/// The bytes of one serialized sample, from the 4-byte encapsulation header on.
struct RawPayload {
  std::vector<std::uint8_t> bytes;
};

class RawPayloadPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// `type_name`: the DDS type name peers see; `max_size`: the largest sample the history preallocates.
  RawPayloadPubSubType(const std::string& type_name, std::uint32_t max_size);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

/// The request header rmw_cyclonedds puts in front of service payloads: the client's id and its sequence number.
struct CycloneRequestHeader {
  std::uint64_t guid = 0;
  std::int64_t sequence = 0;
};

/// Decodes a generated type from a raw payload, reading the Cyclone header first when `header` is given.
/// False (and `message` unspecified) when the bytes are not a valid sample of the type.
template <typename Message>
bool decodeCdr(const RawPayload& raw, Message& message, CycloneRequestHeader* header) {
  if (raw.bytes.size() < 4) return false;
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(raw.bytes.data())),
                                       raw.bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    if (header != nullptr) cdr >> header->guid >> header->sequence;
    message.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

/// Encodes a generated type (little-endian CDR, as both RMWs write), with the Cyclone header when given.
template <typename Message>
RawPayload encodeCdr(const Message& message, const CycloneRequestHeader* header) {
  RawPayload raw;
  raw.bytes.resize(4 + 16 + Message::getCdrSerializedSize(message));
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(raw.bytes.data()), raw.bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  if (header != nullptr) cdr << header->guid << header->sequence;
  message.serialize(cdr);
  raw.bytes.resize(cdr.getSerializedDataLength());
  return raw;
}

}  // namespace cdik::ros_dds
