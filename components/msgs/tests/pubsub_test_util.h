// Helpers that push samples through a generated PubSubType exactly the way a DataWriter and a
// DataReader do: size the payload with getSerializedSizeProvider(), serialize(), deserialize().
#ifndef CDIK_MSGS_TESTS_PUBSUB_TEST_UTIL_H_
#define CDIK_MSGS_TESTS_PUBSUB_TEST_UTIL_H_

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace cdik::msgs::testing {

// The wire bytes (encapsulation header included) of `sample`, or an empty vector with a test failure.
template <typename PubSubType, typename Sample>
std::vector<uint8_t> SerializeWithPubSubType(const Sample& sample) {
  PubSubType type;
  // The TopicDataType interface takes void*; serialize() only reads the sample.
  void* data = const_cast<Sample*>(&sample);
  const uint32_t predicted_size = type.getSerializedSizeProvider(data)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(predicted_size);
  // fastcdr skips alignment padding without writing it; zero the buffer so padding compares as 0.
  std::memset(payload.data, 0, payload.max_size);
  if (!type.serialize(data, &payload)) {
    ADD_FAILURE() << type.getName() << ": serialize() failed with a " << predicted_size << "-byte payload";
    return {};
  }
  // A writer allocates what the size provider says: it must never under-estimate.
  EXPECT_LE(payload.length, predicted_size) << type.getName();
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

// Decodes wire bytes into `sample`; false (and a test failure) if the PubSubType rejects them.
template <typename PubSubType, typename Sample>
bool DeserializeWithPubSubType(const std::vector<uint8_t>& bytes, Sample* sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  if (!type.deserialize(&payload, sample)) {
    ADD_FAILURE() << type.getName() << ": deserialize() failed on " << bytes.size() << " bytes";
    return false;
  }
  return true;
}

// Serializes `sample` and decodes the bytes into a fresh sample.
template <typename PubSubType, typename Sample>
Sample RoundTrip(const Sample& sample) {
  Sample decoded;
  const std::vector<uint8_t> bytes = SerializeWithPubSubType<PubSubType>(sample);
  EXPECT_FALSE(bytes.empty());
  DeserializeWithPubSubType<PubSubType>(bytes, &decoded);
  return decoded;
}

}  // namespace cdik::msgs::testing

#endif  // CDIK_MSGS_TESTS_PUBSUB_TEST_UTIL_H_
