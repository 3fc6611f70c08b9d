#include "cdik/parameters/qos_profiles.hpp"

namespace cdik::parameters {
namespace {

using eprosima::fastdds::dds::DataReaderQos;
using eprosima::fastdds::dds::DataWriterQos;
using eprosima::fastdds::dds::DurabilityQosPolicyKind;
using eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
using eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
using eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
using eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
using eprosima::fastdds::dds::XCDR_DATA_REPRESENTATION;

DataWriterQos reliableWriter(DurabilityQosPolicyKind durability, int depth) {
  DataWriterQos qos = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.representation().m_value = {XCDR_DATA_REPRESENTATION};
  return qos;
}

DataReaderQos reliableReader(DurabilityQosPolicyKind durability, int depth) {
  DataReaderQos qos = eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.type_consistency().representation.m_value = {XCDR_DATA_REPRESENTATION};
  return qos;
}

constexpr int kServiceDepth = 100;
constexpr int kParameterEventsDepth = 1000;
constexpr int kParameterTopicDepth = 100;

}  // namespace

DataReaderQos serviceRequestReaderQos() {
  return reliableReader(VOLATILE_DURABILITY_QOS, kServiceDepth);
}
DataWriterQos serviceReplyWriterQos() {
  return reliableWriter(VOLATILE_DURABILITY_QOS, kServiceDepth);
}
DataWriterQos serviceRequestWriterQos() {
  return reliableWriter(VOLATILE_DURABILITY_QOS, kServiceDepth);
}
DataReaderQos serviceReplyReaderQos() {
  return reliableReader(VOLATILE_DURABILITY_QOS, kServiceDepth);
}

DataWriterQos parameterEventsWriterQos() {
  return reliableWriter(VOLATILE_DURABILITY_QOS, kParameterEventsDepth);
}
DataReaderQos parameterEventsReaderQos() {
  return reliableReader(VOLATILE_DURABILITY_QOS, kParameterEventsDepth);
}

DataWriterQos discoveryInfoWriterQos() {
  return reliableWriter(TRANSIENT_LOCAL_DURABILITY_QOS, 1);
}
DataReaderQos discoveryInfoReaderQos() {
  return reliableReader(TRANSIENT_LOCAL_DURABILITY_QOS, 1);
}

DataReaderQos parameterUpdatesReaderQos() {
  return reliableReader(VOLATILE_DURABILITY_QOS, kParameterTopicDepth);
}
DataWriterQos parameterUpdatesWriterQos() {
  return reliableWriter(VOLATILE_DURABILITY_QOS, kParameterTopicDepth);
}
DataWriterQos parameterUpdateResultsWriterQos() {
  return reliableWriter(TRANSIENT_LOCAL_DURABILITY_QOS, kParameterTopicDepth);
}
DataReaderQos parameterUpdateResultsReaderQos() {
  return reliableReader(VOLATILE_DURABILITY_QOS, kParameterTopicDepth);
}

}  // namespace cdik::parameters
