"""A Cyclone DDS peer of the node for test_node_parameters.py (another vendor, as rclpy on rmw_cyclonedds would
be): reads /parameter_events and ros_discovery_info, writes the vendor-neutral parameter topic
(/cdik/parameter_updates) and reads its outcomes (/cdik/parameter_update_results), and calls set_parameters as an
rmw_cyclonedds client does (the request header {guid, seq} in front of request and reply, the reply picked by
it: ros2_types.ServiceClient). The ROS 2 types come from the project's one module of them,
tests/interop/ros2_types.py (the node-graph types of rmw_dds_common included).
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
                        ParameterUpdateResult, ParameterValue, ParticipantEntitiesInfo, ServiceClient,
                        SetParametersRequestWithHeader, SetParametersResponseWithHeader, default_qos, latched_qos,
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
        self.set_client = ServiceClient(p, "/cdik", "set_parameters", SetParametersRequestWithHeader,
                                        SetParametersResponseWithHeader)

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

    def set_parameters(self, *parameters):
        """Calls /cdik/set_parameters with these rcl_interfaces Parameters; returns the SetParametersResult list of
        the reply that carries this request's header (the only one this client takes)."""
        deadline = time.monotonic() + MATCH_TIMEOUT_S
        while not self.set_client.matched():
            assert time.monotonic() < deadline, "the node's set_parameters service did not match"
            time.sleep(0.01)
        client = self.set_client
        seq = client.send(parameters=list(parameters))
        reply = client.take_reply(seq, TAKE_TIMEOUT_S)
        # cdik-param's replies (rmw_fastrtps layout, same reply topic) reach this reader too and are not taken.
        assert reply is not None, f"no set_parameters reply with header {client.guid:#x}/{seq} (refused: " \
                                  f"{client.not_taken})"
        return reply.results

    def discovery_info(self, accept, timeout_s=MATCH_TIMEOUT_S):
        return _take_one(self.graph, timeout_s, accept)
