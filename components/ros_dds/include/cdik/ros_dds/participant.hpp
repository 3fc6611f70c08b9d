#pragma once
// A DomainParticipant as a ROS 2 node's: created from a named profile (its transports from the profile's
// "cdik.transports" property, see qos/cdik_qos.xml), named after the node, with the participant USER_DATA
// "enclave=<enclave>;" that rmw puts there and ROS 2 tools read.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>

#include "cdik/ros_dds/security.hpp"

namespace cdik::ros_dds {

/// Throws std::runtime_error when the profile is unknown, names an unknown transport, or creation fails.
eprosima::fastdds::dds::DomainParticipant* createParticipant(int domain_id, const std::string& profile,
                                                             const std::string& name, const std::string& enclave = "/");

/// The same with DDS Security from an SROS2 keystore (security.hpp); `security.enclave` is also the USER_DATA
/// enclave. Throws SecurityError naming the file and the reason when the enclave cannot be used.
eprosima::fastdds::dds::DomainParticipant* createParticipant(int domain_id, const std::string& profile,
                                                             const std::string& name, const SecurityConfig& security);

/// The profile's participant QoS with its transports applied and the ROS 2 USER_DATA set (what
/// createParticipant() uses; for callers that adjust it further).
eprosima::fastdds::dds::DomainParticipantQos participantQos(const std::string& profile, const std::string& name,
                                                            const std::string& enclave = "/");

/// delete_contained_entities() then delete_participant(); logs (never throws) on failure. Null is a no-op.
void deleteParticipant(eprosima::fastdds::dds::DomainParticipant* participant);

}  // namespace cdik::ros_dds
