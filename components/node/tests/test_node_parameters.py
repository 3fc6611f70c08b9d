"""Multi-process tests of the node's runtime parameters: the real cdik_node with its parameter server, driven by
the real cdik-param client (the six ROS 2 services), the concurrent test clients of components/parameters, and a
Cyclone DDS Python peer (another vendor: the parameter topic, /parameter_events, ros_discovery_info, and
set_parameters as an rmw_cyclonedds client calls it, the request header in the payload). The node's
/cdik/status is followed through `cdik-listener --status-jsonl` (one JSON line per status as it arrives).

Every test runs on its own DDS domain in 130..135 (see DOMAINS) and waits for conditions (lines in a log or the
status file, matched readers), never a fixed time for discovery.

Run by ctest (components/node/tests/CMakeLists.txt, cdik_node_parameters.<case>) with the executables in
CDIK_NODE_EXE, CDIK_OPERATOR_EXE, CDIK_LISTENER_EXE, CDIK_PARAM_EXE, CDIK_PARAM_TEST_CLIENT_EXE.
"""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))  # cyclone_peer.py, process_support.py
from process_support import finish, process_runner, wait_for_text, write_config  # noqa: E402

NODE = os.environ.get("CDIK_NODE_EXE", "")
OPERATOR = os.environ.get("CDIK_OPERATOR_EXE", "")
LISTENER = os.environ.get("CDIK_LISTENER_EXE", "")
PARAM = os.environ.get("CDIK_PARAM_EXE", "")
PARAM_TEST_CLIENT = os.environ.get("CDIK_PARAM_TEST_CLIENT_EXE", "")
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", Path(__file__).resolve().parents[3]))

pytestmark = pytest.mark.skipif(not (NODE and OPERATOR and LISTENER and PARAM), reason="executables not given")

# One domain per test, 130..135 (the node's parameter tests; test_dds_endpoints uses 136..159, other suites other ranges).
DOMAINS = {
    "test_clearance_change_settles_within_the_horizon": 130,
    "test_every_rejection_keeps_the_old_value_and_reaches_the_status": 131,
    "test_concurrent_clients_get_their_own_replies": 132,
    "test_parameter_events_and_the_parameter_topic": 133,
    "test_cdik_param_commands_against_the_node": 134,
    "test_node_is_cdik_in_ros_discovery_info": 135,
}

PERIOD_S = 1.0 / 125.0
CONTROLLER_PARAMETERS = [
    "clearance", "self_clearance", "chain_clearance", "detection_margin", "loop_rate", "horizon", "position_gain",
    "orientation_gain", "max_tool_speed", "max_tool_angular_speed", "nullspace_gain", "baumgarte_beta",
    "pgs_max_iterations", "pgs_tolerance", "damping", "metric_orientation_length", "metric_inertia_weight",
    "velocity_scaling", "acceleration_scaling", "target_lead", "hold_timeout", "obstacle_timeout",
]
ALL_PARAMETERS = CONTROLLER_PARAMETERS + ["robots", "topics"]
NODE_TOPICS = ["/arm/target_pose", "/octomap_binary", "/cdik/joint_command", "/cdik/status"]


@pytest.fixture
def run(tmp_path, request):
    """Starts processes in tmp_path; whatever is still running at the end is stopped (by its own pid)."""
    yield from process_runner(tmp_path, DOMAINS[request.node.name])


def cdik_param(run, *args, timeout_s=20):
    """One cdik-param call against the node; returns (exit code, stdout + stderr)."""
    result = subprocess.run([PARAM, "--domain", str(run.domain), "--timeout", str(timeout_s), *map(str, args)],
                            capture_output=True, text=True, timeout=timeout_s * 3 + 30)
    return result.returncode, result.stdout + result.stderr


class StatusFile:
    """The node's /cdik/status as cdik-listener --status-jsonl writes it, read as it grows."""

    def __init__(self, path, listener):
        self.path = path
        self.listener = listener
        self.lines = []
        self._offset = 0

    def poll(self):
        if self.path.exists():
            with open(self.path) as handle:
                handle.seek(self._offset)
                chunk = handle.read()
            complete = chunk[:chunk.rfind("\n") + 1]
            self._offset += len(complete)
            self.lines += [json.loads(line) for line in complete.splitlines() if line.strip()]
        return self.lines

    def wait(self, condition, timeout_s, what, start=0):
        """The index of the first status (from `start`) for which condition(status) holds."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            lines = self.poll()
            for index in range(start, len(lines)):
                if condition(lines[index]):
                    return index
            start = max(start, len(lines))
            if self.listener.popen.poll() is not None:
                break
            time.sleep(0.02)
        raise AssertionError(f"no status with {what} within {timeout_s} s; last: {self.lines[-3:]}\n"
                             f"{self.listener.output()}")


def start_node(run, extra="", args=()):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain, extra), *args])
    wait_for_text(node, f"/cdik: serving {len(ALL_PARAMETERS)} parameters", 30)
    return node


def start_status(run):
    path = run.dir / "status.jsonl"
    listener = run("listener", [LISTENER, "--domain", run.domain, "--duration", "0", "--max-run", "170",
                                "--status-jsonl", path, "--wait-first", "90"])
    return StatusFile(path, listener)


def stop_node(node):
    node.signal(signal.SIGINT)
    assert node.wait(20) == 0, node.output()


def face_trajectory(path, seconds=40.0):
    """The tool on the box's +y face (the paper's box, y = -0.68 m), sliding slowly along it (x = +-0.06 m,
    z = 0), tool z into the face: the target is on the surface, so the clearance keeps the tool off it and the
    minimum distance sits at the clearance (README: 10.00 mm at 10 mm)."""
    half = math.sqrt(0.5)
    rows = ["t,chain,x,y,z,qx,qy,qz,qw"]
    for k in range(int(seconds * 125.0) + 1):
        t = k / 125.0
        x = 0.06 * math.sin(2.0 * math.pi * t / 12.0)
        rows.append(f"{t:.3f},arm,{x:.6f},-0.68,0.0,{half:.9f},0.0,0.0,{half:.9f}")
    path.write_text("\n".join(rows) + "\n")
    return path


# --- clearance while tracking along the obstacle -------------------------------------------------------------


def settle_index(status, start, value, tolerance, hold):
    """First index >= start from which `hold` consecutive statuses are within tolerance of value."""
    def settled_from(index):
        lines = status.lines
        if index + hold > len(lines):
            return False
        return all(abs(lines[i]["min_distance_m"] - value) <= tolerance for i in range(index, index + hold))
    deadline = time.monotonic() + 20.0
    while time.monotonic() < deadline:
        status.poll()
        for index in range(start, len(status.lines) - hold + 1):
            if settled_from(index):
                return index
        time.sleep(0.05)
    tail = [round(line["min_distance_m"] * 1e3, 2) for line in status.lines[start:start + 60]]
    raise AssertionError(f"minimum distance did not settle at {value * 1e3:.1f} mm: {tail} (mm)")


def change_clearance(run, status, node, value, change_number, previous):
    """Sets the clearance with cdik-param; returns (adoption cycles, delay us, settle s after adoption)."""
    begin = len(status.poll())
    code, output = cdik_param(run, "set", "clearance", value)
    assert code == 0 and f"set clearance = {value}" in output, output
    adopted = status.wait(lambda s: s["parameter_change"] == change_number, 10, f"parameter change {change_number}",
                          start=begin)
    line = status.lines[adopted]
    cycles = line["parameter_adopted_cycle"] - line["parameter_received_cycle"]
    assert 0 <= cycles <= 2, line
    # Until the loop adopted it, the old clearance held.
    for earlier in status.lines[begin:adopted]:
        if earlier["cycle"] < line["parameter_adopted_cycle"]:
            assert abs(earlier["min_distance_m"] - previous) <= 1.5e-3, earlier
    settled = settle_index(status, adopted, value, 1.0e-3, hold=8)
    settle_s = (status.lines[settled]["cycle"] - line["parameter_adopted_cycle"]) * PERIOD_S
    wait_for_text(node, f"new controller parameters in use (change {change_number}, ", 10)
    return cycles, line["parameter_adoption_delay_us"], settle_s


def test_clearance_change_settles_within_the_horizon(run):
    node = start_node(run)
    status = start_status(run)
    trajectory = face_trajectory(run.dir / "face.csv")
    run("operator", [OPERATOR, "--domain", run.domain, "--trajectory", trajectory])
    # Tracking along the face at the start-up clearance (10 mm).
    first = status.wait(lambda s: s["state"] == "TRACKING", 60, "state TRACKING")
    settle_index(status, first, 0.010, 1.0e-3, hold=8)

    horizon = 0.2  # s, T (the default; baumgarte_beta 1)
    tolerance = 1.0e-3  # m
    margin = 0.3  # s: a shared host's stalls; the status is sampled every 5 cycles (40 ms)
    figures = []
    for number, (value, previous) in enumerate([(0.03, 0.010), (0.015, 0.03), (0.010, 0.015)], start=1):
        cycles, delay_us, settle_s = change_clearance(run, status, node, value, number, previous)
        figures.append((value, cycles, round(delay_us), round(settle_s, 3)))
        if value > previous:
            # Wider: the links are inside the new clearance; Baumgarte (eq. 2) removes the violation over one
            # horizon.
            bound = horizon + margin
        else:
            # Tighter: the tool follows its target (on the face) back in, and the contact lets it approach the
            # new clearance at (distance - clearance) / T: an exponential with time constant T, within the
            # tolerance after T ln(excess / tolerance).
            bound = horizon * math.log((previous - value) / tolerance) + margin
        assert settle_s <= bound, (value, settle_s, bound, figures)
        # Never inside the new clearance (beyond the tolerance) once settled, and still tracking.
        settled = status.poll()[-8:]
        assert min(line["min_distance_m"] for line in settled) >= value - tolerance, settled
        assert settled[-1]["state"] == "TRACKING"
    print("clearance changes (value m, adoption cycles after receipt, receipt->adoption us, settle s):", figures)
    stop_node(node)


# --- rejections ---------------------------------------------------------------------------------------------


def test_every_rejection_keeps_the_old_value_and_reaches_the_status(run):
    from cyclone_peer import Parameter, Peer, integer_value, double_value  # the Cyclone DDS side (this folder)

    node = start_node(run, "startup: {first_pose_wait: 0}\n")
    status = start_status(run)
    status.wait(lambda s: s["cycle"] > 0, 60, "a running loop")

    cases = [
        # (cdik-param arguments, parameter, source, reason fragment)
        (["set", "clearance", "0.9"], "clearance", "set_parameters", "out of the allowed range [0, 0.5]"),
        (["set", "clearance", "abc"], "clearance", "set_parameters", "has type double, got a value of type string"),
        (["set", "clearance", "nan"], "clearance", "set_parameters", "not a number"),
        (["set", "loop_rate", "250"], "loop_rate", "set_parameters", "read-only"),
        (["set", "robots", "[a]"], "robots", "set_parameters", "read-only"),
        (["set", "no_such_parameter", "1.0"], "no_such_parameter", "set_parameters", "not declared"),
        (["set", "hold_timeout", "0.005"], "hold_timeout", "set_parameters", "shorter than the loop period"),
        (["set-atomic", "clearance", "0.02", "horizon", "5.0"], "horizon", "set_parameters_atomically",
         "out of the allowed range"),
        # Combinations (issue 12, point 5): each field within its range, the pair unstable or unsafe.
        (["set", "horizon", "0.006"], "horizon", "set_parameters",
         "overshoots for T < beta dt and diverges for T < beta dt / 2; allowed: horizon >= baumgarte_beta / loop_rate"),
        (["set", "max_tool_speed", "2.0"], "max_tool_speed", "set_parameters",
         "allowed: detection_margin >= max_tool_speed / loop_rate + 1e-9 m (the distance kernel's tolerance) = 0.016 m"),
    ]
    for arguments, name, source, fragment in cases:
        begin = len(status.poll())
        code, output = cdik_param(run, *arguments)
        assert code == 1, f"{arguments}: exit {code}\n{output}"
        assert fragment in output, f"{arguments}: '{fragment}' not in the reply:\n{output}"
        index = status.wait(lambda s: s["last_rejected_input"] == f"parameter {name} ({source})" and
                            fragment in s["last_rejection_reason"], 10, f"the rejection of {arguments}",
                            start=begin)
        assert status.lines[index]["parameter_change"] == 0, "a rejected set reached the loop"
        wait_for_text(node, f"rejected parameter {name} ({source}): ", 10)
    # Each refusal is logged once: by the node's rejection reporter, not a second time by the parameter server.
    log = node.output().splitlines()
    for arguments, name, source, fragment in cases:
        lines = [line for line in log if "rejected" in line and f"{name} ({source})" in line and fragment in line]
        assert len(lines) == 1, (arguments, lines)

    # Atomic means all or nothing: clearance (valid on its own) did not change either.
    code, output = cdik_param(run, "get", "clearance", "horizon", "loop_rate", "hold_timeout")
    assert code == 0, output
    assert "clearance: 0.01\n" in output and "horizon: 0.2\n" in output, output
    assert "loop_rate: 125.0\n" in output and "hold_timeout: 0.012\n" in output, output

    # Over the parameter topic (another vendor, strictly typed): an INTEGER for a DOUBLE, and NaN.
    with Peer(run.domain) as peer:
        for value, fragment in [(integer_value(1), "strictly typed"), (double_value(float("nan")), "not a number")]:
            begin = len(status.poll())
            result = peer.update("clearance", value)
            assert not result.successful and fragment in result.reason, result
            assert result.value.double_value == pytest.approx(0.01), "the old value stays"
            status.wait(lambda s: s["last_rejected_input"] == "parameter clearance (parameter topic)" and
                        fragment in s["last_rejection_reason"], 10, f"the topic rejection '{fragment}'", start=begin)
        # Over set_parameters from Cyclone DDS (rmw_cyclonedds's layout): refused with its reason in the reply,
        # as for cdik-param's request (the same source on the status).
        begin = len(status.poll())
        results = peer.set_parameters(Parameter(name="clearance", value=double_value(0.9)))
        assert [r.successful for r in results] == [False], results
        assert "out of the allowed range [0, 0.5]" in results[0].reason, results
        status.wait(lambda s: s["last_rejected_input"] == "parameter clearance (set_parameters)" and
                    "out of the allowed range" in s["last_rejection_reason"], 10,
                    "the rejection of the Cyclone client's set", start=begin)
    assert status.poll()[-1]["parameter_change"] == 0
    assert status.lines[-1]["rejected_input_count"] >= len(cases) + 3
    stop_node(node)


# --- several clients at once ---------------------------------------------------------------------------------


def test_concurrent_clients_get_their_own_replies(run):
    if not PARAM_TEST_CLIENT:
        pytest.skip("no cdik_param_test_client")
    node = start_node(run, "startup: {first_pose_wait: 0}\n")
    status = start_status(run)
    status.wait(lambda s: s["cycle"] > 0, 60, "a running loop")
    # Each client sets its own parameter to (i + 1) * step and reads it back, 20 rounds, all at once.
    plan = [("clearance", 0.001), ("self_clearance", 0.001), ("horizon", 0.01), ("damping", 0.001)]
    clients = []
    for index, (name, step) in enumerate(plan):
        clients.append(run(f"client{index}", [PARAM_TEST_CLIENT, "--domain", run.domain, "--parameter", name,
                                              "--step", step, "--rounds", 20], stdin=subprocess.PIPE))
    for client in clients:
        wait_for_text(client, "matched", 30)
    for client in clients:
        client.popen.stdin.write(b"go\n")
        client.popen.stdin.flush()
    for client in clients:
        finish(client, 90)
        assert "done replies=40 " in client.output(), client.output()
    # Every accepted set (4 x 20) reached the loop, the last one adopted within 2 cycles of its receipt.
    index = status.wait(lambda s: s["parameter_change"] == 80, 10, "parameter change 80")
    line = status.lines[index]
    assert line["parameter_adopted_cycle"] - line["parameter_received_cycle"] <= 2, line
    code, output = cdik_param(run, "get", *[name for name, _ in plan])
    assert code == 0, output
    for name, step in plan:
        assert f"{name}: {yaml.safe_load(output)[name]}" in output
        assert yaml.safe_load(output)[name] == pytest.approx(20 * step), output
    stop_node(node)


# --- parameter events and the parameter topic ----------------------------------------------------------------


def test_parameter_events_and_the_parameter_topic(run):
    from cyclone_peer import Parameter, Peer, double_value

    with Peer(run.domain) as peer:
        # The events reader exists before the node starts, and the node waits for it (the topic is VOLATILE).
        node = start_node(run, "startup: {first_pose_wait: 0}\n", ["--await-parameter-event-reader", "30"])
        startup = peer.event()
        assert startup is not None, "no start-up parameter event"
        assert startup.node == "/cdik"
        assert startup.changed_parameters == [] and startup.deleted_parameters == []
        values = {p.name: p.value for p in startup.new_parameters}
        assert [p.name for p in startup.new_parameters] == ALL_PARAMETERS
        assert values["clearance"].double_value == pytest.approx(0.01)
        assert values["pgs_max_iterations"].integer_value == 500
        assert values["loop_rate"].double_value == pytest.approx(125.0)
        assert values["robots"].string_array_value == ["arm"]
        assert values["topics"].string_array_value == NODE_TOPICS

        code, output = cdik_param(run, "set", "clearance", "0.02")
        assert code == 0, output
        event = peer.event()
        assert event is not None and event.node == "/cdik" and event.new_parameters == []
        assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.02)]

        # An atomic set is one event; a rejected set publishes none (the next event is the next accepted set).
        code, output = cdik_param(run, "set-atomic", "horizon", "0.3", "self_clearance", "0.004")
        assert code == 0, output
        event = peer.event()
        assert sorted((p.name, p.value.double_value) for p in event.changed_parameters) == [
            ("horizon", 0.3), ("self_clearance", 0.004)]
        code, output = cdik_param(run, "set", "clearance", "0.7")
        assert code == 1, output

        # The parameter topic: the outcome is published, the event follows, the loop adopts it.
        result = peer.update("clearance", double_value(0.025))
        assert result.successful and result.reason == "", result
        assert result.value.double_value == pytest.approx(0.025)
        assert bytes(result.request_writer_guid) == peer.update_writer_guid()
        event = peer.event()
        assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.025)], \
            "a rejected set published an event, or the topic's change none"
        wait_for_text(node, "new controller parameters in use (change 3, ", 10)
        code, output = cdik_param(run, "get", "clearance")
        assert "clearance: 0.025" in output, output

        # set_parameters from Cyclone DDS (rmw_cyclonedds's layout; the reply picked by its header, while
        # cdik-param's replies on the same topic are refused): one event, adopted like any other change.
        results = peer.set_parameters(Parameter(name="clearance", value=double_value(0.03)))
        assert [(r.successful, r.reason) for r in results] == [(True, "")], results
        event = peer.event()
        assert event is not None and event.new_parameters == []
        assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("clearance", 0.03)]
        wait_for_text(node, "new controller parameters in use (change 4, ", 10)
        code, output = cdik_param(run, "get", "clearance")
        assert code == 0 and "clearance: 0.03" in output, output
    stop_node(node)


# --- cdik-param against the node -----------------------------------------------------------------------------


def test_cdik_param_commands_against_the_node(run):
    node = start_node(run, "startup: {first_pose_wait: 0}\n")
    code, output = cdik_param(run, "list")
    assert code == 0 and output.split() == ALL_PARAMETERS, output

    code, output = cdik_param(run, "get", "clearance", "robots", "topics", "pgs_max_iterations")
    assert code == 0, output
    got = yaml.safe_load(output)
    assert got == {"clearance": 0.01, "robots": ["arm"], "topics": NODE_TOPICS, "pgs_max_iterations": 500}, output

    code, output = cdik_param(run, "set", "horizon", "1")  # typed as the declared DOUBLE: 1.0
    assert code == 0 and "set horizon = 1.0" in output, output
    code, output = cdik_param(run, "set", "clearance", "0.02", "pgs_max_iterations", "800")
    assert code == 0, output
    wait_for_text(node, "new controller parameters in use (change 3, ", 10)

    code, output = cdik_param(run, "describe", "clearance", "loop_rate", "robots")
    assert code == 0, output
    described = yaml.safe_load(output)
    assert described["clearance"]["type"] == "double"
    assert "unit: m" in described["clearance"]["constraints"]
    assert described["clearance"]["floating_point_range"] == [0.0, 0.5]
    assert described["clearance"]["read_only"] is False
    assert described["loop_rate"]["read_only"] is True
    assert described["robots"]["type"] == "string array" and described["robots"]["read_only"] is True

    code, output = cdik_param(run, "dump")
    assert code == 0, output
    dumped = yaml.safe_load(output)["parameters"]
    assert list(dumped) == CONTROLLER_PARAMETERS, dumped
    assert dumped["clearance"] == 0.02 and dumped["horizon"] == 1.0 and dumped["pgs_max_iterations"] == 800
    assert "#   robots: [\"arm\"]" in output, output
    # The dump is a parameters: section a node config loads.
    config = run.dir / "from_dump.yaml"
    config.write_text(f"dds: {{domain_id: {run.domain}}}\n{output}")
    check = run("check", [NODE, "--config", config, "--check-config"])
    assert check.wait(30) == 0, check.output()
    stop_node(node)


# --- the node graph ------------------------------------------------------------------------------------------


def test_node_is_cdik_in_ros_discovery_info(run):
    from cyclone_peer import Peer

    with Peer(run.domain) as peer:
        node = start_node(run, "startup: {first_pose_wait: 0}\n")
        wait_for_text(node, "DDS participant ", 10)
        guid_text = node.output().split("DDS participant ", 1)[1].split()[0]  # "<24 hex prefix>.000001c1"
        # The announcement grows as entities are created (the node's topics, then the parameter server's), as
        # rmw does it: the sample to check is the one with the parameter server's entities in it.
        def complete(sample):
            return any(n.node_name == "cdik" and len(n.writer_gid_seq) >= 8 + 2 for n in sample.node_entities_info_seq)

        info = peer.discovery_info(complete)
        assert info is not None, "no ros_discovery_info sample naming cdik with the parameter server's writers"
        assert bytes(info.gid.data).hex()[:24] == guid_text.split(".")[0], (bytes(info.gid.data).hex(), guid_text)
        nodes = [(n.node_namespace, n.node_name) for n in info.node_entities_info_seq]
        assert nodes == [("/", "cdik")], nodes
        entities = info.node_entities_info_seq[0]
        # The parameter server's 7 readers and 8 writers, and the node's own: the pose topic's two readers (with
        # and without a deadline) + the map reader, command + status writers; every gid of this participant.
        assert len(entities.reader_gid_seq) == 7 + 3, entities
        assert len(entities.writer_gid_seq) == 8 + 2, entities
        for gid in list(entities.reader_gid_seq) + list(entities.writer_gid_seq):
            assert bytes(gid.data).hex()[:24] == guid_text.split(".")[0]
    stop_node(node)
