"""A Cyclone DDS peer of the node for test_node_parameters.py (another vendor, as rclpy on rmw_cyclonedds would
be): reads /parameter_events and ros_discovery_info, and writes the vendor-neutral parameter topic
(/cdik/parameter_updates) and reads its outcomes (/cdik/parameter_update_results). The ROS 2 types come from the
project's one module of them, tests/interop/ros2_types.py (the node-graph types of rmw_dds_common included).
"""
import sys
import time
from pathlib import Path

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "interop"))
from ros2_types import (PARAMETER_DOUBLE, PARAMETER_INTEGER, Parameter, ParameterEvent,  # noqa: E402
                        ParameterUpdateResult, ParameterValue, ParticipantEntitiesInfo, default_qos, latched_qos,
                        parameter_events_qos)

MATCH_TIMEOUT_S = 30.0
TAKE_TIMEOUT_S = 15.0


def double_value(value):
    return ParameterValue(type=PARAMETER_DOUBLE, double_value=float(value))


def integer_value(value):
    return ParameterValue(type=PARAMETER_INTEGER, integer_value=int(value))


def _take_one(reader, timeout_s, accept=lambda sample: True):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for sample in reader.take(N=16):
            if accept(sample):
                return sample
        time.sleep(0.005)
    return None


class Peer:
    """Create before the node when its start-up event matters (the events topic is VOLATILE)."""

    def __init__(self, domain):
        self.participant = DomainParticipant(domain)
        p = self.participant
        self.events = DataReader(p, Topic(p, "rt/parameter_events", ParameterEvent), qos=parameter_events_qos())
        self.updates = DataWriter(p, Topic(p, "rt/cdik/parameter_updates", Parameter), qos=default_qos(10))
        self.results = DataReader(p, Topic(p, "rt/cdik/parameter_update_results", ParameterUpdateResult),
                                  qos=default_qos(100))
        self.graph = DataReader(p, Topic(p, "ros_discovery_info", ParticipantEntitiesInfo), qos=latched_qos(1))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.participant = None  # cyclonedds deletes the entities with the last reference

    def event(self, timeout_s=TAKE_TIMEOUT_S):
        """The next ParameterEvent of /cdik (None when none came)."""
        return _take_one(self.events, timeout_s, lambda event: event.node == "/cdik")

    def update_writer_guid(self):
        return self.updates.guid.bytes

    def update(self, name, value):
        """Writes one update on the parameter topic and returns its ParameterUpdateResult."""
        deadline = time.monotonic() + MATCH_TIMEOUT_S
        while (self.updates.get_publication_matched_status().current_count == 0 or
               self.results.get_subscription_matched_status().current_count == 0):
            assert time.monotonic() < deadline, "the node's parameter topic did not match"
            time.sleep(0.01)
        self.updates.write(Parameter(name=name, value=value))
        result = _take_one(self.results, TAKE_TIMEOUT_S, lambda r: r.name == name)
        assert result is not None, f"no ParameterUpdateResult for {name}"
        return result

    def discovery_info(self, accept, timeout_s=MATCH_TIMEOUT_S):
        return _take_one(self.graph, timeout_s, accept)
