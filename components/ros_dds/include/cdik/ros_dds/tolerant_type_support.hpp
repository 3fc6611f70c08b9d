#pragma once
// A generated type support (fastddsgen's <Type>PubSubType) whose deserialize() never throws and never leaves a
// half-decoded sample. The generated one catches only fastcdr's NotEnoughMemoryException: a payload that does not
// start with a valid CDR encapsulation (any peer can send one) makes fastcdr throw BadParamException out of
// DataReader::take_next_sample(), through the reader's listener, on a Fast DDS receive thread, which ends the
// process (found by the pose and joint-state fuzz targets, tests/fuzz). And Fast DDS 2.9's take ignores
// deserialize()'s result: the sample is handed over as valid, decoded up to where the bytes ran out, the rest
// left from the previous sample the caller's object held. Here a sample that does not decode arrives as the
// message's default (empty) value, and undecodedPayloadBytes() tells the taker so: the intakes refuse it as "not
// decodable" with the payload's size (a default pose would otherwise be refused for its zero quaternion).

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <utility>

namespace cdik::ros_dds {

namespace detail {
inline thread_local std::size_t undecoded_payload_bytes = 0;
}  // namespace detail

/// After a take on this thread: the size of the payload the last TolerantPubSubType::deserialize could not decode,
/// 0 when it decoded. Fast DDS deserializes inside take_next_sample(), on the taking thread.
inline std::size_t undecodedPayloadBytes() {
  return detail::undecoded_payload_bytes;
}

template <typename PubSubType>
class TolerantPubSubType final : public PubSubType {
 public:
  using Message = typename PubSubType::type;

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    Message decoded;
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, &decoded);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      ok = false;
    }
    *static_cast<Message*>(data) = ok ? std::move(decoded) : Message();
    detail::undecoded_payload_bytes = ok ? 0 : (payload->length > 0 ? payload->length : 1);
    return ok;
  }
};

}  // namespace cdik::ros_dds
