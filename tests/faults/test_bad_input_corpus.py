"""The bad-input corpus (bad_input_corpus.py) against the real cdik_node, as one table-driven test: this process is
a Cyclone DDS peer (as an rclpy node on rmw_cyclonedds is) that sends each DDS class until /cdik/status names it,
then checks the node's log for its line; the config classes run `cdik_node --check-config`. Also: the README's
table equals the corpus. DDS domain 165.
"""
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[0] / "interop"))
import bad_input_corpus as corpus  # noqa: E402
import scenario  # noqa: E402
from scenario import Host, Processes  # noqa: E402

DOMAIN = 165
MAX_MAP_BYTES = 200_000
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", HERE.parents[1]))
UR_JOINTS = scenario.UR_JOINTS
GOOD_POSE = (0.18, -0.68, -0.18, 0.707106781187, 0.0, 0.0, 0.707106781187)
SAME_INPUT_PAUSE_S = 1.1  # the node logs one line a second per input and kind of mistake (input_rejections.hpp)
WAIT_S = 6.0


def test_the_readme_table_is_the_corpus():
    readme = (SOURCE_DIR / "README.md").read_text()
    assert corpus.markdown() in readme, "README's corpus table differs: python3 tests/faults/bad_input_corpus.py " \
                                        "--markdown prints it"
    assert len(corpus.CORPUS) >= 25 and {c.kind for c in corpus.CORPUS} == set(corpus.KINDS)


def read_bt(path):
    """(resolution, binary data) of an OctoMap .bt file (its text header, then the tree)."""
    raw = path.read_bytes()
    offset, resolution = 0, None
    while True:
        end = raw.index(b"\n", offset)
        key, _, value = raw[offset:end].decode("ascii").strip().partition(" ")
        offset = end + 1
        if key == "res":
            resolution = float(value)
        if key == "data":
            return resolution, raw[offset:]


class Peer:
    """The Cyclone DDS participant that plays the corpus: one writer per input, a /cdik/status reader."""

    def __init__(self, domain):
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic
        import ros2_types as t
        self.t = t
        dp = self.dp = DomainParticipant(domain)
        self.writers = {
            "pose": DataWriter(dp, Topic(dp, "rt/arm/target_pose", t.PoseStamped),
                               qos=t.sensor_data_qos(depth=1, deadline_s=0.012)),
            "joint_state": DataWriter(dp, Topic(dp, "rt/joint_states", t.JointState), qos=t.sensor_data_qos()),
            "map": DataWriter(dp, Topic(dp, "rt/octomap_binary", t.Octomap), qos=t.latched_qos()),
            "parameter": DataWriter(dp, Topic(dp, "rt/cdik/parameter_updates", t.Parameter), qos=t.default_qos(10)),
        }
        self.status = DataReader(dp, Topic(dp, "rt/cdik/status", t.Status), qos=t.default_qos(100))
        self.last = None

    def wait_matched(self, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if all(w.get_publication_matched_status().current_count > 0 for w in self.writers.values()):
                return True
            time.sleep(0.02)
        return False

    def statuses(self):
        from cyclonedds.sub import InvalidSample
        got = [s for s in self.status.take(N=256) if not isinstance(s, InvalidSample)]
        if got:
            self.last = got[-1]
        return got

    def stamp(self, offset_s=0.0):
        now_ns = time.time_ns() + int(offset_s * 1e9)
        return self.t.Time(sec=now_ns // 1_000_000_000, nanosec=now_ns % 1_000_000_000)

    def message(self, case, good_map):
        t, make = self.t, case.make
        if case.kind == "pose":
            x, y, z = make.get("position", GOOD_POSE[:3])
            qx, qy, qz, qw = make.get("orientation", GOOD_POSE[3:])
            return t.PoseStamped(header=t.Header(stamp=self.stamp(make.get("stamp_offset", 0.0)),
                                                 frame_id=make.get("frame_id", "world")),
                                 pose=t.Pose(position=t.Point(x=x, y=y, z=z),
                                             orientation=t.Quaternion(x=qx, y=qy, z=qz, w=qw)))
        if case.kind == "joint_state":
            positions = [0.0, -1.2, 1.5, -1.6, -1.57, 0.0][:make.get("positions", 6)]
            velocities = [0.0] * make.get("velocities", 0)
            if "position_value" in make:
                positions[2] = make["position_value"]
            if "velocity_value" in make:
                velocities = [make["velocity_value"]] + [0.0] * 5
            return t.JointState(header=t.Header(stamp=self.stamp()), name=list(UR_JOINTS), position=positions,
                                velocity=velocities)
        if case.kind == "map":
            return self.map_message(case, good_map)
        value = t.ParameterValue()
        if "double" in make:
            value.type, value.double_value = t.PARAMETER_DOUBLE, make["double"]
        elif "string" in make:
            value.type, value.string_value = t.PARAMETER_STRING, make["string"]
        else:
            value.type, value.string_array_value = 9, make["strings"]  # PARAMETER_STRING_ARRAY
        return t.Parameter(name=make["name"], value=value)

    def map_message(self, case, good_map):
        resolution, data = good_map
        make = case.make
        mutate = make.get("mutate")
        if mutate == "truncate":
            data = data[:len(data) // 2]
        elif mutate == "append":
            data = data + b"\x00\x00"
        elif mutate == "oversize":
            data = data + bytes(300_000 - len(data))
        data = make.get("data", data)
        return self.t.Octomap(header=self.t.Header(stamp=self.stamp(), frame_id=make.get("frame_id", "world")),
                              binary=make.get("binary", True), id=make.get("id", "OcTree"),
                              resolution=make.get("resolution", resolution),
                              data=list(memoryview(data).cast("b")))


def play(peer, case, good_map):
    """Sends `case` until a status names it (or WAIT_S): returns that status, or None."""
    before = peer.last.rejected_input_count if peer.last else 0
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        peer.writers[case.kind].write(peer.message(case, good_map))
        end = time.monotonic() + (0.25 if case.kind in ("map", "parameter") else 0.04)
        while time.monotonic() < end:
            for status in peer.statuses():
                if (status.rejected_input_count > before and status.last_rejected_input == case.status_input
                        and case.reason in status.last_rejection_reason):
                    return status
            time.sleep(0.01)
    return None


def node_config(directory):
    path = directory / "cdik.yaml"
    path.write_text(f"dds: {{domain_id: {DOMAIN}}}\nstate: {{source: joint_states}}\n"
                    "startup: {joint_states_wait: 0, first_pose_wait: 0}\n"
                    f"obstacles: {{max_map_bytes: {MAX_MAP_BYTES}}}\nstatus: {{rate: 50}}\n")
    return path


def test_every_bad_input_gets_its_diagnostic(tmp_path):
    pytest.importorskip("cyclonedds")
    scenario.require_executables()
    box = tmp_path / "box.bt"
    subprocess.run([scenario.BOX_OCTOMAP, "--out", box, "--resolution", "0.04"], check=True, capture_output=True)
    good_map = read_bt(box)
    assert len(good_map[1]) < MAX_MAP_BYTES, len(good_map[1])
    procs = Processes(tmp_path)
    results, missing = [], []
    try:
        node = procs.start("node", [scenario.NODE, "--config", node_config(tmp_path)], Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
        peer = Peer(DOMAIN)
        assert peer.wait_matched(20), "the node's readers did not match the peer's writers"
        # What is accepted first must stay: a good map (the map version the node reports at the end).
        peer.writers["map"].write(peer.map_message(corpus.Case("map", "good", ""), good_map))
        scenario.wait_for(lambda: any(s.map_version >= 1 for s in peer.statuses()), 20, "the good map", [node])
        first_cycle = peer.last.cycle_count
        last_on_input = {}
        for case in (c for c in corpus.CORPUS if c.kind != "config"):
            pause = last_on_input.get(case.status_input, 0.0) + SAME_INPUT_PAUSE_S - time.monotonic()
            if pause > 0:
                time.sleep(pause)
            status = play(peer, case, good_map)
            last_on_input[case.status_input] = time.monotonic()
            if status is None:
                last = peer.last
                missing.append(f"{case.kind} / {case.name}: no status named it within {WAIT_S} s; last: "
                               f"{last.last_rejected_input!r}: {last.last_rejection_reason!r}")
            else:
                results.append((case, status.last_rejection_reason))
        time.sleep(0.5)
        peer.statuses()
        end = peer.last
        assert node.popen.poll() is None, f"the node stopped:\n{node.output()}"
    finally:
        procs.stop_all()
    assert not missing, "\n".join(missing)
    log = node.output()
    unlogged = [f"{c.kind} / {c.name}: no 'rejected {c.status_input}: ...{c.reason}...'" for c, _ in results
                if not any(f"rejected {c.status_input}: " in line and c.reason in line for line in log.splitlines())]
    assert not unlogged, "\n".join(unlogged) + f"\nnode log:\n{log}"
    # Nothing accepted was lost and the loop never stopped: the good map is still map 1, cycles went on.
    assert end.map_version == 1, f"map version {end.map_version}: a refused map replaced the good one"
    assert end.cycle_count > first_cycle + 125, (first_cycle, end.cycle_count)
    for case, reason in results:
        print(f"{case.kind:11s} {case.name:28s} {reason[:140]}")


@pytest.mark.parametrize("case", [c for c in corpus.CORPUS if c.kind == "config"], ids=lambda c: c.name)
def test_every_bad_config_is_refused_at_start_up(tmp_path, case):
    scenario.require_executables()
    yaml = case.make["yaml"]
    path = tmp_path / "cdik.yaml"
    path.write_text(yaml if yaml.startswith("dds:") else f"dds: {{domain_id: {DOMAIN}}}\n{yaml}")
    result = subprocess.run([scenario.NODE, "--config", path, "--check-config"], capture_output=True, text=True,
                            timeout=60)
    output = result.stdout + result.stderr
    assert result.returncode == case.make.get("exit", 2), f"exit {result.returncode}:\n{output}"
    for fragment in case.reason.split("|"):
        assert fragment in output, f"'{fragment}' not in:\n{output}"
    print(output.strip().splitlines()[-1])


def test_the_documented_example_is_valid():
    scenario.require_executables()
    result = subprocess.run([scenario.NODE, "--config", SOURCE_DIR / "deploy" / "cdik.yaml", "--check-config",
                             "--domain", str(DOMAIN)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
