"""The end-to-end scenario of the interop suite, shared by the same-host and the across-hosts tests.

cdik_node and five Python ROS 2-style nodes on Cyclone DDS (nodes/), each its own process:
  status listener, parameter node, obstacle node (the ur10e_box box as an OctoMap, written by the project's C++
  and published as octomap_server would), then the node (scene: ur10e_box *without* its box primitive, so the
  only box is the map from Python), command listener, operator (the paper's circumnavigation, 125 Hz).
The operator starts once the node uses the map; the clearance changes mid-run, first through the parameter topic,
then through the service topics (as an rmw_cyclonedds client: the request header in the payload). What Python
received is then checked (check_scenario).

A "host" is a way to start processes: on this host, or inside a network namespace (`ip netns exec`).
"""
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", HERE.parents[1]))
SHARED_DIR = Path(os.environ.get("CDIK_SHARED_DIR", SOURCE_DIR.parent / "shared"))
NODE = os.environ.get("CDIK_NODE_EXE", "")
OPERATOR = os.environ.get("CDIK_OPERATOR_EXE", "")
LISTENER = os.environ.get("CDIK_LISTENER_EXE", "")
CIRCUMNAVIGATION = os.environ.get("CDIK_CIRCUMNAVIGATION_EXE", "")
BOX_OCTOMAP = os.environ.get("CDIK_BOX_OCTOMAP_EXE", "")
MEASURE = os.environ.get("CDIK_MEASURE_EXE", "")
STALL_PROBE = os.environ.get("CDIK_STALL_PROBE_EXE", "")
PYTHON = sys.executable

UR_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"]
# The start state: the collision-free IK of the circumnavigation's first pose against ur10e_box (what
# `cdik-track --scene ur10e_box` finds and prints), so the node starts exactly where Table I starts even though
# its scene has no box primitive (the box comes later, as a map).
INITIAL_Q = [-1.56043, -0.566188, 2.05256, -1.48637, -4.70202, 0.0]
SCENE_WITHOUT_BOX = f"""# ur10e_box without its box primitive: the box arrives as an OctoMap from the Python obstacle node.
scene_frame: world
fixed_frames:
  geb079: {{xyz: [-12.5, -6.0, -0.48]}}   # where the obstacle tests put the real map geb079 (a corridor)
robots:
  - name: arm
    urdf: embedded:ur10e
    base_link: base_link
    tool_link: tool0
    default_posture: [-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
    initial_q: {INITIAL_Q}
    acceleration_limit: 12.0
obstacles:
  - name: pedestal
    cylinder: {{radius: 0.12, length: 0.8}}
    pose: {{xyz: [0.0, 0.0, -0.401]}}
allowed_collisions:
  - [arm/base_link_inertia, pedestal]
parameters:
  clearance: 0.010
  horizon: 0.2
  loop_rate: 125
"""

# The timeline, in s of trajectory time (the operator's play clock).
PLAY_S = 12.0
CHANGES = [(4.0, "topic", 0.020), (8.0, "service", 0.015)]  # (when, how, new clearance)
RHO_START = 0.010
SETTLE_S = 1.0       # s after a change before the distance must sit at the new clearance
MIN_TOLERANCE = 0.0015   # m: min distance >= rho0 - this (box voxels align with the box; the loop's margin)
SETTLE_TOLERANCE = 0.0015  # m: the median distance after settling is within this of the new rho0
# Deadline misses (12 ms without a command) allowed per run that the stall probe did not see as the host's (a
# stall shorter than its threshold, or on a CPU it shares with a busier thread); a miss caused by cdik's own
# compute is never allowed (the node's log says which), and one the probe saw as a host stall always is.
MAX_MISSES = 3
# The node's loop and the Python command listener run SCHED_FIFO where this host allows it (root or rtprio), as
# a teleop deployment runs cdik (README "The loop", deploy/cdik.yaml `loop:`) and its robot driver: on 2 cores
# shared by the node and five Python processes, plain CFS scheduling alone delays either by 12-24 ms now and then
# (measured in CI: a 24.6 ms gap, counted twice by Cyclone), which says nothing of cdik. Without the permission
# both run on SCHED_OTHER and the report says so.
NODE_LOOP_PRIORITY = 80
NODE_DDS_PRIORITY = 70
LISTENER_PRIORITY = 60


def realtime_available():
    """True when this process may start SCHED_FIFO children (probed with chrt, as the tests start them)."""
    try:
        return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0
    except FileNotFoundError:
        return False


REALTIME = realtime_available()


@dataclass
class Host:
    """Where processes start: `prefix` wraps each command (e.g. ip netns exec NAME), `env` is added to it."""
    name: str = "this host"
    prefix: list = field(default_factory=list)
    env: dict = field(default_factory=dict)


class Process:
    def __init__(self, name, args, directory, host, stdin=False):
        self.name = name
        self.stdout_path = directory / f"{name}.out"
        self._out = open(self.stdout_path, "w")
        env = dict(os.environ)
        env.update(host.env)
        self.popen = subprocess.Popen(host.prefix + [str(a) for a in args], stdout=self._out,
                                      stderr=subprocess.STDOUT, env=env,
                                      stdin=subprocess.PIPE if stdin else subprocess.DEVNULL, text=True)

    def output(self):
        return self.stdout_path.read_text(errors="replace")

    def send(self, line):
        self.popen.stdin.write(line + "\n")
        self.popen.stdin.flush()

    def wait(self, timeout):
        try:
            return self.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.popen.kill()
            self.popen.wait()
            raise AssertionError(f"{self.name} did not finish within {timeout} s:\n{self.output()}")

    def stop(self, sig=signal.SIGTERM, timeout=10):
        if self.popen.stdin:
            try:
                self.popen.stdin.close()
            except OSError:
                pass
        if self.popen.poll() is None:
            self.popen.send_signal(sig)
            try:
                self.popen.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.popen.kill()
                self.popen.wait()
        self._out.close()
        return self.popen.returncode


class Processes:
    """Starts processes in one folder; stop_all() stops what still runs (each by its own pid), last first."""

    def __init__(self, directory):
        self.directory = directory
        self.started = []

    def start(self, name, args, host, stdin=False):
        process = Process(name, args, self.directory, host, stdin)
        self.started.append(process)
        return process

    def python_node(self, name, script, args, host, stdin=False, fifo_priority=0):
        """`fifo_priority` > 0: the whole process (Cyclone's threads too) SCHED_FIFO at it, where allowed."""
        realtime = ["chrt", "-f", str(fifo_priority)] if fifo_priority > 0 and REALTIME else []
        return self.start(name, realtime + [PYTHON, HERE / "nodes" / script, *args], host, stdin)

    def stop_all(self):
        for process in reversed(self.started):
            if process.popen.poll() is None or not process._out.closed:
                process.stop()


def wait_for(condition, timeout, what, processes=()):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        for process in processes:
            if process.popen.poll() is not None:
                raise AssertionError(f"{process.name} exited ({process.popen.returncode}) while waiting for {what}:\n"
                                     f"{process.output()}")
        time.sleep(0.05)
    details = "\n".join(f"--- {p.name}:\n{p.output()[-3000:]}" for p in processes)
    raise AssertionError(f"timed out ({timeout} s) waiting for {what}\n{details}")


def statuses(path):
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            pass  # the line being written
    return rows


def require_executables():
    missing = [n for n, v in [("CDIK_NODE_EXE", NODE), ("CDIK_CIRCUMNAVIGATION_EXE", CIRCUMNAVIGATION),
                              ("CDIK_BOX_OCTOMAP_EXE", BOX_OCTOMAP), ("CDIK_MEASURE_EXE", MEASURE)] if not v]
    assert not missing, f"executables not given: {missing} (run through ctest)"


def prepare(directory):
    """The trajectory file, the box map and the scene, written by the project's C++ tools."""
    require_executables()
    trajectory = directory / "circumnavigation.csv"
    subprocess.run([CIRCUMNAVIGATION, "--out", trajectory], check=True, capture_output=True)
    box_map = directory / "box.bt"
    subprocess.run([BOX_OCTOMAP, "--out", box_map, "--resolution", "0.02"], check=True, capture_output=True)
    scene = directory / "scene.yaml"
    scene.write_text(SCENE_WITHOUT_BOX)
    return trajectory, box_map, scene


def node_config(directory, domain, scene, extra=""):
    path = directory / "cdik.yaml"
    loop = (f"loop: {{sched_fifo: true, sched_priority: {NODE_LOOP_PRIORITY}, dds_priority: {NODE_DDS_PRIORITY}}}\n"
            if REALTIME else "")
    path.write_text(f"scene: {scene}\ndds: {{domain_id: {domain}{extra}}}\nlogging: {{level: info}}\n"
                    "parameters: {clearance: 0.010, obstacle_timeout: 0}\n" + loop)
    return path


def urdf_path():
    candidates = [Path(NODE).resolve().parents[2] / "share" / "cdik_description" / "urdf" / "ur10e.urdf"]
    for candidate in candidates:
        if candidate.exists():
            return candidate
    return None


def run_scenario(directory, domain, node_host, peer_host, node_profile_extra="", map_file=None, map_frame="world",
                 play_s=PLAY_S, changes=CHANGES):
    """Runs the scenario; returns what every Python node reported, for check_scenario()."""
    trajectory, box_map, scene = prepare(directory)
    map_file = map_file or box_map
    procs = Processes(directory)
    status_path = directory / "status.jsonl"
    stalls_path = directory / "stalls.json"
    d = str(domain)
    try:
        # The witness of host stalls, on this host whatever the node's namespace (one clock, the same CPUs).
        probe = procs.start("stall_probe", [STALL_PROBE, "--out", stalls_path], Host()) if STALL_PROBE else None
        status = procs.python_node("status", "status_listener.py", ["--domain", d, "--out", status_path], peer_host)
        params = procs.python_node("parameters", "parameter_node.py",
                                   ["--domain", d, "--summary-json", directory / "parameters.json"], peer_host,
                                   stdin=True)
        obstacle = procs.python_node("obstacle", "obstacle_node.py",
                                     ["--domain", d, "--file", map_file, "--frame-id", map_frame,
                                      "--summary-json", directory / "obstacle.json"], peer_host)
        # The start-up parameter event is VOLATILE: the node waits (up to 20 s) for a parameter-events reader
        # to match before it publishes it, as a test of a ROS node's start-up event must arrange.
        node = procs.start("node", [NODE, "--config", node_config(directory, domain, scene, node_profile_extra),
                                    "--await-parameter-event-reader", "20"], node_host)
        watched = [status, params, obstacle, node]
        wait_for(lambda: "ready" in params.output(), 60, "the parameter node's endpoints to match the node", watched)
        wait_for(lambda: any(r["map_version"] >= 1 for r in statuses(status_path)), 60,
                 "the node to use the map from Python (Status.map_version >= 1)", watched)
        listen_s = play_s + 3.0
        listener_args = ["--domain", d, "--duration", listen_s, "--expect-names", ",".join(UR_JOINTS),
                         "--summary-json", directory / "listener.json", "--csv", directory / "commands.csv"]
        if urdf_path():
            listener_args += ["--urdf", urdf_path()]
        listener = procs.python_node("listener", "command_listener.py", listener_args, peer_host,
                                     fifo_priority=LISTENER_PRIORITY)
        wait_for(lambda: "first command received" in listener.output(), 30, "the first joint command", [listener])
        operator = procs.python_node("operator", "operator_node.py",
                                     ["--domain", d, "--trajectory", trajectory, "--duration", play_s,
                                      "--summary-json", directory / "operator.json"], peer_host)
        wait_for(lambda: "playing" in operator.output(), 60, "the operator to start playing", [operator, node])
        play_start = time.monotonic()
        for when, way, value in changes:
            while time.monotonic() < play_start + when:
                time.sleep(0.01)
            params.send(f"{way} clearance {value}")
            wait_for(lambda: f"done {way} clearance" in params.output(), 20, f"the {way} change", [params])
        assert operator.wait(play_s + 30) == 0, operator.output()
        assert listener.wait(30) == 0, listener.output()
        time.sleep(0.2)  # a last status
        node_code = node.stop(signal.SIGINT, 20)
        if probe:
            assert probe.stop(signal.SIGTERM, 10) == 0, probe.output()
        params.stop()
        obstacle.stop()
        status.stop()
        assert node_code == 0, f"cdik_node exited with {node_code}:\n{node.output()[-4000:]}"
        load = lambda name: json.loads((directory / name).read_text())  # noqa: E731
        return {"operator": load("operator.json"), "listener": load("listener.json"),
                "parameters": load("parameters.json"), "obstacle": load("obstacle.json"),
                "statuses": statuses(status_path), "node_log": node.output(), "changes": changes,
                "receipts": receipt_times(directory / "commands.csv"),
                "stalls": json.loads(stalls_path.read_text()) if probe else None,
                "independent": measure_commands(directory, scene, [map_file] if map_file == box_map else [])}
    finally:
        procs.stop_all()


def receipt_times(commands_csv):
    """The listener's receipt time of each command (CLOCK_MONOTONIC, s), in order."""
    lines = commands_csv.read_text().splitlines()[1:]
    return [float(line.split(",", 1)[0]) for line in lines if line]


def late_commands(result, deadline=0.012, period=0.008):
    """Receipt gaps over the deadline, each told explained or not by a host stall the probe saw at the same time:
    a stall overlapping the gap that is at least half as long as the gap's excess over the period (a stall at
    the probe's priority delays the node's lower-priority threads alike). Returns (explained, unexplained), lists
    of (start, length) in s; without the probe every gap is unexplained."""
    times = result["receipts"]
    stalls = (result["stalls"] or {}).get("stalls", [])
    explained, unexplained = [], []
    for before, after in zip(times, times[1:]):
        gap = after - before
        if gap <= deadline:
            continue
        overlapping = [min(s["to"], after) - max(s["from"], before) for s in stalls
                       if s["from"] < after and s["to"] > before]
        witnessed = bool(overlapping) and max(overlapping) >= 0.5 * (gap - period)
        (explained if witnessed else unexplained).append((before, gap))
    return explained, unexplained


def measure_commands(directory, scene, maps):
    """The commands the listener received, measured by cdik-measure (cdik_reference against the scene and the
    map's voxels as read by the octomap library): [(receipt time, independent obstacle distance)]. Only for the
    box map (a map in the scene frame); [] for another."""
    if not maps:
        return []
    out = directory / "independent.csv"
    # Every 5th command: 25 Hz, the status rate (the reference takes ~20 ms a command beside the map's voxels).
    done = subprocess.run([MEASURE, "--scene", scene, "--commands", directory / "commands.csv", "--out", out,
                           "--every", "5", *[arg for m in maps for arg in ("--octomap", m)]],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["uncovered_pairs"] == 0 and summary["voxels"] > 0, summary
    with open(out) as rows:
        next(rows)
        return [(float(t), float(d)) for t, d, _ in (line.split(",") for line in rows)]


def clearance_at(t, sent_at, changes):
    """The clearance the node must keep at monotonic time t: the smallest one in effect at any time of the last
    SETTLE_S (a raised clearance is reached over about one horizon, not at once). A change counts from when it
    was sent, the earliest the node can adopt it."""
    values = [(-math.inf, RHO_START)] + [(sent_at[i], value) for i, (_, _, value) in enumerate(changes)]
    in_effect_then = [v for (when, v) in values if when <= t - SETTLE_S][-1]
    since = [v for (when, v) in values if t - SETTLE_S < when <= t]
    return min([in_effect_then] + since)


def relay_write_gaps(node_log):
    """The command relay's write-to-write gaps over the offered deadline, from the node's last report of them
    ("command writes (cdik-cmd-write): N write-to-write gap(s) ..."); 0 when it logged none."""
    counts = re.findall(r"command writes \(cdik-cmd-write\): (\d+) write-to-write gap", node_log)
    return int(counts[-1]) if counts else 0


def check_scenario(result, report, box_scenario=True):
    """The issue's assertions on what Python received. `report` collects the measured figures. Without
    `box_scenario` (another map than the box) the distances are only checked against rho0 - tolerance."""
    listener, params, rows = result["listener"], result["parameters"], result["statuses"]
    changes = result["changes"]
    # Commands: 125 Hz, the UR joint names, finite, within the URDF's limits, no deadline miss.
    report["scheduling (node loop / command listener)"] = "SCHED_FIFO" if REALTIME else "SCHED_OTHER (no permission)"
    report["commands"] = listener["commands"]
    report["rate_hz"] = round(listener["rate_hz"], 3)
    report["requested_deadline_missed (Cyclone)"] = listener["requested_deadline_missed"]
    report["gaps_over_12ms (receipt / stamp)"] = (listener["gaps_over_deadline_receipt"],
                                                  listener["gaps_over_deadline_stamp"])
    report["max_gap_ms (receipt / stamp)"] = (round(listener["max_gap_receipt_ms"], 2),
                                              round(listener["max_gap_stamp_ms"], 2))
    assert 124.0 <= listener["rate_hz"] <= 126.0, listener
    assert listener["joint_names"] == UR_JOINTS and listener["name_mismatches"] == 0, listener
    assert listener["non_finite"] == 0, listener
    assert listener["position_limit_violations"] == 0 and listener["velocity_limit_violations"] == 0, listener
    assert listener["max_abs_velocity"] > 1e-3, "the arm never moved"
    # Deadline: the requested deadline of the Python reader (Cyclone's own count, not Python's timing) and the
    # gaps between receipts: none caused by cdik's compute, at most MAX_MISSES that no host stall explains.
    last = rows[-1]
    report["node command_deadline_miss_count"] = last["command_deadline_miss_count"]
    report["node overrun_count"] = last["overrun_count"]
    own = [line for line in result["node_log"].splitlines() if "overrun" in line and "cdik's own compute" in line]
    assert not own, "cycles overran on cdik's own compute:\n" + "\n".join(own[:5])
    # The node's side: its own account of late writes (the command relay logs each write-to-write gap over the
    # offered deadline), not Fast DDS's offered-deadline count, which its deadline timer keeps on its event thread:
    # a late event thread counts misses with no gap on the wire (measured in tests/ros2's rclpy scenario; the
    # fresh clone's CI failed on 4 counted with 2 receipt gaps, both a host stall of the loop). Reported above.
    # Each late arrival is told the host's or not by the stall probe (late_commands): the host's stalls are
    # reported and allowed (they delay any process alike and say nothing of cdik), at most MAX_MISSES others.
    explained, unexplained = late_commands(result)
    probe = result["stalls"] or {}
    report["stall probe (policy, longest late wake ms, stalls)"] = (
        probe.get("policy", "not run"), round(probe.get("max_late_ms", 0.0), 2), len(probe.get("stalls", [])))
    report["late arrivals: host stall seen / not seen (start s, gap ms)"] = (
        [(round(t, 3), round(g * 1e3, 1)) for t, g in explained],
        [(round(t, 3), round(g * 1e3, 1)) for t, g in unexplained])
    relay = [line for line in result["node_log"].splitlines() if "command writes (cdik-cmd-write)" in line]
    details = f"\nnode: {relay[-1] if relay else 'no late write logged'}\nmeasured: {json.dumps(report)}"
    assert len(explained) <= 0.05 * listener["commands"], f"the host stalled too often to judge the run{details}"
    assert len(unexplained) <= MAX_MISSES, f"commands more than 12 ms apart with no host stall{details}"
    # The node's side: its own account of late writes (the command relay logs each write-to-write gap over the
    # offered deadline), not Fast DDS's offered-deadline count, which its deadline timer keeps on its event thread:
    # a late event thread counts misses with no gap on the wire (measured in tests/ros2's rclpy scenario).
    report["node's late command writes (its log)"] = late_writes = relay_write_gaps(result["node_log"])
    assert late_writes <= MAX_MISSES + len(explained), \
        f"the node wrote {late_writes} commands more than 12 ms after the previous{details}"
    # Cyclone counts a requested-deadline miss per 12 ms without a sample: a stall's gap may count more than one.
    host_misses = sum(int(gap // 0.012) for _, gap in explained)
    assert listener["requested_deadline_missed"] <= MAX_MISSES + host_misses, \
        f"the Python listener saw deadline misses: {listener}{details}"
    # Parameters: each change accepted, one event each (plus the start-up event), each on /cdik.
    report["parameter events received"] = len(params["events"])
    assert len(params["changes"]) == len(changes), params
    for change in params["changes"]:
        assert change["accepted"], change
    # The service change went as an rmw_cyclonedds client's: its reply echoed the request header (the only reply
    # the parameter node takes), and no reply with another header came (the node is the only client).
    service = [c for c in params["changes"] if c["way"] == "service"]
    report["service reply headers (guid, seq)"] = [c["reply_header"] for c in service]
    for change in service:
        assert change["reply_header"] == change["request_header"], change
        assert change["replies_refused"] == 0, change
    # The start-up event is VOLATILE and written as soon as cdik's side has matched a reader; a Cyclone reader
    # that learns of the writer a moment later never sees it (as with any ROS node's start-up event), so it is
    # checked when it arrived, and the events of the changes always.
    startup = [e for e in params["events"] if e["new"]]
    report["start-up parameter event received"] = bool(startup)
    if startup:
        assert startup[0]["node"] == "/cdik" and math.isclose(startup[0]["new"]["clearance"], RHO_START), startup
    changed = [e for e in params["events"] if e["changed"]]
    assert [round(e["changed"].get("clearance", -1), 6) for e in changed] == [v for _, _, v in changes], changed
    assert all(e["node"] == "/cdik" for e in changed), changed
    # The map from Python is in use and nothing of it was refused.
    assert any(r["map_version"] >= 1 for r in rows), "no status shows the map in use"
    refused = {r["last_rejected_input"] + ": " + r["last_rejection_reason"] for r in rows
               if "octomap" in r["last_rejected_input"]}
    assert not refused, f"the node refused the map: {refused}"
    # Distances: >= rho0 - tolerance all along, settling at each new rho0. The box exists only as the map.
    sent_at = [c["monotonic"] for c in params["changes"]]
    start = result["operator"]["play_start_monotonic"]
    end = result["operator"]["play_end_monotonic"]
    tracking = [r for r in rows if start + 0.5 <= r["monotonic"] <= end and r["chains"]]
    assert len(tracking) > 0.8 * 25 * (end - start - 0.5), f"{len(tracking)} statuses while tracking"
    worst = min(tracking, key=lambda r: r["chains"][0]["min_distance"]
                - clearance_at(r["monotonic"], sent_at, changes))
    margin = worst["chains"][0]["min_distance"] - clearance_at(worst["monotonic"], sent_at, changes)
    report["worst min_distance - rho0 (mm), the node's own"] = round(margin * 1e3, 3)
    assert margin >= -MIN_TOLERANCE, f"min distance {worst['chains'][0]} below rho0 - {MIN_TOLERANCE} m"
    # The same from the commands the listener received (every 5th: 25 Hz), measured by the reference (no code shared with the
    # node's distance kernel) against the voxels of the map file.
    independent = [(t, d) for t, d in result["independent"] if start + 0.5 <= t <= end]
    if box_scenario:
        assert len(independent) > 0.8 * 25 * (end - start - 0.5), f"{len(independent)} commands measured"
        t_worst, d_worst = min(independent, key=lambda row: row[1] - clearance_at(row[0], sent_at, changes))
        independent_margin = d_worst - clearance_at(t_worst, sent_at, changes)
        report["worst min_distance - rho0 (mm), independent (cdik-measure)"] = round(independent_margin * 1e3, 3)
        assert independent_margin >= -MIN_TOLERANCE, f"independent distance {d_worst} m at {t_worst} below rho0"
    closest = {r["chains"][0]["closest_pair"] for r in tracking}
    report["closest pairs"] = sorted(closest)
    if not box_scenario:
        return
    windows = [(start + 0.5, sent_at[0] if sent_at else end, RHO_START)] + [
        (sent_at[i] + SETTLE_S, sent_at[i + 1] if i + 1 < len(changes) else end, value)
        for i, (_, _, value) in enumerate(changes)]
    for begin, finish, rho in windows:
        distances = sorted(r["chains"][0]["min_distance"] for r in tracking if begin <= r["monotonic"] <= finish)
        assert distances, f"no status in [{begin}, {finish}]"
        median = distances[len(distances) // 2]
        report[f"median min_distance at rho0 = {rho * 1e3:g} mm, the node's own"] = round(median * 1e3, 3)
        measured = sorted(d for t, d in independent if begin <= t <= finish)
        assert measured, f"no command measured in [{begin}, {finish}]"
        independent_median = measured[len(measured) // 2]
        report[f"median min_distance at rho0 = {rho * 1e3:g} mm, independent"] = round(independent_median * 1e3, 3)
        assert abs(independent_median - rho) <= SETTLE_TOLERANCE, f"median {independent_median} m, rho0 {rho} m"
