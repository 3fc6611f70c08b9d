#pragma once
// The QoS of every endpoint this component creates, in one place. All declare XCDR1 (plain CDR), as ROS 2
// does. History depths are deeper than ROS's where several clients may be answered before the first reply is
// acknowledged; depth does not take part in matching, so ROS peers match as before.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace cdik::parameters {

/// Services (ROS's rmw_qos_profile_services_default is RELIABLE, VOLATILE, KEEP_LAST 10).
eprosima::fastdds::dds::DataReaderQos serviceRequestReaderQos();
eprosima::fastdds::dds::DataWriterQos serviceReplyWriterQos();
eprosima::fastdds::dds::DataWriterQos serviceRequestWriterQos();
eprosima::fastdds::dds::DataReaderQos serviceReplyReaderQos();

/// /parameter_events: RELIABLE, VOLATILE, KEEP_LAST 1000 (rmw_qos_profile_parameter_events).
eprosima::fastdds::dds::DataWriterQos parameterEventsWriterQos();
eprosima::fastdds::dds::DataReaderQos parameterEventsReaderQos();

/// ros_discovery_info: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (only the latest graph state matters).
eprosima::fastdds::dds::DataWriterQos discoveryInfoWriterQos();
eprosima::fastdds::dds::DataReaderQos discoveryInfoReaderQos();

/// The parameter topic: updates RELIABLE, VOLATILE, KEEP_LAST 100 (ROS's default topic QoS, deeper); results
/// RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 100 so that a results reader requesting TRANSIENT_LOCAL also gets the
/// outcomes written before it matched. A VOLATILE results reader (any vendor's default) matches too.
eprosima::fastdds::dds::DataReaderQos parameterUpdatesReaderQos();
eprosima::fastdds::dds::DataWriterQos parameterUpdatesWriterQos();
eprosima::fastdds::dds::DataWriterQos parameterUpdateResultsWriterQos();
eprosima::fastdds::dds::DataReaderQos parameterUpdateResultsReaderQos();

}  // namespace cdik::parameters
