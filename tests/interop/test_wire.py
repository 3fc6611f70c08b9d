"""Wire check: the CDR bytes cdik publishes equal the Python side's own encoding of the same ROS 2 message.

A Cyclone DDS reader (another vendor, as rmw_cyclonedds) takes the *serialized* samples as they came off the
wire, encapsulation header included: PoseStamped from cdik-operator, JointState (joint commands) and
ParameterEvent (the start-up event with every parameter, and a change event) from cdik_node. Each is decoded
with ros2_types.py (written from the ROS definitions, not from cdik's IDL) and encoded again by cyclonedds'
serializer; the two byte strings must be equal, header, padding and all. The decoded content is checked too, so
equal bytes cannot come from a message the Python side misread.
"""
import os
import signal

from cyclonedds._clayer import ddspy_take
from cyclonedds.core import InstanceState, SampleState, ViewState
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

import scenario
from ros2_types import (PARAMETER_INTEGER, JointState, Parameter, ParameterEvent, ParameterUpdateResult,
                        ParameterValue, PoseStamped, default_qos, double_parameter, parameter_events_qos,
                        sensor_data_qos)
from scenario import Host, Processes, wait_for

DOMAIN = 208 + os.getpid() % 6  # 208..213
XCDR1_LE = b"\x00\x01\x00\x00"  # CDR_LE encapsulation, options 0


def take_raw(reader, n=64):
    """[(wire bytes, decoded sample)] of the valid samples waiting in `reader`."""
    mask = SampleState.Any | ViewState.Any | InstanceState.Any
    out = []
    for data, info in ddspy_take(reader._ref, mask, n):
        if info.valid_data:
            out.append((bytes(data), reader.topic.data_type.deserialize(data)))
    return out


def collect(reader, count, timeout, what, processes):
    samples = []
    wait_for(lambda: samples.extend(take_raw(reader)) or len(samples) >= count, timeout, what, processes)
    return samples


def assert_same_bytes(what, samples):
    assert samples, f"no {what} received"
    for wire, message in samples:
        assert wire[:4] == XCDR1_LE, f"{what}: encapsulation {wire[:4].hex()} is not XCDR1 little endian"
        python = message.serialize()
        # Fast DDS pads a payload to a multiple of 4 bytes with zeros (a message that ends in a bool or a string
        # does not end on one) and leaves the encapsulation options 0; CDR readers ignore what follows the message.
        padding = len(wire) - len(python)
        if 0 < padding < 4 and len(wire) % 4 == 0 and wire[len(python):] == bytes(padding):
            wire = wire[:len(python)]
        assert python == wire, (f"{what}: cdik's bytes differ from the Python encoding of the same message\n"
                                f"  cdik:   {wire.hex()}\n  python: {python.hex()}\n  message: {message}")


def test_wire_bytes_equal_python_encoding(tmp_path):
    scenario.require_executables()
    dp = DomainParticipant(DOMAIN)
    poses = DataReader(dp, Topic(dp, "rt/arm/target_pose", PoseStamped), qos=sensor_data_qos(100))
    commands = DataReader(dp, Topic(dp, "rt/cdik/joint_command", JointState), qos=sensor_data_qos(100))
    events = DataReader(dp, Topic(dp, "rt/parameter_events", ParameterEvent), qos=parameter_events_qos())
    updates = DataWriter(dp, Topic(dp, "rt/cdik/parameter_updates", Parameter), qos=default_qos(10))
    results = DataReader(dp, Topic(dp, "rt/cdik/parameter_update_results", ParameterUpdateResult),
                         qos=default_qos(10))
    procs = Processes(tmp_path)
    try:
        config = tmp_path / "cdik.yaml"
        config.write_text(f"dds: {{domain_id: {DOMAIN}}}\n")
        node = procs.start("node", [scenario.NODE, "--config", config, "--await-parameter-event-reader", "20"], Host())
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", DOMAIN, "--duration", "2"], Host())
        pose_samples = collect(poses, 50, 60, "PoseStamped from cdik-operator", [node])
        assert_same_bytes("PoseStamped", pose_samples)
        command_samples = collect(commands, 50, 60, "JointState from cdik_node", [node])
        assert_same_bytes("JointState", command_samples)
        # The start-up event (every parameter: integers, doubles, string arrays) when this reader matched the
        # node's writer in time (it is VOLATILE, see scenario.check_scenario); the change events always.
        scenario.wait_for(lambda: updates.get_publication_matched_status().current_count > 0, 30,
                          "the parameter topic reader (is the parameter server in the node?)", [node])
        startup = take_raw(events)
        updates.write(double_parameter("clearance", 0.0125))
        updates.write(Parameter(name="pgs_max_iterations", value=ParameterValue(type=PARAMETER_INTEGER,
                                                                                  integer_value=321)))
        change = collect(events, 2, 30, "the ParameterEvents of two changes", [node])
        startup += [c for c in change if c[1].new_parameters]
        change = [c for c in change if c[1].changed_parameters]
        assert operator.wait(60) == 0, operator.output()
        assert node.stop(signal.SIGINT, 20) == 0, node.output()
    finally:
        procs.stop_all()
    assert_same_bytes("ParameterEvent", startup + change)
    # The content the bytes carry, as a ROS 2 node reads it.
    pose = pose_samples[-1][1]
    assert pose.header.frame_id == "world" and abs(sum(v * v for v in (
        pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z, pose.pose.orientation.w)) - 1) < 1e-6
    command = command_samples[-1][1]
    assert list(command.name) == scenario.UR_JOINTS and len(command.position) == len(command.velocity) == 6
    if startup:
        first = startup[0][1]
        assert first.node == "/cdik" and {p.name for p in first.new_parameters} >= {"clearance", "horizon", "robots"}
        kinds = {p.value.type for p in first.new_parameters}
        assert {2, 3, 9} <= kinds, f"the start-up event should carry integer, double and string-array values: {kinds}"
    print(f"ParameterEvents compared: {len(startup)} start-up, {len(change)} change")
    changed = [(p.name, p.value.type, p.value.double_value, p.value.integer_value)
               for _, event in change for p in event.changed_parameters]
    assert changed == [("clearance", 3, 0.0125, 0), ("pgs_max_iterations", 2, 0.0, 321)], changed
    assert all(event.node == "/cdik" for _, event in change)
