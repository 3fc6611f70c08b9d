"""Faults injected while an operator streams (issue 15 point 1), against the real node and the project's tools:

- a second operator publishing poses beside the first: one publisher drives a chain (pose_ownership.hpp); the
  second's poses are refused ("second publisher") while the first streams, the pose-triggered loop keeps the
  first's 125 Hz (it once ran at 292 Hz on two operators' poses), and when the first stops the second takes over
  after input.operator_handover;
- kill -9 of the operator: the node holds within one deadline, and follows again when an operator returns; no
  command over the joint velocity limits or within clearance - 0.3 mm (every command measured by cdik-listener's
  independent distance check);
- 100 Hz parameter spam, valid and invalid values alternating: the loop keeps its 125 Hz, no overrun;
- a CPU hog on both cores: late wake-ups are logged as the host's, and still no unsafe command;
- kill -9 of the obstacle publisher (10 Hz maps, obstacles.on_stale: hold): the map turns stale after
  obstacle_timeout and the node holds with that reason, then follows again when a publisher returns;
- kill -9 of the node under a running robot (state.source: joint_states; the robot is a position-controlled
  simulation here that reports the commanded positions as /joint_states): the restarted node starts from the measured
  state, and its first commands do not jump from it;
- a network partition between the operator's host and the node's (two network namespaces, the link cut for 2 s):
  the node holds within a deadline of the cut, and follows the operator again when the link heals.
DDS domains 166..172.
"""
import json
import math
import multiprocessing
import os
import signal
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[0] / "interop"))
import scenario  # noqa: E402
from scenario import Host, Processes  # noqa: E402

DOMAIN_TWO_OPERATORS, DOMAIN_KILLED_OPERATOR, DOMAIN_PARAMETER_SPAM, DOMAIN_CPU_HOG = 166, 167, 168, 169
DOMAIN_KILLED_MAPS, DOMAIN_KILLED_NODE, DOMAIN_PARTITION = 170, 171, 172
MAP_PUBLISHER = os.environ.get("CDIK_MAP_PUBLISHER_EXE", "")
FAR_BOX = "0.6,0.6,0.6,0.7,0.7,0.7"  # m: a map the path never comes near (the fault is its staleness)
CLEARANCE_M = 0.010          # ur10e_box's clearance
DISTANCE_TOLERANCE_M = 0.0003  # issue 15: never within clearance - 0.3 mm
MAX_JOINT_SPEED = math.pi    # rad/s: the UR10e's fastest joint limit (wrists; the others are 2.094)
CYCLE_S, DEADLINE_S = 0.008, 0.012


def start_node(procs, directory, domain, extra=""):
    config = directory / "cdik.yaml"
    config.write_text(f"dds: {{domain_id: {domain}}}\nstartup: {{first_pose_wait: 0}}\n{extra}")
    node = procs.start("node", [scenario.NODE, "--config", config], Host())
    scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
    return node


def start_listener(procs, directory, domain, seconds):
    summary, statuses = directory / "listener.json", directory / "status.jsonl"
    listener = procs.start("listener", [scenario.LISTENER, "--domain", domain, "--duration", seconds, "--wait-first",
                                        "30", "--summary-json", summary, "--status-jsonl", statuses,
                                        "--scene", "ur10e_box"], Host())
    return listener, summary, statuses


def assert_safe(result):
    """Every command within the velocity limits and, measured independently, outside clearance - 0.3 mm."""
    assert result["max_velocity"] <= MAX_JOINT_SPEED + 1e-9, result
    assert result["independent_commands_measured"] == result["commands"], result
    assert result["independent_min_distance_m"] >= CLEARANCE_M - DISTANCE_TOLERANCE_M, result


def status_lines(path):
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip().startswith("{")]


def hold_and_resume(lines, fault_t, back_t, what):
    """Checks the statuses (cdik-listener --status-jsonl) around a fault at monotonic `fault_t` that ends at
    `back_t`: TRACKING before it, HOLDING within one deadline (the last pose came at most one period before the
    fault) plus the cycle that notices it, HOLDING until `back_t`, TRACKING after. Returns (ms from the fault to the
    hold, the first TRACKING status after `back_t`)."""
    before = [s for s in lines if s["t_s"] < fault_t]
    assert before and before[-1]["state"] == "TRACKING", before[-3:]
    # The loop's cycle at the fault, from the last status before it (125 Hz).
    cycle_at_fault = before[-1]["cycle"] + (fault_t - before[-1]["t_s"]) / CYCLE_S
    first_hold = next(s for s in lines if s["t_s"] >= fault_t and s["state"] == "HOLDING")
    hold_after_ms = (first_hold["cycle"] - cycle_at_fault) * CYCLE_S * 1e3
    # Bound: the deadline, the cycle that notices, and one more for the status's delivery (the cycle at the fault is
    # estimated from a status's receipt time; the tests publish a status every cycle, status.rate 125).
    assert hold_after_ms <= (DEADLINE_S + 3 * CYCLE_S) * 1e3, f"HOLDING {hold_after_ms:.1f} ms after the {what}"
    held = [s for s in lines if fault_t + 0.1 < s["t_s"] < back_t]
    assert held and all(s["state"] == "HOLDING" for s in held), [s["state"] for s in held][:5]
    resumed = next((s for s in lines if s["t_s"] > back_t and s["state"] == "TRACKING"), None)
    assert resumed is not None, f"no TRACKING after the {what} ended"
    return hold_after_ms, resumed


def test_a_second_operator_is_refused_until_the_first_falls_silent(tmp_path):
    scenario.require_executables()
    procs = Processes(tmp_path)
    config = tmp_path / "cdik.yaml"
    config.write_text(f"dds: {{domain_id: {DOMAIN_TWO_OPERATORS}}}\nloop: {{trigger: pose}}\n"
                      "input: {operator_handover: 0.25}\nstartup: {first_pose_wait: 0}\n")
    summary = tmp_path / "listener.json"
    try:
        node = procs.start("node", [scenario.NODE, "--config", config], Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
        listener = procs.start("listener", [scenario.LISTENER, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "7",
                                            "--wait-first", "30", "--summary-json", summary], Host())
        first = procs.start("first", [scenario.OPERATOR, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "4"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING on the first operator", [node])
        time.sleep(0.5)
        second_started = time.monotonic()
        second = procs.start("second", [scenario.OPERATOR, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "6",
                                        "--no-wait-command"], Host())
        assert first.wait(60) == 0, first.output()
        first_ended = time.monotonic()
        assert listener.wait(60) == 0, listener.output()
        second.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    log = node.output()
    refusals = [line for line in log.splitlines() if "rejected /arm/target_pose: second publisher: publisher" in line]
    assert refusals, f"the second operator's poses were not refused:\n{log}"
    rejections = "\n".join(result["rejections"])
    assert "/arm/target_pose: second publisher" in rejections, rejections
    # One pose stream drives the pose-triggered loop: not two (250 Hz), whatever the second sends.
    assert result["rate_hz"] <= 135.0, result
    # The first stops: the node holds, then follows the second.
    states = result["states"]
    assert "HOLDING" in states, states
    assert "TRACKING" in states[states.index("HOLDING"):], f"the second operator did not take over: {states}"
    print(f"refused: {refusals[0]}\nlistener {result['rate_hz']:.1f} Hz, states {states}; second started "
          f"{first_ended - second_started:.2f} s before the first's end")


def test_kill_9_of_the_operator_holds_within_a_deadline_and_resumes(tmp_path):
    scenario.require_executables()
    procs = Processes(tmp_path)
    domain = DOMAIN_KILLED_OPERATOR
    try:
        node = start_node(procs, tmp_path, domain, "status: {rate: 125}\n")
        listener, summary, statuses = start_listener(procs, tmp_path, domain, 7)
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", "20"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING", [node])
        time.sleep(1.5)  # the path is moving (1 s dwell first)
        operator.popen.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        operator.popen.wait()
        time.sleep(1.0)
        returned = time.monotonic()
        again = procs.start("again", [scenario.OPERATOR, "--domain", domain, "--duration", "3", "--no-wait-command"],
                            Host())
        assert listener.wait(60) == 0, listener.output()
        again.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    hold_after_ms, _ = hold_and_resume(status_lines(statuses), killed, returned, "kill")
    assert_safe(result)
    print(f"kill -9: HOLDING {hold_after_ms:.1f} ms after the kill; resumed; {result['commands']} commands at "
          f"{result['rate_hz']:.1f} Hz, max |qd| {result['max_velocity']:.3f} rad/s, independent min distance "
          f"{result['independent_min_distance_m'] * 1e3:.2f} mm")


def spam_parameters(domain, seconds, counts):
    """100 Hz of rcl_interfaces/Parameter on /cdik/parameter_updates: clearance 0.010 and -1 alternating."""
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic
    import ros2_types as t
    dp = DomainParticipant(domain)
    writer = DataWriter(dp, Topic(dp, "rt/cdik/parameter_updates", t.Parameter), qos=t.default_qos(10))
    deadline = time.monotonic() + 20
    while writer.get_publication_matched_status().current_count == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    start = time.monotonic()
    tick = 0
    while time.monotonic() - start < seconds:
        value = 0.010 if tick % 2 == 0 else -1.0
        writer.write(t.Parameter(name="clearance", value=t.ParameterValue(type=t.PARAMETER_DOUBLE,
                                                                         double_value=value)))
        counts["written"] = counts.get("written", 0) + 1
        tick += 1
        time.sleep(max(0.0, start + tick * 0.01 - time.monotonic()))


def test_100_hz_parameter_spam_leaves_the_loop_unaffected(tmp_path):
    scenario.require_executables()
    pytest = __import__("pytest")
    pytest.importorskip("cyclonedds")
    procs = Processes(tmp_path)
    domain = DOMAIN_PARAMETER_SPAM
    counts = {}
    try:
        node = start_node(procs, tmp_path, domain)
        listener, summary, _ = start_listener(procs, tmp_path, domain, 5)
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", "8"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING", [node])
        spam_parameters(domain, 4.0, counts)
        assert listener.wait(60) == 0, listener.output()
        operator.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    assert counts["written"] >= 350, counts
    assert 124.0 <= result["rate_hz"] <= 126.0 and result["overruns"] == 0, result
    assert result["gaps_over_deadline"] <= 3, result
    assert result["rejected_inputs"] >= counts["written"] // 2 - 10, (counts, result["rejected_inputs"])
    assert_safe(result)
    print(f"{counts['written']} parameter updates in 4 s (half refused: {result['rejected_inputs']} rejections); "
          f"commands {result['rate_hz']:.1f} Hz, {result['gaps_over_deadline']} gaps over the deadline, "
          f"{result['overruns']} overruns")


def burn(seconds):
    end = time.monotonic() + seconds
    x = 0
    while time.monotonic() < end:
        x += 1


def test_a_cpu_hog_on_both_cores_never_makes_a_command_unsafe(tmp_path):
    scenario.require_executables()
    procs = Processes(tmp_path)
    domain = DOMAIN_CPU_HOG
    try:
        node = start_node(procs, tmp_path, domain)
        listener, summary, _ = start_listener(procs, tmp_path, domain, 6)
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", "9"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING", [node])
        time.sleep(1.0)
        hogs = [multiprocessing.Process(target=burn, args=(3.0,)) for _ in range(2 * (os.cpu_count() or 2))]
        for hog in hogs:
            hog.start()
        for hog in hogs:
            hog.join()
        assert listener.wait(60) == 0, listener.output()
        operator.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    log = node.output()
    late = [line for line in log.splitlines() if "late (host stall, not cdik's compute)" in line]
    assert_safe(result)
    print(f"CPU hog ({2 * (os.cpu_count() or 2)} busy processes for 3 s): {result['commands']} commands at "
          f"{result['rate_hz']:.1f} Hz, {result['gaps_over_deadline']} gaps over the deadline, overruns "
          f"{result['overruns']}, holds {result['holds']}, {len(late)} late-wake-up log lines; max |qd| "
          f"{result['max_velocity']:.3f} rad/s, independent min distance "
          f"{result['independent_min_distance_m'] * 1e3:.2f} mm")


def test_kill_9_of_the_obstacle_publisher_holds_as_configured(tmp_path):
    scenario.require_executables()
    pytest = __import__("pytest")
    if not MAP_PUBLISHER:
        pytest.skip("CDIK_MAP_PUBLISHER_EXE not given")
    procs = Processes(tmp_path)
    domain = DOMAIN_KILLED_MAPS
    timeout_s = 0.5
    try:
        node = start_node(procs, tmp_path, domain,
                          f"parameters: {{obstacle_timeout: {timeout_s}}}\nobstacles: {{on_stale: hold}}\n")
        listener, summary, statuses = start_listener(procs, tmp_path, domain, 8)
        maps = procs.start("maps", [MAP_PUBLISHER, "--domain", domain, "--box", FAR_BOX, "--count", "0", "--rate",
                                    "10", "--duration", "30"], Host())
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", "12"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING", [node])
        time.sleep(1.5)
        maps.popen.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        maps.popen.wait()
        scenario.wait_for(lambda: "is stale (" in node.output(), 10, "the stale map", [node])
        time.sleep(1.0)
        returned = time.monotonic()
        again = procs.start("maps_again", [MAP_PUBLISHER, "--domain", domain, "--box", FAR_BOX, "--count", "0",
                                           "--rate", "10", "--duration", "2"], Host())
        assert listener.wait(60) == 0, listener.output()
        again.wait(60)
        operator.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    lines = status_lines(statuses)
    held = [s for s in lines if killed + timeout_s + 0.15 < s["t_s"] < returned]
    assert held and all(s["state"] == "HOLDING" for s in held), [s["state"] for s in held][:5]
    first_hold = next(s for s in lines if s["t_s"] > killed and s["state"] == "HOLDING")
    assert first_hold["t_s"] - killed <= timeout_s + 0.15, first_hold["t_s"] - killed
    assert any(s["state"] == "TRACKING" for s in lines if s["t_s"] > returned), "no resume with fresh maps"
    assert "is fresh again" in node.output(), node.output()
    assert_safe(result)
    print(f"obstacle publisher kill -9: HOLDING {(first_hold['t_s'] - killed) * 1e3:.0f} ms after (obstacle_timeout "
          f"{timeout_s} s + the last map's age), resumed with fresh maps; {result['commands']} commands at "
          f"{result['rate_hz']:.1f} Hz, min distance {result['independent_min_distance_m'] * 1e3:.2f} mm")


class PositionControlledRobot:
    """A robot that goes where it is commanded: /joint_states at 125 Hz with the last commanded positions (from
    scenario.INITIAL_Q until the first command). Its own Cyclone DDS participant, in a thread of this process."""

    def __init__(self, domain):
        import threading
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic
        import ros2_types as t
        self.t = t
        dp = DomainParticipant(domain)
        self.commands = DataReader(dp, Topic(dp, "rt/cdik/joint_command", t.JointState), qos=t.sensor_data_qos())
        self.states = DataWriter(dp, Topic(dp, "rt/joint_states", t.JointState), qos=t.sensor_data_qos())
        self.q = list(scenario.INITIAL_Q)
        self.commanded = 0
        self.received = []  # every command's positions, in order
        self.running = True
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        from cyclonedds.sub import InvalidSample
        start, tick = time.monotonic(), 0
        while self.running:
            for command in self.commands.take(N=64):
                if not isinstance(command, InvalidSample) and len(command.position) == len(self.q):
                    self.q = list(command.position)
                    self.received.append(self.q)
                    self.commanded += 1
            now_ns = time.time_ns()
            self.states.write(self.t.JointState(
                header=self.t.Header(stamp=self.t.Time(sec=now_ns // 1_000_000_000, nanosec=now_ns % 1_000_000_000)),
                name=list(scenario.UR_JOINTS), position=list(self.q), velocity=[0.0] * len(self.q)))
            tick += 1
            time.sleep(max(0.0, start + tick / 125.0 - time.monotonic()))

    def stop(self):
        self.running = False
        self.thread.join()


def test_kill_9_of_the_node_restarts_from_the_measured_state(tmp_path):
    scenario.require_executables()
    pytest = __import__("pytest")
    pytest.importorskip("cyclonedds")
    procs = Processes(tmp_path)
    domain = DOMAIN_KILLED_NODE
    extra = "state: {source: joint_states}\nstartup: {joint_states_wait: 10}\n"
    robot = PositionControlledRobot(domain)
    try:
        first = start_node(procs, tmp_path, domain, extra)
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", "20"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in first.output(), 30, "TRACKING", [first])
        time.sleep(2.5)  # the robot has moved along the path
        moved = max(abs(a - b) for a, b in zip(robot.q, scenario.INITIAL_Q))
        first.popen.send_signal(signal.SIGKILL)
        first.popen.wait()
        time.sleep(0.3)
        q_measured = list(robot.q)
        commanded_before = robot.commanded
        (tmp_path / "second").mkdir()
        second = start_node(procs, tmp_path / "second", domain, extra)
        listener, summary, _ = start_listener(procs, tmp_path, domain, 2)
        assert listener.wait(60) == 0, listener.output()
        after = robot.received[commanded_before:]
    finally:
        robot.stop()
        procs.stop_all()
    log = second.output()
    assert "start state from /joint_states" in log, log
    result = json.loads(summary.read_text())
    assert moved > 0.05, f"the robot had not moved before the kill ({moved} rad)"
    # The restarted node's commands begin where the robot is: the first one differs from the measured state by no
    # more than one cycle at the joint speed limit, and so does each from the one before.
    assert len(after) > 100, len(after)
    jump = max(abs(a - b) for a, b in zip(after[0], q_measured))
    step = max(abs(a - b) for previous, current in zip(after, after[1:]) for a, b in zip(previous, current))
    assert jump <= MAX_JOINT_SPEED * CYCLE_S and step <= MAX_JOINT_SPEED * CYCLE_S * 1.5, (jump, step)
    assert_safe(result)
    print(f"node kill -9 after the robot moved {moved:.3f} rad: restarted from /joint_states; first command "
          f"{jump * 1e3:.3f} mrad from the measured state, largest step {step * 1e3:.2f} mrad; {len(after)} commands "
          f"taken afterwards, {result['commands']} measured at {result['rate_hz']:.1f} Hz, max |qd| "
          f"{result['max_velocity']:.3f} rad/s")


def test_a_network_partition_holds_and_heals(tmp_path):
    import subprocess
    import netns
    pytest = __import__("pytest")
    reason = netns.unavailable_reason()
    if reason:
        pytest.skip(reason)
    scenario.require_executables()
    domain = DOMAIN_PARTITION
    with netns.TwoHosts(f"{os.getpid() % 10000}9", multicast=True) as hosts:
        procs = Processes(tmp_path)
        try:
            config = tmp_path / "cdik.yaml"
            config.write_text(f"dds: {{domain_id: {domain}, participant_profile: cdik_participant_udp}}\n"
                              "startup: {first_pose_wait: 0}\nstatus: {rate: 125}\n")
            node = procs.start("node", [scenario.NODE, "--config", config], hosts.host("node"))
            scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
            summary, statuses = tmp_path / "listener.json", tmp_path / "status.jsonl"
            listener = procs.start("listener", [scenario.LISTENER, "--domain", domain, "--participant-profile",
                                                "cdik_participant_udp", "--duration", "9", "--wait-first", "30",
                                                "--summary-json", summary, "--status-jsonl", statuses,
                                                "--scene", "ur10e_box"], hosts.host("node"))
            operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--participant-profile",
                                                "cdik_participant_udp", "--duration", "14"], hosts.host("peer"))
            scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING", [node])
            time.sleep(1.5)
            subprocess.run(["ip", "-n", hosts.peer_ns, "link", "set", hosts.peer_if, "down"], check=True)
            cut = time.monotonic()
            time.sleep(2.0)
            subprocess.run(["ip", "-n", hosts.peer_ns, "link", "set", hosts.peer_if, "up"], check=True)
            healed = time.monotonic()
            assert listener.wait(60) == 0, listener.output()
            operator.wait(60)
        finally:
            procs.stop_all()
    result = json.loads(summary.read_text())
    hold_after_ms, resumed = hold_and_resume(status_lines(statuses), cut, healed, "cut")
    assert_safe(result)
    print(f"partition 2 s: HOLDING {hold_after_ms:.1f} ms after the cut, TRACKING "
          f"{(resumed['t_s'] - healed) * 1e3:.0f} ms after the heal; {result['commands']} commands at "
          f"{result['rate_hz']:.1f} Hz, min distance {result['independent_min_distance_m'] * 1e3:.2f} mm")
