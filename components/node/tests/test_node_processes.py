"""Multi-process tests of the cdik node: the real cdik_node, cdik-operator and cdik-listener executables as
separate processes over real Fast DDS (no mocks). Every process waits for matching or for a condition (the
operator for the node's reader and first command, the listener for the first command, the tests for lines in a
log); nothing waits a fixed time for discovery. Each test uses its own DDS domain, derived from the pytest
process id, so parallel ctest runs (-j2) and other builds on the same host do not cross-talk.

Run by ctest (components/node/tests/CMakeLists.txt) with the executables in CDIK_NODE_EXE, CDIK_OPERATOR_EXE,
CDIK_LISTENER_EXE, CDIK_MAP_PUBLISHER_EXE.
"""

import csv as csv_module
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from process_support import finish, process_runner, wait_for_text, write_config  # noqa: E402

NODE = os.environ.get("CDIK_NODE_EXE", "")
OPERATOR = os.environ.get("CDIK_OPERATOR_EXE", "")
LISTENER = os.environ.get("CDIK_LISTENER_EXE", "")
MAP_PUBLISHER = os.environ.get("CDIK_MAP_PUBLISHER_EXE", "")

pytestmark = pytest.mark.skipif(not (NODE and OPERATOR and LISTENER), reason="executables not given")

TEST_INDEX = {
    "test_commands_at_125_hz": 0,
    "test_pose_trigger_follows_the_poses": 1,
    "test_hold_on_missed_deadline_and_resume": 2,
    "test_every_rejection_is_on_the_status_topic": 3,
    "test_clean_shutdown_with_final_zero_velocity": 4,
    "test_stop_during_start_up": 5,
    "test_bimanual_joint_names_are_unique": 7,
    "test_octomap_blocking_the_path_changes_the_commands": 8,
    "test_bad_maps_are_rejected_and_the_previous_map_stays": 9,
    "test_stale_map_holds_or_keeps_as_configured": 10,
    "test_realtime_policies_of_the_threads": 11,
    "test_busy_wait_keeps_both_triggers_running": 12,
    "test_a_target_out_of_reach_is_reported_and_the_arm_stops": 14,
    "test_a_blocked_forearm_is_reported_with_its_pair": 15,
    "test_the_start_up_ik_chooses_the_branch_that_keeps_the_clearance": 16,
}


def domain_for(name):
    """The test's own DDS domain id (10..119, one per test in TEST_INDEX): ctest runs the cases in parallel, and
    two that shared a domain would take each other's poses and commands (a domain from the pid once did: a
    pose-triggered node commanded at 292 Hz on the poses of two operators). The node's tests own 10..159
    (120..129: its allocation test, 130..135: the parameter node tests, 136..159: the endpoint test); 160-189 are
    the parameters component's, 190-229 the interop tests', 9 the latency bench's smoke test."""
    assert name in TEST_INDEX, f"{name}: give it its own index in TEST_INDEX (its DDS domain)"
    return 10 + TEST_INDEX[name]


@pytest.fixture
def run(tmp_path, request):
    """Starts processes in tmp_path; whatever is still running at the end is stopped (by its own pid)."""
    yield from process_runner(tmp_path, domain_for(request.node.name))


def listener_summary(run, name, *extra):
    summary = run.dir / f"{name}.json"
    process = run(name, [LISTENER, "--domain", run.domain, "--summary-json", summary, *extra])
    return process, summary


def load(summary):
    return json.loads(Path(summary).read_text())


def test_commands_at_125_hz(run):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain)])
    listener, summary = listener_summary(run, "listener", "--duration", "4", "--scene", "ur10e_box")
    operator = run("operator", [OPERATOR, "--domain", run.domain, "--duration", "6"])
    finish(listener)
    finish(operator)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    result = load(summary)
    assert 124.0 <= result["rate_hz"] <= 126.0, result
    assert result["commands"] >= 490, result
    # A shared host stalls now and then: allow a few gaps over the deadline (12 ms), no more.
    assert result["gaps_over_deadline"] <= 3, result
    assert result["joint_names"] == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                     "wrist_2_joint", "wrist_3_joint"]
    assert "TRACKING" in result["states"], result
    assert result["max_velocity"] > 0.0, result
    assert result["min_distance_m"] >= 0.0, result
    # Every command measured again by cdik_reference (not the node's kernel): the clearance held.
    assert result["independent_commands_measured"] == result["commands"], result
    assert result["independent_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result


def test_pose_trigger_follows_the_poses(run):
    config = write_config(run.dir, run.domain, "loop: {trigger: pose}\n")
    node = run("node", [NODE, "--config", config])
    listener, summary = listener_summary(run, "listener", "--duration", "3")
    operator = run("operator", [OPERATOR, "--domain", run.domain, "--duration", "5"])
    finish(listener)
    finish(operator)
    node.signal(signal.SIGTERM)
    assert node.wait(15) == 0, node.output()
    result = load(summary)
    assert 123.0 <= result["rate_hz"] <= 127.0, result
    assert "TRACKING" in result["states"], result
    assert "loop pose" in node.output()


def test_busy_wait_keeps_both_triggers_running(run):
    """loop.busy_wait (busy-polling before each expected wake-up) changes when the loop waits, not what it does:
    pose-triggered and timer-driven, the commands come at the operator's / the loop's 125 Hz while tracking."""
    for trigger in ("pose", "timer"):
        config = write_config(run.dir, run.domain, f"loop: {{trigger: {trigger}, busy_wait: 0.0005}}\n")
        node = run(f"node_{trigger}", [NODE, "--config", config])
        listener, summary = listener_summary(run, f"listener_{trigger}", "--duration", "3")
        operator = run(f"operator_{trigger}", [OPERATOR, "--domain", run.domain, "--duration", "5"])
        finish(listener)
        finish(operator)
        node.signal(signal.SIGTERM)
        assert node.wait(15) == 0, node.output()
        result = load(summary)
        assert 123.0 <= result["rate_hz"] <= 127.0, (trigger, result)
        assert "TRACKING" in result["states"], (trigger, result)
        assert result["gaps_over_deadline"] <= 3, (trigger, result)
        assert f"loop {trigger}" in node.output()


def test_hold_on_missed_deadline_and_resume(run):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain)])
    csv = run.dir / "commands.csv"
    listener, summary = listener_summary(run, "listener", "--duration", "4", "--csv", csv)
    # The operator stops publishing for 0.5 s at t = 1.5 s (just after the path starts moving).
    operator = run("operator", [OPERATOR, "--domain", run.domain, "--duration", "4.5", "--pause-at", "1.5",
                                "--pause-for", "0.5"])
    finish(listener)
    finish(operator)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    result = load(summary)
    states = result["states"]
    assert "HOLDING" in states, result
    hold = states.index("HOLDING")
    assert "TRACKING" in states[:hold] and "TRACKING" in states[hold + 1:], f"no resume: {states}"
    # Commands never stop during the hold.
    assert 124.0 <= result["rate_hz"] <= 126.0, result
    assert result["gaps_over_deadline"] <= 3, result
    log = node.output()
    assert "TRACKING -> HOLDING: no operator pose within hold_timeout" in log, log
    assert "HOLDING -> TRACKING" in log, log
    # In the middle of the pause the arm has come to rest (the core decelerates it); after it, it moves again.
    rows = [line.split(",") for line in csv.read_text().splitlines()[1:]]
    dof = 6
    def speeds(t0, t1):
        return [max(abs(float(v)) for v in row[2 + dof:]) for row in rows if t0 <= float(row[0]) <= t1]
    paused = speeds(1.75, 1.9)
    assert paused and max(paused) < 1e-3, f"still moving during the hold: {max(paused)}"
    resumed = speeds(2.1, 2.6)
    assert resumed and max(resumed) > 1e-3, "not moving after the resume"


def test_every_rejection_is_on_the_status_topic(run):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain)])
    listener, summary = listener_summary(run, "listener", "--duration", "4.5")
    injections = ["nan@1.0:0.25", "quaternion@1.5:0.25", "frame@2.0:0.25", "stale@2.5:0.25", "future@3.0:0.25"]
    args = [OPERATOR, "--domain", run.domain, "--duration", "4.5"]
    for injection in injections:
        args += ["--inject", injection]
    operator = run("operator", args)
    finish(listener)
    finish(operator)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    result = load(summary)
    rejections = "\n".join(result["rejections"])
    for kind in ["not finite", "non-unit quaternion", "unknown frame", "stale stamp", "stamp in the future"]:
        assert f"/arm/target_pose: {kind}" in rejections, f"'{kind}' not on /cdik/status:\n{rejections}"
    assert "'odom'" in rejections
    assert result["rejected_inputs"] >= 5 * 25, result
    # Bad input never stops the command stream.
    assert 124.0 <= result["rate_hz"] <= 126.0, result
    log = node.output()
    for kind in ["not finite", "non-unit quaternion", "unknown frame", "stale stamp", "stamp in the future"]:
        assert f"rejected /arm/target_pose: {kind}" in log, f"'{kind}' not in the node's log"


def test_clean_shutdown_with_final_zero_velocity(run):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain)])
    listener, summary = listener_summary(run, "listener", "--duration", "0")  # until the node stops
    operator = run("operator", [OPERATOR, "--domain", run.domain, "--duration", "30"])
    # Wait until the arm is moving along the path (1 s dwell, then motion), then stop the node mid-motion.
    wait_for_text(node, "state STARTING -> TRACKING", 30)
    wait_for_text(listener, "first command received", 30)
    deadline = time.monotonic() + 2.5
    while time.monotonic() < deadline and node.popen.poll() is None:
        time.sleep(0.05)
    node.signal(signal.SIGTERM)
    assert node.wait(15) == 0, node.output()
    finish(listener)
    operator.stop()
    result = load(summary)
    assert result["stopped_seen"], result
    assert result["states"][-1] == "STOPPED", result
    assert result["max_velocity"] > 1e-3, "the arm was not moving when stopped"
    assert result["final_velocity_max_abs"] == 0.0, result
    log = node.output()
    assert "final zero-velocity command written" in log, log
    assert "DDS entities deleted" in log, log
    assert "[error]" not in log and "[critical]" not in log, log


def test_stop_during_start_up(run):
    # Nobody publishes poses: the node waits for them (startup.first_pose_wait); a SIGINT ends it cleanly.
    config = write_config(run.dir, run.domain, "startup: {first_pose_wait: 60}\n")
    node = run("node", [NODE, "--config", config])
    wait_for_text(node, "DDS participant", 20)
    node.signal(signal.SIGINT)
    assert node.wait(10) == 0, node.output()
    assert "stop requested during start-up" in node.output()


def test_bimanual_joint_names_are_unique(run):
    config = write_config(run.dir, run.domain, "scene: bimanual_ur5\nstartup: {first_pose_wait: 0}\n")
    node = run("node", [NODE, "--config", config])
    listener, summary = listener_summary(run, "listener", "--duration", "1")
    finish(listener)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    result = load(summary)
    names = result["joint_names"]
    assert len(names) == 12 and len(set(names)) == 12, names
    assert names[0] == "left_shoulder_pan_joint" and names[6] == "right_shoulder_pan_joint", names
    assert result["states"] == ["STARTING"], result  # no operator: the default postures, no targets


# A 4 cm slab of 2 cm voxels in front of the box's +y face, across the first part of the circumnavigation (the
# operator moves the tool up that face from z = -0.18 m; it reaches the slab's lower edge about 3.3 s in). Its
# faces lie on the voxel grid, so the map is the slab exactly.
SLAB = "0.06,-0.68,-0.10,0.24,-0.64,0.02"
CLEARANCE_M = 0.010
# The node's distance to a map is exact (issue 4: within 1e-5 m of FCL); what remains is the core's own
# tracking of the clearance (Table I: 9.99 mm at 10 mm) and a shared host's occasional late cycle.
MAP_TOLERANCE_M = 0.0005


def drive_through(run, name, map_args=None, duration=5.5, config_extra=""):
    """The node, optionally a map publisher (finished before the operator starts), the listener and the
    operator along the circumnavigation; returns (listener summary, node output, map publisher output)."""
    directory = run.dir / name
    directory.mkdir(exist_ok=True)
    config = write_config(directory, run.domain, config_extra)
    node = run(f"{name}_node", [NODE, "--config", config])
    listener, summary = listener_summary(run, f"{name}_listener", "--duration", duration,  # sees every status
                                         "--scene", "ur10e_box")
    maps_output = ""
    if map_args is not None:
        # The listener sees every status only once its status reader has matched: the maps' refusals during the
        # node's start-up are reported one status each (a later one replaces an earlier one not yet published).
        wait_for_text(node, "/cdik/status: a reader matched", 30)
        publisher = run(f"{name}_maps", [MAP_PUBLISHER, "--domain", run.domain, *map_args])
        finish(publisher)
        maps_output = publisher.output()
    operator = run(f"{name}_operator", [OPERATOR, "--domain", run.domain, "--duration", duration + 1.0])
    finish(listener)
    finish(operator)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    return load(summary), node.output(), maps_output


def test_octomap_blocking_the_path_changes_the_commands(run):
    if not MAP_PUBLISHER:
        pytest.skip("no map publisher")
    without, _, _ = drive_through(run, "without")
    with_map, log, _ = drive_through(run, "with", ["--box", SLAB, "--resolution", "0.02", "--count", "1"])
    assert "obstacle map 1 in use" in log, log
    # Without the map the tool follows the path at the clearance from the box (~10 mm from the target).
    assert without["tracking_error_max_mm"] < 20.0, without
    assert without["map_nearest_statuses"] == 0, without
    # With it the slab pushes the tool out by its 40 mm while the operator drives through it ...
    assert with_map["tracking_error_max_mm"] > without["tracking_error_max_mm"] + 25.0, (with_map, without)
    assert with_map["map_nearest_statuses"] > 10, with_map
    # ... keeping the clearance from the voxels, and from everything else.
    assert with_map["map_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, with_map
    assert with_map["min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, with_map
    # The box's clearance, as cdik_reference measures the commands (independent of the node's kernel; the map's
    # voxels are not in the scene it measures).
    for result in (without, with_map):
        assert result["independent_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result
    assert 124.0 <= with_map["rate_hz"] <= 126.0, with_map
    assert with_map["gaps_over_deadline"] <= 3, with_map
    assert with_map["map_version_last"] == 1, with_map


def test_bad_maps_are_rejected_and_the_previous_map_stays(run):
    if not MAP_PUBLISHER:
        pytest.skip("no map publisher")
    # The slab, then a truncated tree and a map in a frame the scene does not know: both refused with their
    # reason, and the slab (map 1) is what the loop keeps avoiding as the operator drives through it afterwards.
    result, log, maps = drive_through(run, "bad", ["--box", SLAB, "--resolution", "0.02", "--variants",
                                                    "good,truncate,frame:odom", "--interval", "0.3"])
    assert "writing frame:odom" in maps, maps
    rejections = "\n".join(result["rejections"])
    assert "/octomap_binary: payload of" in rejections and "the data ends before the tree is complete" in rejections, \
        rejections
    assert "/octomap_binary: frame 'odom' is not a frame of the scene" in rejections, rejections
    assert "the previous map stays in use" in rejections, rejections
    assert result["rejected_inputs"] >= 2, result
    assert "rejected /octomap_binary: frame 'odom'" in log, log
    assert "obstacle map 1 in use" in log and "obstacle map 2 in use" not in log, log
    assert result["map_version_max"] == 1 and result["map_version_last"] == 1, result
    # The loop kept running ...
    assert 124.0 <= result["rate_hz"] <= 126.0, result
    assert result["gaps_over_deadline"] <= 3, result
    # ... with the previous map: the slab still shapes the motion after the refusals.
    assert result["map_nearest_statuses"] > 10, result
    assert result["tracking_error_max_mm"] > 35.0, result
    assert result["map_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result


def test_stale_map_holds_or_keeps_as_configured(run):
    if not MAP_PUBLISHER:
        pytest.skip("no map publisher")
    # obstacle_timeout 0.5 s. One map, then none for a while: stale. With on_stale: hold the node holds with the
    # reason on /cdik/status and resumes when fresh maps come; with keep it goes on tracking and flags the map.
    for policy in ["hold", "keep"]:
        directory = run.dir / policy
        directory.mkdir()
        config = write_config(directory, run.domain,
                              f"parameters: {{obstacle_timeout: 0.5}}\nobstacles: {{on_stale: {policy}}}\n")
        node = run(f"{policy}_node", [NODE, "--config", config])
        listener, summary = listener_summary(run, f"{policy}_listener", "--duration", "0")  # until the node stops
        operator = run(f"{policy}_operator", [OPERATOR, "--domain", run.domain, "--duration", "30"])
        wait_for_text(listener, "first command received", 30)
        first = run(f"{policy}_maps1", [MAP_PUBLISHER, "--domain", run.domain, "--box", SLAB, "--count", "1"])
        finish(first)
        wait_for_text(node, "obstacle map 1 is stale", 20)
        fresh = run(f"{policy}_maps2", [MAP_PUBLISHER, "--domain", run.domain, "--box", SLAB, "--count", "0",
                                        "--rate", "10", "--duration", "1.0"])
        finish(fresh)
        # The fresh maps ended: the last of them turns stale too.
        deadline = time.monotonic() + 20
        while node.output().count(" is stale (") < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert node.output().count(" is stale (") >= 2, node.output()
        node.signal(signal.SIGINT)
        assert node.wait(15) == 0, node.output()
        finish(listener)
        operator.stop()
        result = load(summary)
        log = node.output()
        assert result["map_stale_seen"], result
        assert "is fresh again" in log, log
        assert 124.0 <= result["rate_hz"] <= 126.0, result
        states = result["states"]
        if policy == "hold":
            assert "obstacle map 1 is stale" in log and "holding" in log, log
            assert "obstacle map stale (older than obstacle_timeout) or none yet" in result["hold_reasons"], result
            tracking = states.index("TRACKING")
            assert "HOLDING" in states[tracking:], states
            hold = states.index("HOLDING", tracking)
            assert "TRACKING" in states[hold + 1:], f"no resume after the fresh map: {states}"
        else:
            assert "still avoiding it" in log, log
            assert "obstacle map stale (older than obstacle_timeout) or none yet" not in result["hold_reasons"], \
                result


def fifo_permitted():
    try:
        return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0
    except FileNotFoundError:
        return False


def thread_policies(pid):
    """{thread name: [(policy, priority), ...]} of every thread of process `pid`, from /proc and sched_getparam."""
    policies = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        tid = int(task.name)
        try:
            name = (task / "comm").read_text().strip()
            policy = os.sched_getscheduler(tid)
            priority = os.sched_getparam(tid).sched_priority
        except (FileNotFoundError, ProcessLookupError):
            continue  # a thread that ended meanwhile
        policies.setdefault(name, []).append((policy, priority))
    return policies


@pytest.mark.skipif(not fifo_permitted(), reason="SCHED_FIFO not permitted here (needs CAP_SYS_NICE or rtprio)")
def test_realtime_policies_of_the_threads(run):
    """With loop.sched_fifo and loop.dds_priority, every thread that touches the participant runs SCHED_FIFO: the
    loop at sched_priority, Fast DDS's threads and cdik's status, map-intake and parameter threads at
    dds_priority (a SCHED_OTHER writer preempted while holding a participant lock would stall the loop's command
    write: measured in CI as 24 ms gaps); the map worker's heavy decoding stays SCHED_OTHER."""
    config = write_config(run.dir, run.domain, "loop: {sched_fifo: true, sched_priority: 80, dds_priority: 70}\n"
                                               "startup: {first_pose_wait: 0}\n")
    node = run("node", [NODE, "--config", config])
    wait_for_text(node, "running; SIGINT or SIGTERM stops", 30)
    policies = thread_policies(node.popen.pid)
    fifo = os.SCHED_FIFO
    assert policies.get("cdik-loop") == [(fifo, 80)], policies
    for name in ("cdik-status", "cdik-map-intake", "cdik-params"):
        assert policies.get(name) == [(fifo, 70)], (name, policies)
    # Fast DDS's own threads (unnamed: the executable's name): receive, event and discovery threads.
    assert sum(1 for p in policies.get("cdik_node", []) if p == (fifo, 70)) >= 4, policies
    assert all(policy != fifo for policy, _ in policies.get("cdik-map-worker", [])), policies
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()


# ---------------------------------------------------------------------------------- honest edges (issue 12.7)

# tool0 at ur10e_box's default posture (the core's forward kinematics: tool pointing down, x y z, qx qy qz qw).
DEFAULT_TOOL = (0.174147, -0.691399, 0.676850, 0.0, 1.0, 0.0, 0.0)
UR10E_VELOCITY_LIMIT = 3.1416  # rad/s, the largest of the UR10e URDF's joint limits


def write_trajectory(path, legs, rate=125.0):
    """A cdik-operator trajectory CSV: `legs` is [(duration_s, from_xyz, to_xyz)], linear between, orientation of
    DEFAULT_TOOL throughout."""
    rows = ["t,chain,x,y,z,qx,qy,qz,qw"]
    t = 0.0
    for duration, start, end in legs:
        steps = max(1, int(round(duration * rate)))
        for k in range(steps):
            a = k / steps
            p = [s0 + a * (s1 - s0) for s0, s1 in zip(start, end)]
            rows.append(f"{t:.6f},arm,{p[0]:.6f},{p[1]:.6f},{p[2]:.6f}," + ",".join(str(v) for v in DEFAULT_TOOL[3:]))
            t += 1.0 / rate
    path.write_text("\n".join(rows) + "\n")
    return path


def ur10e_box_with(path, name, size, xyz):
    """The embedded ur10e_box scene and one more box obstacle (the scene file's `extends`)."""
    path.write_text(f"""extends: ur10e_box
obstacles:
  - name: {name}
    box: [{size[0]}, {size[1]}, {size[2]}]
    pose: {{xyz: [{xyz[0]}, {xyz[1]}, {xyz[2]}]}}
""")
    return path


def run_trajectory(run, trajectory, seconds, config_extra=""):
    node = run("node", [NODE, "--config", write_config(run.dir, run.domain, config_extra)])
    listener, summary = listener_summary(run, "listener", "--duration", seconds)
    operator = run("operator", [OPERATOR, "--domain", run.domain, "--trajectory", trajectory])
    finish(listener)
    finish(operator)
    node.signal(signal.SIGINT)
    assert node.wait(15) == 0, node.output()
    return load(summary), node.output()


def test_a_target_out_of_reach_is_reported_and_the_arm_stops(run):
    # 1 s at the default tool pose, 3 s at a pose 10 m away (well-formed, in the scene frame), 3 s back.
    start = DEFAULT_TOOL[:3]
    far = (10.0, start[1], start[2])
    trajectory = write_trajectory(run.dir / "far.csv", [(1.0, start, start), (3.0, far, far), (3.0, start, start)])
    result, log = run_trajectory(run, trajectory, 7.0)
    assert "arm: out of reach" in result["tracking_conditions"], result
    # 10 m from the shoulder axis' origin (0, 0, 0.1807), the UR10e's reach bound 1.447 m.
    assert 8.0 < result["beyond_reach_max_m"] < 9.0, result
    assert result["condition_episodes_max"] == 1, result
    assert log.count("target out of reach (") == 1, log
    assert "chain 'arm' follows its target again (after: out of reach)" in log, log
    assert result["last_conditions"] == ["arm: tracking"], result
    assert result["max_velocity"] <= UR10E_VELOCITY_LIMIT, result
    assert 124.0 <= result["rate_hz"] <= 126.0, result


def test_a_blocked_forearm_is_reported_with_its_pair(run):
    # ur10e_box with a slab 12 cm under the middle of the forearm at the default posture; the operator lowers the
    # tool 25 cm (the forearm meets the slab on the way), holds it there, then brings it back.
    slab_scene = ur10e_box_with(run.dir / "slab_scene.yaml", "slab", (0.15, 0.15, 0.02), (0.087074, -0.285774, 0.6734))
    start = DEFAULT_TOOL[:3]
    below = (start[0], start[1], start[2] - 0.25)
    trajectory = write_trajectory(run.dir / "down.csv", [(1.0, start, start), (1.0, start, below),
                                                         (3.0, below, below), (1.0, below, start),
                                                         (2.0, start, start)])
    result, log = run_trajectory(run, trajectory, 8.0, f"scene: {slab_scene}\n")
    assert "arm: blocked (arm/forearm_link - slab)" in result["tracking_conditions"], result
    assert result["condition_episodes_max"] == 1, result
    assert log.count("chain 'arm' blocked: arm/forearm_link - slab holds it") == 1, log
    assert "chain 'arm' follows its target again (after: blocked)" in log, log
    assert result["last_conditions"] == ["arm: tracking"], result
    # Blocked is still collision-safe: the clearance holds while the operator pushes.
    assert result["min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result


def test_the_start_up_ik_chooses_the_branch_that_keeps_the_clearance(run):
    # ur10e_box with a wall 25 cm behind the base at the elbow's height. The operator draws the tool 25 cm towards
    # the base and back, twice: at the default posture's branch (elbow up) the elbow swings back into the wall; the
    # elbow-down branch keeps the clearance (core test IkSearch.*). The node collects the first 2.5 s of poses
    # (startup.first_poses_window) and starts on the elbow-down branch; with the first pose alone it starts on
    # the nearest branch and is blocked by the wall.
    wall_scene = ur10e_box_with(run.dir / "wall_scene.yaml", "wall", (0.5, 0.1, 0.4), (0.0, 0.25, 0.8))
    start = DEFAULT_TOOL[:3]
    back = (start[0], start[1] + 0.25, start[2])
    trajectory = write_trajectory(run.dir / "back.csv", [(2.0, start, back), (2.0, back, start),
                                                         (2.0, start, back), (2.0, back, start), (3.0, start, start)])

    def drive(window, name):
        config = write_config(run.dir, run.domain, f"scene: {wall_scene}\nstartup: {{first_poses_window: {window}}}\n")
        node = run(f"node_{name}", [NODE, "--config", config])
        csv = run.dir / f"{name}.csv"
        listener, summary = listener_summary(run, f"listener_{name}", "--duration", "6", "--scene", wall_scene,
                                             "--csv", csv)
        operator = run(f"operator_{name}", [OPERATOR, "--domain", run.domain, "--trajectory", trajectory,
                                            "--no-wait-command", "--wait-match", "20"])
        finish(listener)
        finish(operator)
        node.signal(signal.SIGINT)
        assert node.wait(15) == 0, node.output()
        with open(csv) as rows:
            first = list(csv_module.reader(rows))[1]  # t_receive_s, stamp_s, then the joints in order
        return load(summary), node.output(), float(first[3])  # shoulder_lift_joint

    result, log, shoulder_lift = drive(2.5, "window")
    assert "by nearness to the default posture" in log, log  # "branch k by nearness ...", k > 1
    assert "the nearer ones come closer than the clearance along them" in log, log
    assert shoulder_lift > -0.8, shoulder_lift  # elbow down: the upper arm leans forward (the nearest: -pi/2)
    assert not any("blocked" in c for c in result["tracking_conditions"]), result
    assert result["tracking_error_max_mm"] < 10.0, result
    assert result["independent_commands_measured"] == result["commands"], result
    assert result["independent_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result

    result, log, shoulder_lift = drive(0, "first_pose")
    assert "the branch nearest to the default posture" in log, log
    assert abs(shoulder_lift + 1.5708) < 0.2, shoulder_lift
    assert any(c.startswith("arm: blocked (") and c.endswith(" - wall)") for c in result["tracking_conditions"]), result
    assert result["independent_min_distance_m"] >= CLEARANCE_M - MAP_TOLERANCE_M, result
