"""A Cyclone DDS peer (another vendor, as rclpy on rmw_cyclonedds would be) against cdik's parameter server.

(a) listens to rt/parameter_events with ROS 2's parameter-events QoS,
(b) changes a parameter through the parameter topic (rt/cdik/parameter_updates -> .../parameter_update_results),
(c) changes one through the service topics, writing requests in rmw_fastrtps's payload layout (plain
    SetParameters_Request_ CDR, no request header). Cyclone cannot set related_sample_identity, so the server
    falls back to the request's own sample identity; this side reads rr/cdik/set_parametersReply and, being the
    only client on its domain, matches replies by content.

The server is tests/param_test_server.cpp, started here on the domain in CDIK_PARAM_TEST_DOMAIN.
"""
import os
import selectors
import subprocess
import sys
import time
from pathlib import Path
from typing import List

import pytest
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

# The project's one module of ROS 2 types and QoS (tests/interop/ros2_types.py), shared with the interop suite.
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "interop"))
from ros2_types import (PARAMETER_DOUBLE as DOUBLE, GetParametersRequest, GetParametersResponse,  # noqa: E402
                        ParameterEvent, Parameter, ParameterUpdateResult, SetParametersRequest,
                        SetParametersResponse, default_qos, double_parameter as double)

MATCH_TIMEOUT_S = 20.0
REPLY_TIMEOUT_S = 10.0


def qos(depth: int):
    # RELIABLE + VOLATILE + KEEP_LAST, XCDR1: ROS 2's topic, service and (depth 1000) parameter-events QoS.
    return default_qos(depth)


def wait_until(condition, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.002)


def take_one(reader: DataReader, timeout_s: float = REPLY_TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        samples = reader.take(N=1)
        if samples:
            return samples[0]
        time.sleep(0.002)
    return None


class ServerProcess:
    def __init__(self, domain: int):
        executable = os.environ["CDIK_PARAM_TEST_SERVER"]
        self.process = subprocess.Popen([executable, "--domain", str(domain), "--await-event-reader", "20"],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        # Raw reads on the descriptor: a buffered readline() would hide lines from select().
        self.fd = self.process.stdout.fileno()
        self.selector = selectors.DefaultSelector()
        self.selector.register(self.fd, selectors.EVENT_READ)
        self.buffer = b""
        self.lines: List[str] = []

    def wait_for_line(self, prefix: str, timeout_s: float = MATCH_TIMEOUT_S) -> str:
        deadline = time.monotonic() + timeout_s
        while True:
            while b"\n" in self.buffer:
                raw, self.buffer = self.buffer.split(b"\n", 1)
                line = raw.decode(errors="replace")
                self.lines.append(line)
                if line.startswith(prefix):
                    return line
            left = deadline - time.monotonic()
            if left <= 0 or not self.selector.select(timeout=left):
                break
            chunk = os.read(self.fd, 4096)
            if not chunk:
                break
            self.buffer += chunk
        raise AssertionError(f"the server printed no line starting with {prefix!r}; got {self.lines}")

    def stop(self) -> None:
        self.process.stdin.close()  # the server exits when its stdin closes
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()


@pytest.fixture(scope="module")
def peer():
    domain = int(os.environ.get("CDIK_PARAM_TEST_DOMAIN", "189"))
    participant = DomainParticipant(domain)

    def topic(name, type_):
        return Topic(participant, name, type_)

    endpoints = {
        "events": DataReader(participant, topic("rt/parameter_events", ParameterEvent), qos=qos(1000)),
        "updates": DataWriter(participant, topic("rt/cdik/parameter_updates", Parameter), qos=qos(10)),
        "results": DataReader(participant, topic("rt/cdik/parameter_update_results", ParameterUpdateResult),
                              qos=qos(10)),
        "set_request": DataWriter(participant, topic("rq/cdik/set_parametersRequest", SetParametersRequest),
                                  qos=qos(10)),
        "set_reply": DataReader(participant, topic("rr/cdik/set_parametersReply", SetParametersResponse),
                                qos=qos(10)),
        "get_request": DataWriter(participant, topic("rq/cdik/get_parametersRequest", GetParametersRequest),
                                  qos=qos(10)),
        "get_reply": DataReader(participant, topic("rr/cdik/get_parametersReply", GetParametersResponse),
                                qos=qos(10)),
    }
    # The events reader exists before the server starts, so the VOLATILE start-up event reaches it.
    server = ServerProcess(domain)
    server.wait_for_line("ready")
    for name, endpoint in endpoints.items():
        if isinstance(endpoint, DataWriter):
            wait_until(lambda: endpoint.get_publication_matched_status().current_count > 0, MATCH_TIMEOUT_S, name)
        else:
            wait_until(lambda: endpoint.get_subscription_matched_status().current_count > 0, MATCH_TIMEOUT_S, name)
    yield endpoints, server
    server.stop()


def values_by_name(parameters):
    return {p.name: p.value for p in parameters}


STARTUP_VALUES = {}  # filled by test_a from the start-up event: the defaults come from the declaration


def test_a_startup_event_lists_every_parameter(peer):
    endpoints, _ = peer
    event = take_one(endpoints["events"])
    assert event is not None, "no start-up parameter event"
    assert event.node == "/cdik"
    assert event.changed_parameters == [] and event.deleted_parameters == []
    values = values_by_name(event.new_parameters)
    STARTUP_VALUES.update(values)
    assert values["clearance"].type == DOUBLE and 0.0 <= values["clearance"].double_value <= 0.5
    assert values["horizon"].type == DOUBLE
    assert values["robots"].string_array_value == ["ur10e"]
    assert "pgs_max_iterations" in values and "loop_rate" in values


def test_b_parameter_topic_changes_clearance_and_reports_each_outcome(peer):
    endpoints, server = peer
    writer = endpoints["updates"]
    writer.write(double("clearance", 0.02))
    result = take_one(endpoints["results"])
    assert result is not None, "no parameter update result"
    assert result.name == "clearance" and result.successful, result.reason
    assert result.value.double_value == pytest.approx(0.02)
    # The request id is the update sample's identity: this writer's GUID and its first sequence number.
    assert bytes(result.request_writer_guid) == writer.guid.bytes
    assert result.request_sequence_number == 1
    event = take_one(endpoints["events"])
    assert event is not None and event.node == "/cdik"
    assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.02)]

    writer.write(double("clearance", float("nan")))
    rejected = take_one(endpoints["results"])
    assert rejected is not None and not rejected.successful
    assert "not a number" in rejected.reason
    assert rejected.value.double_value == pytest.approx(0.02)  # the old value stays
    assert rejected.request_sequence_number == 2
    server.wait_for_line("rejected clearance (parameter topic)")


def test_c_service_topics_with_rmw_fastrtps_payloads_and_no_request_id(peer):
    endpoints, _ = peer
    endpoints["set_request"].write(SetParametersRequest(parameters=[double("clearance", 0.015),
                                                                      double("horizon", 5.0)]))
    reply = take_one(endpoints["set_reply"])
    assert reply is not None, "no reply on rr/cdik/set_parametersReply (fallback to the request's identity?)"
    assert [r.successful for r in reply.results] == [True, False]
    assert "parameter 'horizon'" in reply.results[1].reason
    event = take_one(endpoints["events"])
    assert event is not None
    assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.015)]

    endpoints["get_request"].write(GetParametersRequest(names=["clearance", "horizon"]))
    got = take_one(endpoints["get_reply"])
    assert got is not None
    assert [v.double_value for v in got.values] == [pytest.approx(0.015),
                                                    pytest.approx(STARTUP_VALUES["horizon"].double_value)]
