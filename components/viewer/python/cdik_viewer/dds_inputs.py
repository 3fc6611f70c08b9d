"""The viewer's DDS readers: cdik_node's visual topics and status, as a ROS 2 consumer (RViz, Foxglove) reads them.

Why the recorder's types: cdik_recorder builds every Cyclone type from the project's idl/ at run time
(dds_types.py), the Humble layout of visualization_msgs/Marker included (`--ros-distro humble`), so the viewer
declares no type of its own. QoS as RViz asks: RELIABLE everywhere (cdik's writers offer it), TRANSIENT_LOCAL for
the latched /robot_description, /tf_static and /cdik/status, so a viewer started after the node still gets them.
"""
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader, InvalidSample
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from cdik_recorder.dds_types import DdsTypes
from cdik_recorder.idl_model import TypeRegistry
from cdik_recorder.locations import default_idl_roots

ROS_TOPIC_PREFIX = "rt"


@dataclass(frozen=True)
class Subscription:
    key: str
    topic: str
    ros_type: str
    latched: bool
    depth: int


SUBSCRIPTIONS = (
    Subscription("description", "/robot_description", "std_msgs/msg/String", True, 1),
    Subscription("tf_static", "/tf_static", "tf2_msgs/msg/TFMessage", True, 100),
    Subscription("tf", "/tf", "tf2_msgs/msg/TFMessage", False, 100),
    Subscription("markers", "/cdik/markers", "visualization_msgs/msg/MarkerArray", False, 100),
    Subscription("status", "/cdik/status", "cdik_msgs/msg/Status", True, 10),
    Subscription("parameter_events", "/parameter_events", "rcl_interfaces/msg/ParameterEvent", False, 100),
)


def reader_qos(latched, depth):
    """RELIABLE, KEEP_LAST depth, XCDR1; TRANSIENT_LOCAL for latched topics."""
    return Qos(Policy.Reliability.Reliable(duration(seconds=1)),
               Policy.Durability.TransientLocal if latched else Policy.Durability.Volatile,
               Policy.History.KeepLast(depth), Policy.DataRepresentation(use_cdrv0_representation=True))


class VisualInputs:
    """One participant on `domain` with a reader per topic of SUBSCRIPTIONS (names overridable by `topics`)."""

    def __init__(self, domain, ros_distro="jazzy", idl_roots=None, topics=None):
        self.types = DdsTypes(TypeRegistry.load(*(idl_roots or default_idl_roots(ros_distro))))
        self.participant = DomainParticipant(domain)
        names = dict(topics or {})
        self.readers = {}
        for sub in SUBSCRIPTIONS:
            topic = names.get(sub.key, sub.topic)
            self.readers[sub.key] = DataReader(
                self.participant,
                Topic(self.participant, ROS_TOPIC_PREFIX + topic, self.types.for_ros_name(sub.ros_type)),
                qos=reader_qos(sub.latched, sub.depth))

    def take(self, key, limit=256):
        """The valid samples waiting on one reader, oldest first. Instance notices (the node's writer gone: it
        stopped, a restart will follow) carry no data and are dropped; what was drawn stays until new data."""
        return [s for s in self.readers[key].take(N=limit) if not isinstance(s, InvalidSample)]
