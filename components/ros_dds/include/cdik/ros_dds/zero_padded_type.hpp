#pragma once
// A generated type support whose samples carry no stale bytes: fastcdr skips alignment padding without writing
// it, so a writer that reuses its payload buffers (PREALLOCATED_WITH_REALLOC) sends, in the padding after a
// shorter string, bytes of an earlier sample (measured on /cdik/markers: a 'contacts' namespace string followed
// by part of an earlier 'distances'). Readers ignore padding, but the bytes leak old content and make samples of
// equal content differ on the wire. Zeroing the buffer first costs one memset of the sample's buffer per write.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace cdik::ros_dds {

template <class GeneratedPubSubType>
class ZeroPaddedPubSubType final : public GeneratedPubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (payload->data != nullptr) std::memset(payload->data, 0, payload->max_size);
    return GeneratedPubSubType::serialize(data, payload);
  }
};

}  // namespace cdik::ros_dds
