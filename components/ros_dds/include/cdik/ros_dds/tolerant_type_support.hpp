#pragma once
// A generated type support (fastddsgen's <Type>PubSubType) whose deserialize() never throws and never leaves a
// half-decoded sample. The generated one catches only fastcdr's NotEnoughMemoryException: a payload that does not
// start with a valid CDR encapsulation (any peer can send one) makes fastcdr throw BadParamException out of
// DataReader::take_next_sample(), through the reader's listener, on a Fast DDS receive thread, which ends the
// process (found by the pose and joint-state fuzz targets, tests/fuzz). And Fast DDS 2.9's take ignores
// deserialize()'s result: the sample is handed over as valid, decoded up to where the bytes ran out, the rest
// left from the previous sample the caller's object held. Here a sample that does not decode arrives as the
// message's default (empty) value, which every intake refuses or ignores (a pose with a zero quaternion, a joint
// state without names, a map without data).

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <utility>

namespace cdik::ros_dds {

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
    return ok;
  }
};

}  // namespace cdik::ros_dds
