"""The interop scenario with real rclpy nodes: cdik_node (default configuration) driven and tuned by ROS 2.

It mirrors tests/interop/scenario.py (Python ROS 2-style nodes on Cyclone DDS) with processes of a real ROS 2 tree
(../shared/ros2-humble, ../shared/ros2-jazzy, ros2_support.Ros2Env) on one RMW, each its own process (nodes/):
  status subscriber (cdik_msgs/msg/Status from the cdik_msgs package overlay), parameter client (rclpy's),
  octomap publisher (the ur10e_box box as an OctoMap, as octomap_server publishes it), then cdik_node (scene:
  ur10e_box *without* its box primitive, so the only box is the map from ROS 2), command subscriber (ROS 2 default
  QoS), operator (the circumnavigation at 125 Hz, default QoS then sensor-data QoS).
The clearance goes 10 -> 20 mm through `ros2 param set /cdik clearance 0.02` and 20 -> 15 mm through the rclpy
parameter client, mid-run. What the rclpy nodes received and what cdik_node logged per cycle (logging.timing_csv)
are then checked (check()).

Shared with the Cyclone scenario (imported, not copied): the trajectory and map tools and the box-less scene
(prepare), the start state, the clearance bookkeeping (clearance_at) and its tolerances, SCHED_FIFO where allowed
(the reasons are in that module), the .bt header stripping (nodes/obstacle_node.read_bt) and, across namespaces,
netns.TwoHosts.
"""
import bisect
import csv
import json
import math
import os
import re
import signal
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROS2_TESTS = HERE.parent
INTEROP = ROS2_TESTS.parent / "interop"
sys.path[:0] = [str(ROS2_TESTS), str(INTEROP), str(INTEROP / "nodes")]
import ros2_support as ros2  # noqa: E402

# The interop module reads the tools' paths when imported (ctest passes them); for a run by hand, the build's.
for _variable, _tool in [("CDIK_NODE_EXE", "components/node/cdik_node"),
                         ("CDIK_CIRCUMNAVIGATION_EXE", "components/tools/cdik-circumnavigation"),
                         ("CDIK_BOX_OCTOMAP_EXE", "tests/interop/cdik_interop_box_octomap"),
                         ("CDIK_MEASURE_EXE", "components/tools/cdik-measure")]:
    if not os.environ.get(_variable) and (ros2.build_dir() / _tool).is_file():
        os.environ[_variable] = str(ros2.build_dir() / _tool)
import scenario as interop  # noqa: E402  (tests/interop/scenario.py)
from obstacle_node import read_bt  # noqa: E402  (tests/interop/nodes; needs the venv's cyclonedds)

NODES = HERE / "nodes"
PACKAGE = ROS2_TESTS.parents[1] / "components" / "msgs" / "ros2" / "cdik_msgs"

# The timeline, in s of play time (the operator's clock).
PLAY_S = 15.0
SWITCH_AT = 6.5        # the operator's sensor-data publisher takes over from its default-QoS one
CLI_AT = 1.0           # `ros2 param set /cdik clearance 0.02` starts (it needs 1.3-4 s to start, find /cdik, set)
CLIENT_AT = 9.0        # the rclpy parameter client sets 0.015, at the earliest; and not before the CLI's change
CLIENT_AFTER_CLI_S = 2.0   # has had this long (its settling window SETTLE_S + 1 s): CI once saw the CLI take 8 s
CLIENT_LATEST = PLAY_S - 2.5   # the last window (settling + 1 s of statuses at 0.015) must fit in the play
CLI_VALUE, CLIENT_VALUE = 0.020, 0.015
PERIOD_S = 1.0 / 125.0
DEADLINE_S = 0.012     # one period + cdik's deadline allowance (qos/README.md)
MIN_RECEIVED = 0.99    # of the node's commands over the subscriber's span, and of 125 Hz over it
MAX_ADOPTION_CYCLES = 2
# A 2-core host stalls even a SCHED_FIFO loop now and then (measured here: woken 5-10 ms late, its cycle's CPU time
# ~0.1 ms, while other test sessions ran): as the Cyclone scenario does (interop.MAX_MISSES), a few node-side gaps
# are tolerated when the loop woke late, never one of cdik's own compute (the cycle's CPU time over the period).
MAX_HOST_STALL_GAPS = interop.MAX_MISSES
LATE_WAKE_S = 0.001    # a loop wake-up later than this is a host stall (the node logs it so: ControlLoop's threshold)


def cdik_msgs_overlay(build):
    """cdik_msgs built on the tree, in the folder test_ros2_package.py builds it in (one build serves both)."""
    work = ros2.build_dir() / "ros2-packages" / build.distro / "cdik_msgs"
    return ros2.build_ros2_package(build, PACKAGE, work)


def node_configuration(directory, domain, scene):
    """cdik_node's defaults but for the scene (the box only as a map), the domain, the per-cycle timing log (the
    node's own account of every command it stamped) and, where allowed, a SCHED_FIFO loop pinned to the last CPU
    (its command relay with it), as README "Latency" deploys it. Why pinned: unpinned, the relay was woken on the
    other, idle CPU, and this VM delivered that wake-up up to 7.5 ms late (perf: no event at all on that vCPU for
    6.6 ms, then the relay's wake-up; the loop on time, the write() 0.1-0.3 ms): a late command of the host's
    that the node counts as its own. Pinned, the loop hands over on its own CPU and the relay writes as soon as
    the loop sleeps. JSON is YAML."""
    config = {"scene": str(scene), "dds": {"domain_id": domain},
              "logging": {"level": "info", "timing_csv": str(directory / "timing.csv")}}
    if interop.REALTIME:
        config["loop"] = {"sched_fifo": True, "sched_priority": interop.NODE_LOOP_PRIORITY,
                          "dds_priority": interop.NODE_DDS_PRIORITY, "cpu": (os.cpu_count() or 1) - 1}
    path = directory / "cdik.yaml"
    path.write_text(json.dumps(config, indent=1) + "\n")
    return path


class Run:
    """The processes of one run; stop_all() ends every one still running (by its own process group)."""

    def __init__(self, env, node_host, peer_host):
        self.env, self.node_host, self.peer_host = env, node_host, peer_host
        self.children = []

    def rclpy(self, script, args, fifo_priority=0):
        realtime = ["chrt", "-f", str(fifo_priority)] if fifo_priority and interop.REALTIME else []
        cmd = [*realtime, *self.peer_host.prefix, ros2.DEBIAN_PYTHON, NODES / script, *args]
        child = ros2.start_process(cmd, self.env.log_dir, Path(script).stem, env=self.env.env)
        self.children.append(child)
        return child

    def node(self, config):
        exe = ros2.cdik_executable("cdik_node")
        # No ROS, RMW or Fast DDS variable of the caller may change what the node does: its defaults are tested.
        env = {k: v for k, v in os.environ.items() if not re.match(r"^(FASTRTPS_|FASTDDS_|ROS_|RMW_)", k)}
        child = ros2.start_process([*self.node_host.prefix, exe, "--config", config], self.env.log_dir, "cdik_node",
                                   env=env)
        self.children.append(child)
        return child

    def ros2_cli(self, args, timeout=30.0):
        """`ros2 ...` on the peers' host (args carry --no-daemon where the verb takes it)."""
        return ros2.run([*self.peer_host.prefix, "ros2", *args], timeout, env=self.env.env)

    def stop_all(self):
        for child in reversed(self.children):
            ros2.stop_process(child)


def _watch(children, what):
    for child in children:
        if child.poll() is not None:
            raise AssertionError(f"{child.name} exited ({child.returncode}) while waiting for {what}:\n"
                                 f"{child.output()[-3000:]}")


def wait_until(condition, timeout, what, children):
    """ros2.wait_for that fails at once, with the output, when one of `children` exits."""
    def check():
        _watch(children, what)
        return condition()
    try:
        return ros2.wait_for(check, timeout, what=what)
    except TimeoutError as error:
        tails = "\n".join(f"--- {c.name}:\n{c.output()[-2500:]}" for c in children)
        raise AssertionError(f"{error}\n{tails}") from None


def run_scenario(directory, build, rmw, domain, node_host=None, peer_host=None, extra_env=None):
    """Runs the scenario, the node and the peers on this host or where the interop.Host prefixes say (e.g. in
    netns.TwoHosts); returns what each rclpy node and cdik_node reported, for check()."""
    directory = Path(directory)
    trajectory, box_map, scene = interop.prepare(directory)
    tree_id, resolution, data = read_bt(box_map)
    (directory / "box.data").write_bytes(data)
    overlay = cdik_msgs_overlay(build)
    env = ros2.Ros2Env(build, rmw, domain, directory / "ros", overlays=[overlay], extra_env=extra_env)
    run = Run(env, node_host or interop.Host(), peer_host or interop.Host())
    status_path = directory / "status.jsonl"
    summaries = {name: directory / f"{name}.json" for name in ("operator", "commands", "parameters", "octomap")}
    result = {"play_s": PLAY_S, "rmw": rmw, "distro": build.distro}
    try:
        status = run.rclpy("status_subscriber.py", ["--out", status_path])
        params = run.rclpy("parameter_client.py", ["--values", CLIENT_VALUE, "--summary-json", summaries["parameters"]])
        octomap = run.rclpy("octomap_publisher.py", ["--data", directory / "box.data", "--id", tree_id,
                                                     "--resolution", resolution, "--rate", "2",
                                                     "--summary-json", summaries["octomap"]])
        node = run.node(node_configuration(directory, domain, scene))
        watched = [status, params, octomap, node]
        wait_until(lambda: "ready:" in params.output(), 60, "the rclpy parameter client to find /cdik's services",
                   watched)
        wait_until(lambda: any(r["map_version"] >= 1 for r in interop.statuses(status_path)), 60,
                   "the node to use the map from ROS 2 (Status.map_version >= 1)", watched)
        commands = run.rclpy("command_subscriber.py", ["--summary-json", summaries["commands"],
                                                       "--csv", directory / "commands.csv"],
                             fifo_priority=interop.LISTENER_PRIORITY)
        wait_until(lambda: "first command received" in commands.output(), 30, "the first joint command",
                   watched + [commands])
        operator = run.rclpy("pose_operator.py", ["--trajectory", trajectory, "--duration", PLAY_S,
                                                  "--switch-at", SWITCH_AT, "--summary-json", summaries["operator"]])
        watched += [commands, operator]
        wait_until(lambda: "playing" in operator.output(), 60, "the operator to start playing", watched)
        play_start = time.monotonic()
        cli = {}

        # The CLI as a user types it: ROS 2's default spin (0.5 s). Until cdik repeated its first SEDP heartbeats
        # to each new peer (README "Real ROS 2"), a fresh rmw_cyclonedds process said "Node not found" in 4 of 15
        # such lookups; a host stall can still make one miss, so up to three attempts, and the count is reported.
        def set_by_cli():
            cli["started_monotonic"] = time.monotonic()
            for attempt in range(1, 4):
                done = run.ros2_cli(["param", "set", "--no-daemon", "/cdik", "clearance", str(CLI_VALUE)])
                if done.returncode == 0 or "Node not found" not in done.stdout + done.stderr:
                    break
            cli.update(returned_monotonic=time.monotonic(), returncode=done.returncode, stdout=done.stdout,
                       stderr=done.stderr, attempts=attempt)

        ros2.wait_for(lambda: time.monotonic() >= play_start + CLI_AT, CLI_AT + 1, what="the CLI's turn")
        cli_thread = threading.Thread(target=set_by_cli, daemon=True)
        cli_thread.start()
        # The client's turn: CLIENT_AT, or later when the CLI was slow (its change must settle first); never after
        # CLIENT_LATEST, so that a CLI that hangs fails the check on the CLI's figures below, not on a timeout.
        cli_thread.join(timeout=max(0.0, play_start + CLIENT_LATEST - CLIENT_AFTER_CLI_S - time.monotonic()))
        cli_done = cli.get("returned_monotonic", math.inf) - play_start
        client_at = min(CLIENT_LATEST, max(CLIENT_AT, cli_done + CLIENT_AFTER_CLI_S))
        result["client_at_play_s"] = client_at
        ros2.wait_for(lambda: time.monotonic() >= play_start + client_at, CLIENT_LATEST + 1, what="the client's turn")
        params.send_signal(signal.SIGUSR1)
        result["client_signalled_monotonic"] = time.monotonic()
        wait_until(lambda: "done clearance" in params.output(), 20, "the rclpy parameter client's set", watched)
        wait_until(lambda: operator.poll() is not None, PLAY_S + 30, "the operator to finish", [node, commands])
        assert operator.returncode == 0, operator.output()
        time.sleep(0.3)  # the last commands and statuses
        commands.send_signal(signal.SIGUSR1)
        wait_until(lambda: commands.poll() is not None, 15, "the command subscriber to finish", [node])
        assert commands.returncode == 0, commands.output()
        cli_thread.join(timeout=30)
        result["cli_set"] = cli
        # The value the loop uses now, read back by the CLI.
        for attempt in range(1, 4):
            got = run.ros2_cli(["param", "get", "--no-daemon", "/cdik", "clearance"])
            if got.returncode == 0 or "Node not found" not in got.stdout + got.stderr:
                break
        result["cli_get"] = {"returncode": got.returncode, "stdout": got.stdout, "stderr": got.stderr}
        node_code = ros2.stop_process(node, timeout=20)
        assert node_code == 0, f"cdik_node exited with {node_code}:\n{node.output()[-4000:]}"
        run.stop_all()
        result.update({name: json.loads(path.read_text()) for name, path in summaries.items()})
        result["statuses"] = interop.statuses(status_path)
        result["independent"] = interop.measure_commands(directory, scene, [box_map])
        result["node_log"] = node.output()
        (directory / "result.json").write_text(json.dumps(result))  # for a look afterwards
        result["cycles"] = read_timing(directory / "timing.csv")
        return result
    finally:
        run.stop_all()
        env.close()


# ------------------------------------------------------------------------------------------------------ checks

@dataclass(frozen=True)
class Cycle:
    """One row of cdik_node's logging.timing_csv: a loop cycle and the command it stamped."""
    cycle: int
    wake_monotonic: float
    lateness_us: float
    cpu_us: float
    stamp_ns: int
    cycle_us: float = 0.0  # wall time of the cycle, wake-up to command handed over

    @property
    def held_off_us(self):
        """How long the loop was late or off its CPU in this cycle: its wake-up lateness, plus the cycle's wall
        time beyond its CPU time (runnable or preempted: the loop takes no lock and does no I/O)."""
        return self.lateness_us + max(0.0, self.cycle_us - self.cpu_us)


RELAY_SLOW_GAP = re.compile(r"the last: gap ([\d.]+) ms = loop interval ([\d.]+) ms \+ this delay [\d.]+ ms "
                            r"\(hand-over ([\d.]+) \+ write\(\) ([\d.]+)\)")


def writer_woken_late(node_log):
    """The distinct slow write gaps the node's command relay logged (status_publisher.cpp: the last gap of each
    log line, at most one line a second) in which the loop's hand-over interval was within the deadline, the
    write() under 1 ms and the hand-over delay over 1 ms: the writer thread was woken late."""
    gaps = set()
    for match in RELAY_SLOW_GAP.finditer(node_log):
        gap, interval, handover, write = (float(x) for x in match.groups())
        if interval * 1e-3 <= DEADLINE_S and write < 1.0 and handover > 1.0:
            gaps.add((gap, interval, handover))
    return len(gaps)


def _seconds_to_ns(text):
    whole, _, fraction = text.partition(".")
    return int(whole) * 1_000_000_000 + int((fraction + "000000000")[:9])


def read_timing(path):
    """The node's cycles, in the order of their stamps."""
    with open(path, newline="") as handle:
        return sorted((Cycle(int(r["cycle"]), float(r["wake_s"]), float(r["lateness_us"]), float(r["cpu_us"]),
                             _seconds_to_ns(r["stamp_s"]), float(r["cycle_us"])) for r in csv.DictReader(handle)),
                      key=lambda c: c.stamp_ns)


def command_figures(received, cycles):
    """Commands received vs. the node's own record of what it stamped, and every gap over the deadline with its
    cause: `cdik` (the node's consecutive cycles stamped more than a deadline apart; its log says whether its own
    compute or a host stall of the loop), `not delivered` (the loop stamped commands in between that never arrived:
    lost by DDS, or passed over by cdik's writer thread, which writes the newest command; the writer's own
    offered-deadline count, checked in check(), says whether that thread was late), `delivery late` (stamps in step,
    the receipts apart: DDS, the host or the subscriber's process)."""
    receipts, stamps = received["receipt_monotonic"], received["stamp_ns"]
    assert len(stamps) > 100, f"{len(stamps)} commands received"
    index = [_cycle_index(cycles, stamp) for stamp in stamps]
    known = [i for i in index if i is not None]
    first, last = (min(known), max(known)) if known else (0, -1)
    window = cycles[first:last + 1]
    lost = len(window) - len(set(known))
    span_s = (stamps[-1] - stamps[0]) * 1e-9
    f = {"commands received": len(stamps), "node's commands over that span": len(window),
         "received % of the node's": round(100.0 * (len(window) - lost) / max(1, len(window)), 3),
         "received % of 125 Hz": round(100.0 * len(stamps) / (span_s / PERIOD_S + 1), 3),
         "rate by receipt (Hz)": round((len(receipts) - 1) / (receipts[-1] - receipts[0]), 3),
         "not received": lost, "stamps the node never logged": index.count(None)}
    cdik_gaps, unlogged = [], 0
    for before, after in zip(window, window[1:]):
        if after.cycle != before.cycle + 1:
            unlogged += 1  # the timing log dropped rows: the cause of a gap there cannot be told
        elif (after.stamp_ns - before.stamp_ns) * 1e-9 > DEADLINE_S:
            cause = "cdik's own compute" if after.cpu_us > PERIOD_S * 1e6 else "host stall of the loop"
            cdik_gaps.append({"cycle": after.cycle, "gap_ms": round((after.stamp_ns - before.stamp_ns) * 1e-6, 3),
                              "late_us": after.lateness_us, "cpu_us": after.cpu_us, "cause": cause})
    late = lost_gaps = 0
    for i in range(1, len(stamps)):
        if receipts[i] - receipts[i - 1] <= DEADLINE_S:
            continue
        if index[i] is not None and index[i - 1] is not None and index[i] - index[i - 1] > 1:
            lost_gaps += 1  # the loop stamped commands in between that never arrived
        elif (stamps[i] - stamps[i - 1]) * 1e-9 <= DEADLINE_S:
            late += 1
        # else: the node's own gap, counted above
    f["gaps over 12 ms made by the node's loop (stamps)"] = len(cdik_gaps)
    f["  of them cdik's own compute"] = sum(g["cause"] == "cdik's own compute" for g in cdik_gaps)
    f["  of them a host stall of the loop (woken late)"] = sum(g["cause"] != "cdik's own compute" for g in cdik_gaps)
    f["gaps over 12 ms with commands not delivered (DDS or cdik's writer thread)"] = lost_gaps
    f["gaps over 12 ms in delivery: late (host/DDS/subscriber)"] = late
    f["max receipt gap (ms)"] = round(max(b - a for a, b in zip(receipts, receipts[1:])) * 1e3, 2)
    f["timing-log rows missing in the span"] = unlogged
    return f, cdik_gaps


# The timing log prints stamp_s through a double ("%.9f" of ~1.8e9 s): up to a few hundred ns off header.stamp.
STAMP_MATCH_NS = 2_000


def _cycle_index(cycles, stamp_ns):
    """The index in `cycles` (sorted by stamp) of the cycle that stamped `stamp_ns`, or None."""
    i = bisect.bisect_left(cycles, stamp_ns, key=lambda c: c.stamp_ns)
    near = [j for j in (i - 1, i) if 0 <= j < len(cycles) and abs(cycles[j].stamp_ns - stamp_ns) <= STAMP_MATCH_NS]
    return near[0] if near else None


def adoption(rows, cycles, change):
    """(first status with Status.parameter_change == change, the monotonic wake-up of its adopted cycle)."""
    first = next((r for r in rows if r["parameter_change"] == change), None)
    if first is None:
        return None, None
    wakes = [c.wake_monotonic for c in cycles if c.cycle == first["parameter_adopted_cycle"]]
    return first, (wakes[0] if wakes else first["monotonic"])


class Failures:
    """Collects what failed, so that one run reports every figure and every failure (raise_if_any at the end)."""

    def __init__(self):
        self.messages = []

    def expect(self, condition, message):
        if not condition:
            self.messages.append(str(message))
        return bool(condition)

    def raise_if_any(self):
        if self.messages:
            raise AssertionError(f"{len(self.messages)} check(s) failed:\n- " + "\n- ".join(self.messages))


def check(result, report):
    """The acceptance of issue 11 point 5 on what the rclpy nodes received; `report` collects the figures."""
    rows, cycles, operator = result["statuses"], result["cycles"], result["operator"]
    failures = Failures()
    expect = failures.expect
    report["scheduling (node loop / command subscriber)"] = \
        "SCHED_FIFO" if interop.REALTIME else "SCHED_OTHER (no permission)"
    # -------- commands: >= 99 % received by the default-QoS subscriber, no gap of cdik's making.
    received = result["commands"]
    report["command subscriber QoS (requested)"] = received["requested"]
    report["command writer QoS (offered, per the graph)"] = received.get("command_writers")
    figures, cdik_gaps = command_figures(received, cycles)
    report.update(figures)
    expect(received["requested"]["reliability"] == "RELIABLE", f"subscriber QoS {received['requested']}")
    expect(received["joint_names"] == interop.UR_JOINTS and received["name_changes"] == 0,
           f"joint names {received['joint_names']}, {received['name_changes']} changes")
    expect(received["non_finite"] == 0 and received["max_abs_velocity"] > 1e-3, "non-finite commands or no motion")
    expect(figures["stamps the node never logged"] == 0, "commands whose stamp is not in the node's timing log")
    expect(figures["received % of the node's"] >= 100 * MIN_RECEIVED, f"commands lost: {figures}")
    expect(figures["received % of 125 Hz"] >= 100 * MIN_RECEIVED, f"commands below 125 Hz: {figures}")
    own = [g for g in cdik_gaps if g["cause"] == "cdik's own compute"]
    own_log = [line for line in result["node_log"].splitlines() if "overrun" in line and "cdik's own compute" in line]
    expect(not own and not own_log, f"cycles late on cdik's own compute: {own} {own_log[:5]}")
    expect(len(cdik_gaps) - len(own) <= MAX_HOST_STALL_GAPS, f"the loop stalled by the host too often: {cdik_gaps}")
    report["  the loop's gaps"] = cdik_gaps
    # The command writer's own count of its offered 12 ms deadline: also a write of the cdik-cmd-write thread late,
    # which the loop's stamps cannot show. Measured: 11-13 ms between writes, the loop woken 3-4 ms late by the host
    # just before (listed below); the Cyclone scenario allows the host interop.MAX_MISSES of these, so does this one.
    first, last = received["receipt_monotonic"][0], received["receipt_monotonic"][-1]
    listened = [r for r in rows if first <= r["monotonic"] <= last]
    writer_misses = listened[-1]["command_deadline_miss_count"] - listened[0]["command_deadline_miss_count"]
    report["command writer's offered-deadline misses while subscribed (Status)"] = writer_misses
    # Each with how long the loop was held off in the status period before it: woken late (the node logs such a
    # wake-up as "host stall, not cdik's compute"), or off its CPU within a cycle (wall time over CPU time; measured
    # in CI: woken 0.4 ms late, the command handed over 3.2 ms late for ~0.1 ms of compute). Either leaves the
    # write-to-write gap over 12 ms without any work of cdik's.
    # And whether the subscriber saw a gap over the deadline in that period at all: Fast DDS counts a miss when its
    # deadline timer fires, on its event thread, and a late event thread counts one although the writes went out
    # on time (the receipts show no gap). A miss with a receipt gap and a loop woken on time is cdik's.
    receipts = received["receipt_monotonic"]
    late_wakes, causes = [], []
    for before, after in zip(listened, listened[1:]):
        if after["command_deadline_miss_count"] > before["command_deadline_miss_count"]:
            start, end = before["monotonic"] - 0.05, after["monotonic"]
            near = [c.held_off_us for c in cycles if start <= c.wake_monotonic <= end]
            lateness = max(near, default=0.0)
            late_wakes.append(round(lateness))
            seen = any(b - a > DEADLINE_S for a, b in zip(receipts, receipts[1:]) if start <= b and a <= end)
            causes.append("not seen by the subscriber (deadline timer late)" if not seen
                          else "host stall of the loop" if lateness * 1e-6 > LATE_WAKE_S
                          else "cdik")
    # The node's own account of its writes (cdik-cmd-write's timing, logged when a write-to-write gap passes the
    # deadline): the last such line, or none. A gap the relay accounts to its hand-over (the loop handed over on
    # time, the write() itself short, the writer thread woken late: measured in CI, 4.6 ms on an idle writer
    # pinned with the loop at its priority) is the host's scheduling, as a late loop wake-up is; a miss labelled
    # cdik's above is the host's when such a gap accounts for it.
    write_gaps = [line.split("] ", 3)[-1] for line in result["node_log"].splitlines() if "command writes (" in line]
    report["  the command relay's slow write gaps (node log, last)"] = write_gaps[-1] if write_gaps else "none"
    woken_late = writer_woken_late(result["node_log"])
    report["  slow write gaps of a writer woken late (node log)"] = woken_late
    for i, cause in enumerate(causes):
        if cause == "cdik" and woken_late > 0:
            causes[i], woken_late = "host: the writer thread woken late", woken_late - 1
    report["  the loop's worst hold-off (wake-up lateness + cycle wall over CPU time) before each (us)"] = late_wakes
    report["  the cause of each"] = causes
    report["  the same, whole run (the last status)"] = rows[-1]["command_deadline_miss_count"]
    expect("cdik" not in causes, f"the command writer missed its offered deadline with the loop on time and the "
                                 f"subscriber seeing the gap: {list(zip(late_wakes, causes))}")
    host = sum(1 for cause in causes if cause.startswith("host"))
    expect(host <= MAX_HOST_STALL_GAPS,
           f"the command writer missed its offered deadline in {host} host stalls while the subscriber listened")
    report["node overrun_count"] = rows[-1]["overrun_count"]
    # -------- both operator QoS profiles drove the node (targets valid throughout, either side of the hand-over).
    start, end, switch = operator["play_start_monotonic"], operator["play_end_monotonic"], operator["switch_monotonic"]
    report["poses written (default / sensor-data QoS)"] = operator["written"]
    report["operator stalls over a period (s into play: ms late)"] = \
        {f"{x['at_s']:g}": x["late_ms"] for x in operator["stalls"][:10]}
    report["operator's longest publish() (ms)"] = round(operator["max_publish_ms"], 2)
    report["CPU time, s (operator / command subscriber, whole processes)"] = \
        (round(operator.get("cpu_s", -1), 2), round(received.get("cpu_s", -1), 2))
    wakes = {c.cycle: c.wake_monotonic for c in cycles}
    holds = [int(m) for m in re.findall(r"cycle (\d+): state TRACKING -> HOLDING", result["node_log"])]
    report["node holds while playing (no pose within hold_timeout)"] = \
        sum(start <= wakes.get(c, 0.0) <= end for c in holds)
    tracking = [r for r in rows if start + 0.5 <= r["monotonic"] <= end and r["chains"]]
    assert len(tracking) > 0.8 * 25 * (end - start - 0.5), f"{len(tracking)} statuses while tracking"
    # A stall of the operator's own process (measured: one rmw_fastrtps_cpp publish() of Jazzy blocking 329 ms)
    # leaves the node without poses, and it holds, as it must: those statuses (until 0.1 s after) do not count.
    stalled = [(start + x["at_s"], start + x["at_s"] + x["late_ms"] * 1e-3 + 0.1) for x in operator["stalls"]]
    for name, begin, finish in [("default", start + 0.5, switch), ("sensor_data", switch + 0.1, end)]:
        part = [r for r in tracking if begin <= r["monotonic"] <= finish
                and not any(a <= r["monotonic"] <= b for a, b in stalled)]
        valid = sum(r["chains"][0]["target_valid"] for r in part) / max(1, len(part))
        report[f"statuses with a valid target, {name} QoS poses (%, outside operator stalls)"] = round(100 * valid, 1)
        expect(valid >= 0.95, f"the node did not follow the {name}-QoS poses: {valid:.1%} of {len(part)} statuses")
    # -------- parameters: each change accepted, adopted within 2 cycles, announced on /parameter_events.
    cli, params, got = result["cli_set"], result["parameters"], result["cli_get"]
    report["ros2 param set"] = f"rc {cli.get('returncode')}: {(cli.get('stdout', '') + cli.get('stderr', '')).strip()}"
    report["ros2 param set attempts ('Node not found' retried)"] = cli.get("attempts")
    took = cli.get("returned_monotonic", math.nan) - cli.get("started_monotonic", math.nan)
    report["ros2 param set took (s)"] = round(took, 2)
    report["the client's turn (s of play)"] = round(result.get("client_at_play_s", math.nan), 2)
    report["ros2 param get"] = f"rc {got['returncode']}: {(got['stdout'] + got['stderr']).strip()}"
    report["rclpy client"] = params["way"]
    expect(cli.get("returncode") == 0 and "Set parameter successful" in cli.get("stdout", ""),
           f"`ros2 param set /cdik clearance {CLI_VALUE}`: {report['ros2 param set']}")
    expect(got["returncode"] == 0 and re.search(r"Double value is: 0\.015\b", got["stdout"]),
           f"`ros2 param get /cdik clearance` after the run: {report['ros2 param get']}")
    client_ok = expect(len(params["sets"]) == 1 and params["sets"][0]["successful"], f"{params['way']}: {params}")
    if client_ok:
        expect(abs(params["sets"][0]["read_back"] - CLIENT_VALUE) < 1e-12, f"read back {params['sets'][0]}")
    changes = [("ros2 param set", CLI_VALUE, cli.get("started_monotonic")),
               (params["way"], CLIENT_VALUE, params["sets"][0]["requested_monotonic"] if client_ok else None)]
    # Each change as the loop adopted it (Status.parameter_change counts them); a failed one is not looked for.
    adopted = []
    number = 0
    for how, value, asked in changes:
        if how == "ros2 param set" and "Set parameter successful" not in cli.get("stdout", "") or asked is None:
            continue
        number += 1
        row, when = adoption(rows, cycles, number)
        if not expect(row is not None, f"no status shows parameter change {number} ({how})"):
            continue
        cycles_taken = row["parameter_adopted_cycle"] - row["parameter_received_cycle"]
        report[f"change {number} ({how} {value}): adopted after (cycles / us from receipt)"] = \
            (cycles_taken, round(row["parameter_adoption_delay_us"], 1))
        report[f"change {number}: from the request to the loop (ms)"] = round((when - asked) * 1e3, 1)
        expect(cycles_taken <= MAX_ADOPTION_CYCLES, f"change {number} adopted after {cycles_taken} cycles: {row}")
        adopted.append((when, value))
    changed = [round(e["changed"]["clearance"], 6) for e in params["events"] if "clearance" in e["changed"]]
    report["/parameter_events of /cdik (changed clearance)"] = changed
    expect(changed == [v for _, v in adopted], f"parameter events {params['events']}")
    if len(adopted) == 2:
        expect(adopted[0][0] + interop.SETTLE_S + 0.9 < adopted[1][0],
               f"the CLI's change came too late to settle before the next: {adopted} (the CLI took {took:.2f} s, "
               f"{cli.get('attempts')} attempt(s); the client's turn at {result.get('client_at_play_s')} s of play)")
    # -------- the map from ROS 2 in use, never refused, fresh.
    expect(any(r["map_version"] >= 1 for r in rows), "no status shows the map in use")
    refused = {r["last_rejection_reason"] for r in rows if "octomap" in r["last_rejected_input"]}
    expect(not refused, f"the node refused the map: {refused}")
    report["map versions used"] = rows[-1]["map_version"]
    expect(not any(r["map_stale"] for r in tracking), "the map went stale while it was republished at 2 Hz")
    # -------- distances: >= rho0 - tolerance throughout, the median settling at each rho0 (as the Cyclone
    # scenario checks, with each change counted from its adoption by the loop).
    times, values = [t for t, _ in adopted], [(None, None, v) for _, v in adopted]
    margins = [r["chains"][0]["min_distance"] - interop.clearance_at(r["monotonic"], times, values) for r in tracking]
    worst = margins.index(min(margins))
    report["worst min_distance - rho0 (mm), the node's own"] = round(margins[worst] * 1e3, 3)
    expect(margins[worst] >= -interop.MIN_TOLERANCE,
           f"min distance {tracking[worst]['chains'][0]} below rho0 - {interop.MIN_TOLERANCE} m")
    # The same from the commands the subscriber received (every 5th: 25 Hz), measured by the reference (cdik-measure: no code
    # shared with the node's distance kernel) against the voxels of the map file.
    independent = [(t, d) for t, d in result["independent"] if start + 0.5 <= t <= end]
    if expect(len(independent) > 0.8 * 25 * (end - start - 0.5), f"{len(independent)} commands measured"):
        independent_margins = [d - interop.clearance_at(t, times, values) for t, d in independent]
        worst_independent = min(independent_margins)
        report["worst min_distance - rho0 (mm), independent (cdik-measure)"] = round(worst_independent * 1e3, 3)
        expect(worst_independent >= -interop.MIN_TOLERANCE,
               f"independent distance {worst_independent} m below rho0 - {interop.MIN_TOLERANCE} m")
    report["closest pairs"] = sorted({r["chains"][0]["closest_pair"] for r in tracking})
    windows = zip([interop.RHO_START, *(v for _, v in adopted)], [start + 0.5, *(t + interop.SETTLE_S for t in times)],
                  [*times, end])
    for rho, begin, finish in windows:
        distances = sorted(r["chains"][0]["min_distance"] for r in tracking if begin <= r["monotonic"] <= finish)
        if not expect(distances, f"no status in [{begin}, {finish}]"):
            continue
        median = distances[len(distances) // 2]
        report[f"median min_distance at rho0 = {rho * 1e3:g} mm ({len(distances)} statuses), the node's own"] = \
            round(median * 1e3, 3)
        expect(abs(median - rho) <= interop.SETTLE_TOLERANCE, f"median min distance {median} m at rho0 {rho} m")
        measured = sorted(d for t, d in independent if begin <= t <= finish)
        if expect(measured, f"no command measured in [{begin}, {finish}]"):
            independent_median = measured[len(measured) // 2]
            report[f"median min_distance at rho0 = {rho * 1e3:g} mm, independent"] = round(independent_median * 1e3, 3)
            expect(abs(independent_median - rho) <= interop.SETTLE_TOLERANCE,
                   f"independent median {independent_median} m at rho0 {rho} m")
    failures.raise_if_any()
