# cdik's own type cdik_msgs/msg/ParameterUpdateResult (DDS type cdik_msgs::msg::dds_::ParameterUpdateResult_);
# mirrors no ROS package. The outcome of one rcl_interfaces/msg/Parameter sample written to the node's
# parameter topic (rt/cdik/parameter_updates), published on rt/cdik/parameter_update_results.
# Mirror of cdik's idl/cdik_msgs/msg/ParameterUpdateResult.idl, field for field (the IDL is the source).
#
# The request id is the DDS sample identity of the update sample: its writer's GUID and the sequence number
# that writer gave it (1 for its first sample, then 2, ...). Any vendor's peer knows its writer GUID, so it
# can match outcomes without a request id in the payload; a peer that cannot may match by name and
# requested_value.

string name                                    # the parameter the update named
bool successful                                # the value was accepted and will take effect at the next cycle
string reason                                  # why it was rejected; empty when accepted
rcl_interfaces/ParameterValue requested_value  # as received
rcl_interfaces/ParameterValue value            # in effect after the update (the old one if rejected)
uint8[16] request_writer_guid                  # the update sample's writer: 12-byte GUID prefix + 4-byte entity id
int64 request_sequence_number                  # the update sample's sequence number from that writer
