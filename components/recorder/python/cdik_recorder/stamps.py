"""The header stamp of a serialized ROS 2 message, read and rewritten in place.

A type whose first member is a std_msgs/Header (PoseStamped, JointState, Octomap, cdik_msgs/Status, ...) or a
builtin_interfaces/Time (rcl_interfaces/ParameterEvent's `stamp`) starts its CDR payload with `int32 sec, uint32
nanosec` right after the 4-byte encapsulation header: no decoding is needed to use the stamp as the MCAP
publish_time, or (replay --restamp) to move it to the time of the replay so that a consumer that refuses stale
stamps (cdik_node: `input.max_pose_age`) takes the replayed samples.
"""
import struct

HEADER = "std_msgs::msg::dds_::Header_"
TIME = "builtin_interfaces::msg::dds_::Time_"


def has_leading_stamp(registry, dds_name):
    """True when the type's serialized form starts with a Time (directly or as a Header's first member)."""
    struct_ = registry.structs.get(dds_name)
    if struct_ is None or not struct_.members:
        return False
    first = struct_.members[0].type
    return (not first.sequence and first.array_size is None) and first.base in (HEADER, TIME)


def _format(data):
    # Encapsulation identifier: 0x0000 CDR_BE, 0x0001 CDR_LE (also PL_CDR 2/3, XCDR2 6..11: odd = little end).
    return "<iI" if data[1] & 1 else ">iI"


def read_stamp_ns(data):
    """The leading stamp of a serialized message in ns (None when too short or negative)."""
    if len(data) < 12:
        return None
    sec, nanosec = struct.unpack_from(_format(data), data, 4)
    if sec < 0:
        return None
    return sec * 1_000_000_000 + nanosec


def with_stamp(data, stamp_ns):
    """A copy of the serialized message with its leading stamp set to `stamp_ns`."""
    out = bytearray(data)
    struct.pack_into(_format(data), out, 4, stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
    return bytes(out)
