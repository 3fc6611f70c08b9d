"""A Cyclone DDS peer (another vendor, as rclpy on rmw_cyclonedds would be) against cdik's parameter server.

(a) listens to rt/parameter_events with ROS 2's parameter-events QoS,
(b) changes a parameter through the parameter topic (rt/cdik/parameter_updates -> .../parameter_update_results),
(c) sets and gets parameters through the service topics as an rmw_cyclonedds client does: each request carries
    the 16-byte header {guid, seq} (ros2_types.WITH_REQUEST_HEADER), the server (which tells the RMWs apart by
    the writer's vendor) echoes it in front of the response, and the client takes a reply only when the header
    is its own (ros2_types.ServiceClient);
(d) two Cyclone clients of one service with different guids, standing for two processes (a participant each, both
    numbering their requests from 1), requesting at once: every reply reaches both readers, and each client takes
    its own (by guid, and by sequence number among its own requests) and refuses the other's, which carries the
    same sequence number.

The server is tests/param_test_server.cpp, started here on the domain in CDIK_PARAM_TEST_DOMAIN.
"""
import itertools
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
from ros2_types import (PARAMETER_DOUBLE as DOUBLE, GetParametersRequestWithHeader,  # noqa: E402
                        GetParametersResponseWithHeader, ParameterEvent, Parameter, ParameterUpdateResult,
                        ServiceClient, SetParametersRequestWithHeader, SetParametersResponseWithHeader, default_qos,
                        double_parameter as double)

MATCH_TIMEOUT_S = 20.0
REPLY_TIMEOUT_S = 10.0
# The guid of test_d's client b, chosen (the other clients use their writers' instance handles, as rmw_cyclonedds
# does): eight different bytes and the top bit set, so a reply whose header was byte-swapped, truncated or read as
# signed does not carry it.
OTHER_GUID = 0xF0E1D2C3B4A59687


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
        "set": ServiceClient(participant, "/cdik", "set_parameters", SetParametersRequestWithHeader,
                             SetParametersResponseWithHeader),
        "get": ServiceClient(participant, "/cdik", "get_parameters", GetParametersRequestWithHeader,
                             GetParametersResponseWithHeader),
    }
    # For test_d, two more processes' clients of get_parameters (each in its own participant and counting its
    # requests from 1, as two rclpy nodes on rmw_cyclonedds in two processes would), so their sequence numbers
    # are the same and only the guid tells their replies apart.
    process_a, process_b = DomainParticipant(domain), DomainParticipant(domain)
    endpoints["a_get"] = ServiceClient(process_a, "/cdik", "get_parameters", GetParametersRequestWithHeader,
                                       GetParametersResponseWithHeader, sequence_numbers=itertools.count(1))
    endpoints["b_get"] = ServiceClient(process_b, "/cdik", "get_parameters", GetParametersRequestWithHeader,
                                       GetParametersResponseWithHeader, guid=OTHER_GUID,
                                       sequence_numbers=itertools.count(1))
    # The events reader exists before the server starts, so the VOLATILE start-up event reaches it.
    server = ServerProcess(domain)
    server.wait_for_line("ready")
    for name, endpoint in endpoints.items():
        if isinstance(endpoint, ServiceClient):
            wait_until(endpoint.matched, MATCH_TIMEOUT_S, name)
        elif isinstance(endpoint, DataWriter):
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


def test_c_service_topics_in_rmw_cyclonedds_layout_echo_the_request_header(peer):
    endpoints, _ = peer
    setter = endpoints["set"]
    assert setter.guid == setter.writer.instance_handle % 2**64  # what rmw_cyclonedds puts in the header
    seq = setter.send(parameters=[double("clearance", 0.015), double("horizon", 5.0)])
    reply = setter.take_reply(seq, REPLY_TIMEOUT_S)
    # Taken only when the header echoes this client's guid and seq: None is a reply that never came or came
    # without the header (e.g. answered in rmw_fastrtps's layout).
    assert reply is not None, f"no reply with header {setter.guid:#x}/{seq} (refused: {setter.not_taken})"
    assert setter.not_taken == [], "a reply this client did not ask for (the only client of set_parameters)"
    assert [r.successful for r in reply.results] == [True, False]
    assert "parameter 'horizon'" in reply.results[1].reason
    event = take_one(endpoints["events"])
    assert event is not None
    assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.015)]

    getter = endpoints["get"]
    got = getter.call(REPLY_TIMEOUT_S, names=["clearance", "horizon"])
    assert got is not None, f"no get_parameters reply with this client's header (refused: {getter.not_taken})"
    assert [v.double_value for v in got.values] == [pytest.approx(0.015),
                                                    pytest.approx(STARTUP_VALUES["horizon"].double_value)]


def values_of(reply):
    return [v.double_value for v in reply.values]


def test_d_two_concurrent_cyclone_clients_each_take_only_their_own_reply(peer):
    endpoints, _ = peer
    a, b = endpoints["a_get"], endpoints["b_get"]
    assert a.guid != b.guid
    horizon = pytest.approx(STARTUP_VALUES["horizon"].double_value)
    clearance = pytest.approx(0.015)  # set by test_c
    # The names differ per request, so the replies differ in content, which the clients never look at: only the
    # header picks a reply.

    # At once: both requests are out before either reply is read, both with sequence number 1. The server answers
    # both on its one reply writer, so each reader receives both replies.
    assert (a.send(names=["clearance"]), b.send(names=["horizon", "clearance", "horizon"])) == (1, 1)
    got_a, got_b = a.take_reply(1, REPLY_TIMEOUT_S), b.take_reply(1, REPLY_TIMEOUT_S)
    assert got_a is not None, f"no reply with header {a.guid:#x}/1 (refused: {a.not_taken})"
    assert got_b is not None, f"no reply with header {OTHER_GUID:#x}/1 (refused: {b.not_taken})"
    assert values_of(got_a) == [clearance] and values_of(got_b) == [horizon, clearance, horizon]
    assert (got_b.guid, got_b.seq) == (OTHER_GUID, 1)  # echoed unchanged, all 64 bits

    # Both readers are now matched by the server's writer (it replied to each). b's reply to its request 2 is
    # written before a sends its request 2, so it is ahead of a's own reply in a's reader: the same sequence
    # number, another guid, refused.
    assert b.send(names=["horizon"]) == 2
    got_b = b.take_reply(2, REPLY_TIMEOUT_S)
    assert got_b is not None and values_of(got_b) == [horizon], got_b
    assert a.send(names=["clearance", "clearance"]) == 2
    got_a = a.take_reply(2, REPLY_TIMEOUT_S)
    assert got_a is not None and values_of(got_a) == [clearance, clearance], f"{got_a} (refused: {a.not_taken})"
    assert (OTHER_GUID, 2, 1) in [(r.guid, r.seq, len(r.values)) for r in a.not_taken], a.not_taken
    # And the other way round: b, asked once more for its number 2, refuses a's reply with that number.
    assert b.take_reply(2, 2.0) is None, "took the reply to the other client's request 2"
    assert (a.guid, 2, 2) in [(r.guid, r.seq, len(r.values)) for r in b.not_taken], b.not_taken

    # Its own guid but an earlier sequence number is not the reply waited for either (it arrives first: the
    # server answers in order on one writer).
    assert (a.send(names=["horizon", "horizon", "horizon", "horizon"]), a.send(names=["horizon"])) == (3, 4)
    got_a = a.take_reply(4, REPLY_TIMEOUT_S)
    assert got_a is not None and values_of(got_a) == [horizon], got_a
    assert (a.guid, 3, 4) in [(r.guid, r.seq, len(r.values)) for r in a.not_taken], a.not_taken
    # Nothing refused had a header no client sent (test_c's client also reads these replies).
    known = {a.guid, OTHER_GUID, endpoints["get"].guid}
    assert all(r.guid in known for r in a.not_taken + b.not_taken), "a reply with a garbled header"
