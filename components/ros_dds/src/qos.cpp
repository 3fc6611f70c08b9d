#include "cdik/ros_dds/qos.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>

#include "cdik/ros_dds/diagnostics.hpp"
#include "ros2_qos_xml.hpp"

namespace cdik::ros_dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

void requireXcdr1(fdds::DataRepresentationQosPolicy& representation) {
  // ROS 2 peers (rmw_fastrtps, rmw_cyclonedds) speak plain CDR: declare XCDR1 explicitly on both sides.
  representation.m_value.clear();
  representation.m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
}

}  // namespace

void loadRos2Profiles() {
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string_view xml = detail::kRos2QosXml;
    const ReturnCode_t result =
        fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_string(xml.data(), xml.size());
    if (result != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(std::string("Fast DDS refused cdik's compiled-in ROS 2 QoS profiles (") +
                               returnCodeText(result) + ")");
    }
  });
}

void loadQosFile(const std::string& path) {
  loadRos2Profiles();
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path) != 0) return;
  const ReturnCode_t result = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path);
  if (result != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS refused the QoS profiles file '" + path + "' (" + returnCodeText(result) +
                             "); check it with xmllint against fastRTPS_profiles.xsd");
  }
  loaded.insert(path);
}

fdds::DataWriterQos writerQos(fdds::Publisher* publisher, const std::string& profile,
                              std::optional<double> deadline_s) {
  loadRos2Profiles();
  fdds::DataWriterQos qos;
  const ReturnCode_t found = publisher->get_datawriter_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("writer profile '" + profile +
                             "' is not in the loaded QoS files (Fast DDS 2.9 writer profiles are <publisher "
                             "profile_name=...>)");
  }
  requireXcdr1(qos.representation());
  if (deadline_s && qos.deadline().period != eprosima::fastrtps::c_TimeInfinite) {
    qos.deadline().period = toDuration(*deadline_s);
  }
  return qos;
}

fdds::DataReaderQos readerQos(fdds::Subscriber* subscriber, const std::string& profile,
                              std::optional<double> deadline_s) {
  loadRos2Profiles();
  fdds::DataReaderQos qos;
  const ReturnCode_t found = subscriber->get_datareader_qos_from_profile(profile, qos);
  if (found != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("reader profile '" + profile +
                             "' is not in the loaded QoS files (Fast DDS 2.9 reader profiles are <subscriber "
                             "profile_name=...>)");
  }
  requireXcdr1(qos.type_consistency().representation);
  if (deadline_s && qos.deadline().period != eprosima::fastrtps::c_TimeInfinite) {
    qos.deadline().period = toDuration(*deadline_s);
  }
  return qos;
}

eprosima::fastrtps::Duration_t toDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return eprosima::fastrtps::c_TimeInfinite;
  const double whole = std::floor(seconds);
  auto nanosec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int32_t>(whole);
  if (nanosec >= 1'000'000'000u) {  // rounding up to a whole second
    nanosec -= 1'000'000'000u;
    ++sec;
  }
  return eprosima::fastrtps::Duration_t(sec, nanosec);
}

double toSeconds(const eprosima::fastrtps::Duration_t& duration) {
  return static_cast<double>(duration.seconds) + static_cast<double>(duration.nanosec) * 1e-9;
}

}  // namespace cdik::ros_dds
