"""The visual topics of cdik_node as a ROS 2 consumer (RViz, Foxglove) reads them, through Cyclone DDS.

cdik_node runs ur10e_box with `visual: {enabled: true}` while cdik-operator circles the box. A Cyclone peer reads
/robot_description, /tf_static, /tf, /cdik/markers and /cdik/joint_command with ros2_types.py (written from the
ROS definitions), and checks:
  - the bytes of TFMessage and MarkerArray equal the Python encoding of the decoded message (as test_wire does);
  - the URDF parses, hangs from the scene frame, and names only frames tf publishes;
  - every link and tool frame tf gives, composed from the scene frame, equals the core's forward kinematics of the
    joint command with the same stamp (cdik-frames) to 1e-9;
  - the markers: the box as a CUBE of its size, the tool and its target, contact arrows coloured in [0, 1] with
    their distance as text, each namespace refreshed by a DELETEALL; /tf near the configured 30 Hz.
With node.ros_distro: humble the markers decode in Humble's layout (HumbleMarkerArray) instead.
"""
import csv
import math
import signal
import subprocess
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

import scenario
from ros2_types import (HumbleMarkerArray, JointState, MarkerArray, String, TFMessage, default_qos, latched_qos,
                        sensor_data_qos)
from scenario import Host, Processes, wait_for
from test_wire import assert_same_bytes, take_raw

DOMAINS = {"jazzy": 214, "humble": 215}  # the interop suite's 214..219
FRAMES_EXE = scenario.os.environ.get("CDIK_FRAMES_EXE", "")
BOX_SIZE = (0.36, 0.24, 0.36)  # ur10e_box's box, m
TF_RATE_HZ = 30.0


def stamp_ns(time):
    return time.sec * 1_000_000_000 + time.nanosec


def rotation(x, y, z, w):
    """The rotation matrix of a unit quaternion."""
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix(transform):
    """4 x 4 of a geometry_msgs/Transform."""
    out = np.eye(4)
    out[:3, :3] = rotation(transform.rotation.x, transform.rotation.y, transform.rotation.z, transform.rotation.w)
    out[:3, 3] = (transform.translation.x, transform.translation.y, transform.translation.z)
    return out


def compose(parents, frame, root):
    """X_root,frame from {child: (parent, 4x4)}."""
    out = np.eye(4)
    while frame != root:
        assert frame in parents, f"tf: {frame} does not reach {root}"
        parent, X = parents[frame]
        out = X @ out
        frame = parent
    return out


def run_node(tmp_path, distro, seconds):
    """Runs the node with the visual topics and the operator; returns what a Cyclone peer read."""
    scenario.require_executables()
    assert FRAMES_EXE, "CDIK_FRAMES_EXE not given (run through ctest)"
    domain = DOMAINS[distro]
    dp = DomainParticipant(domain)
    readers = {
        "description": DataReader(dp, Topic(dp, "rt/robot_description", String), qos=latched_qos(1)),
        "tf_static": DataReader(dp, Topic(dp, "rt/tf_static", TFMessage), qos=latched_qos(1)),
        "tf": DataReader(dp, Topic(dp, "rt/tf", TFMessage), qos=default_qos(100)),
        "markers": DataReader(dp, Topic(dp, "rt/cdik/markers", HumbleMarkerArray if distro == "humble" else MarkerArray),
                              qos=default_qos(100)),
        "commands": DataReader(dp, Topic(dp, "rt/cdik/joint_command", JointState), qos=sensor_data_qos(1000)),
    }
    got = {name: [] for name in readers}

    def drain():
        for name, reader in readers.items():
            got[name].extend(take_raw(reader, 256))

    procs = Processes(tmp_path)
    config = tmp_path / "cdik.yaml"
    config.write_text(f"dds: {{domain_id: {domain}}}\nnode: {{ros_distro: {distro}}}\n"
                      f"visual: {{enabled: true, rate: {TF_RATE_HZ}}}\n")
    try:
        node = procs.start("node", [scenario.NODE, "--config", config], Host())
        wait_for(lambda: drain() or len(got["tf_static"]) >= 1, 60, "/tf_static from the node", [node])
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--duration", seconds], Host())
        wait_for(lambda: drain() or len(got["tf"]) >= 3, 60, "/tf while the operator plays", [node, operator])
        # Drained all along: a reader's history (100) would drop what a longer wait left in it.
        wait_for(lambda: drain() or operator.popen.poll() is not None, seconds + 60, "the operator to finish", [node])
        assert operator.wait(10) == 0, operator.output()
        assert node.stop(signal.SIGINT, 20) == 0, node.output()
        drain()
    finally:
        procs.stop_all()
    # The rate by the stamps of what arrived (each /tf carries its cycle's command stamp).
    stamps = sorted(stamp_ns(m.transforms[0].header.stamp) for _, m in got["tf"] if m.transforms)
    got["tf_rate_hz"] = (len(stamps) - 1) / ((stamps[-1] - stamps[0]) * 1e-9)
    got["node_log"] = node.output()
    return got


def check_description(got):
    assert got["description"], "no /robot_description (TRANSIENT_LOCAL: a late reader must get it)"
    robot = ElementTree.fromstring(got["description"][-1][1].data)
    links = {link.get("name") for link in robot.findall("link")}
    static = got["tf_static"][-1][1]
    frames = {t.child_frame_id for t in static.transforms} | {"world"}
    frames |= {t.child_frame_id for t in got["tf"][-1][1].transforms}
    assert links <= frames, f"URDF links without a tf frame: {sorted(links - frames)}"
    assert {"world", "arm/base_link", "arm/shoulder_link", "arm/tool0"} <= links
    meshes = [mesh.get("filename") for mesh in robot.iter("mesh")]
    assert meshes and all(m.startswith("file://") for m in meshes), meshes
    return frames


def check_frames_against_the_core(tmp_path, got):
    """Each /tf message with a joint command of the same stamp: its frames vs cdik-frames to 1e-9."""
    static = {t.child_frame_id: (t.header.frame_id, matrix(t.transform)) for t in got["tf_static"][-1][1].transforms}
    commands = {stamp_ns(c.header.stamp): c for _, c in got["commands"]}
    matched = [(message, commands[stamp_ns(message.transforms[0].header.stamp)]) for _, message in got["tf"]
               if message.transforms and stamp_ns(message.transforms[0].header.stamp) in commands]
    assert len(matched) >= 20, f"only {len(matched)} /tf messages have a joint command of their stamp"
    joints = list(matched[0][1].name)
    q_csv = tmp_path / "q.csv"
    with open(q_csv, "w") as out:
        out.write(",".join(["t"] + joints) + "\n")
        for index, (_, command) in enumerate(matched):
            out.write(",".join([str(index)] + [repr(v) for v in command.position]) + "\n")
    frames_csv = tmp_path / "frames.csv"
    subprocess.run([FRAMES_EXE, "--scene", "ur10e_box", "--commands", q_csv, "--out", frames_csv], check=True,
                   capture_output=True)
    core = {}
    with open(frames_csv) as rows:
        for row in csv.DictReader(rows):
            core.setdefault(int(row["t"]), []).append(row)
    worst_position = worst_rotation = 0.0
    for index, (message, _) in enumerate(matched):
        parents = dict(static)
        parents.update({t.child_frame_id: (t.header.frame_id, matrix(t.transform)) for t in message.transforms})
        for row in core[index]:
            X = compose(parents, row["frame"], "world")
            p = np.array([float(row[k]) for k in "xyz"])
            R = rotation(*(float(row[k]) for k in ("qx", "qy", "qz", "qw")))
            worst_position = max(worst_position, float(np.abs(X[:3, 3] - p).max()))
            worst_rotation = max(worst_rotation, float(np.abs(X[:3, :3] - R).max()))
    print(f"tf vs the core's forward kinematics over {len(matched)} commands, {len(core[0])} frames each: "
          f"worst {worst_position:.2e} m, {worst_rotation:.2e} (rotation entries)")
    assert worst_position <= 1e-9 and worst_rotation <= 1e-9


def check_markers(got):
    arrays = [m for _, m in got["markers"]]
    assert arrays, "no /cdik/markers"
    markers = [marker for array in arrays for marker in array.markers]
    namespaces = {m.ns for m in markers}
    assert {"obstacles", "targets", "contacts", "distances"} <= namespaces, namespaces
    for array in arrays:  # each namespace a message carries is refreshed whole
        carried = {m.ns for m in array.markers}
        cleared = {m.ns for m in array.markers if m.action == 3}
        assert carried == cleared, f"namespaces without a DELETEALL first: {carried - cleared}"
    box = [m for m in markers if m.ns == "obstacles" and m.text == "box"]
    assert box and box[0].type == 1 and all(math.isclose(a, b, abs_tol=1e-12) for a, b in zip(
        (box[0].scale.x, box[0].scale.y, box[0].scale.z), BOX_SIZE)), box[:1]
    arrows = [m for m in markers if m.ns == "contacts" and m.action == 0]
    assert arrows, "no contact arrow while the tool circles the box at the clearance"
    for arrow in arrows:
        assert arrow.type == 0 and len(arrow.points) == 2
        assert all(0.0 <= c <= 1.0 for c in (arrow.color.r, arrow.color.g, arrow.color.b, arrow.color.a))
    labels = [m.text for m in markers if m.ns == "distances" and m.action == 0]
    assert labels and all(label.endswith(" mm") for label in labels), labels[:5]
    assert all(m.header.frame_id == "world" for m in markers)
    return len(arrows)


def test_visual_topics_decode_and_match_the_core(tmp_path):
    got = run_node(tmp_path, "jazzy", 4.0)
    assert_same_bytes("TFMessage", got["tf"][:50])
    assert_same_bytes("MarkerArray", got["markers"][:50])
    assert_same_bytes("String (robot_description)", got["description"])
    check_description(got)
    check_frames_against_the_core(tmp_path, got)
    arrows = check_markers(got)
    print(f"/tf at {got['tf_rate_hz']:.1f} Hz, {len(got['markers'])} marker arrays, {arrows} contact arrows")
    assert 0.7 * TF_RATE_HZ <= got["tf_rate_hz"] <= 1.1 * TF_RATE_HZ, got["tf_rate_hz"]


def test_markers_in_humbles_layout_for_a_humble_system(tmp_path):
    got = run_node(tmp_path, "humble", 2.0)
    assert_same_bytes("MarkerArray (Humble)", got["markers"][:50])
    check_markers(got)


if __name__ == "__main__":
    pytest.main([__file__, "-q", "-s"])
