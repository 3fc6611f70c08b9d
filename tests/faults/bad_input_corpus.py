"""The bad-input corpus (issue 15 point 2): every class of bad input cdik_node must refuse, and the diagnostic each
must produce. One table, used three ways: test_bad_input_corpus.py plays it against the real node (the DDS classes
from a Cyclone DDS peer, the config classes through `cdik_node --check-config`), `--markdown` prints it for the
README (which the test compares with this table, so the two cannot drift), and a reader learns from it what the node
says about each mistake.

A DDS class is refused with `last_rejected_input` = `status_input` and `reason` in `last_rejection_reason` on
/cdik/status, and a log line `rejected <status_input>: ...` containing `reason`; what was accepted before stays in
use (the test checks the map sent first is still the one in use at the end, and that the loop kept cycling). A config
class makes `--check-config` exit 2 (1: a QoS profile the QoS file lacks, a DDS error) with every `reason` fragment
(`|`-separated) in its message: the field, the value and what is allowed.
"""
import argparse
import math
from dataclasses import dataclass, field

POSE = "/arm/target_pose"
JOINTS = "/joint_states"
MAP = "/octomap_binary"
NAN, INF = math.nan, math.inf


@dataclass(frozen=True)
class Case:
    kind: str          # pose | joint_state | map | parameter | config
    name: str          # the class, a few words
    what: str          # the bad input, for the README
    make: dict = field(default_factory=dict)  # how the test builds it (see test_bad_input_corpus.py)
    status_input: str = ""  # last_rejected_input (DDS classes)
    reason: str = ""   # in last_rejection_reason and the log line; config: '|'-separated fragments of the error


CORPUS = [
    # ---- operator poses (geometry_msgs/PoseStamped on /arm/target_pose)
    Case("pose", "position not finite", "position.x = NaN", {"position": (NAN, -0.68, -0.18)}, POSE,
         "not finite: position (nan"),
    Case("pose", "orientation not finite", "orientation.w = +Inf", {"orientation": (0.0, 0.0, 0.0, INF)}, POSE,
         "orientation (0, 0, 0, inf) is not finite"),
    Case("pose", "zero quaternion", "orientation (0, 0, 0, 0)", {"orientation": (0.0, 0.0, 0.0, 0.0)}, POSE,
         "non-unit quaternion: orientation quaternion has norm 0"),
    Case("pose", "unnormalised quaternion", "orientation (0, 0, 0, 2)", {"orientation": (0.0, 0.0, 0.0, 2.0)}, POSE,
         "non-unit quaternion: orientation quaternion has norm 2"),
    Case("pose", "unknown frame", "header.frame_id 'odom'", {"frame_id": "odom"}, POSE,
         "unknown frame: frame_id 'odom' is unknown; accepted: '' or 'world'"),
    Case("pose", "stale stamp", "header.stamp 10 s ago", {"stamp_offset": -10.0}, POSE,
         "s old, more than input.max_pose_age = 0.1 s"),
    Case("pose", "stamp in the future", "header.stamp 10 s ahead", {"stamp_offset": 10.0}, POSE,
         "s in the future, more than input.max_pose_age = 0.1 s"),
    # ---- measured joint states (sensor_msgs/JointState on /joint_states, state.source: joint_states)
    Case("joint_state", "fewer positions than names", "6 names, 5 positions", {"positions": 5}, JOINTS,
         "sizes differ: 6 names, 5 positions, 0 velocities"),
    Case("joint_state", "velocities of another size", "6 names, 6 positions, 3 velocities", {"velocities": 3},
         JOINTS, "sizes differ: 6 names, 6 positions, 3 velocities"),
    Case("joint_state", "position not finite", "position[2] = NaN", {"position_value": NAN}, JOINTS,
         "a position or velocity is not finite"),
    Case("joint_state", "velocity not finite", "velocity[0] = -Inf", {"velocity_value": -INF}, JOINTS,
         "a position or velocity is not finite"),
    # ---- OctoMaps (octomap_msgs/Octomap on /octomap_binary; a good box map is accepted first)
    Case("map", "truncated tree", "the box map's data cut in half", {"mutate": "truncate"}, MAP,
         "the data ends before the tree is complete"),
    Case("map", "bytes after the tree", "the box map's data + 2 bytes", {"mutate": "append"}, MAP,
         "bytes are left over after the tree ends"),
    Case("map", "empty binary root", "binary data 00 00 (a root without children)", {"data": b"\x00\x00"}, MAP,
         "the binary tree's root has no children"),
    Case("map", "binary ColorOcTree", "binary: true, id 'ColorOcTree'", {"id": "ColorOcTree"}, MAP,
         "binary map of tree type 'ColorOcTree': only 'OcTree' is read in binary form"),
    Case("map", "unknown tree type", "binary: false, id 'CountingOcTree'", {"id": "CountingOcTree", "binary": False},
         MAP, "full map of tree type 'CountingOcTree': only 'OcTree' and 'ColorOcTree' are read"),
    Case("map", "zero resolution", "resolution 0", {"resolution": 0.0}, MAP,
         "resolution 0 m is not a positive finite number"),
    Case("map", "resolution not finite", "resolution NaN", {"resolution": NAN}, MAP,
         "m is not a positive finite number"),
    Case("map", "unknown frame", "header.frame_id 'odom'", {"frame_id": "odom"}, MAP,
         "frame 'odom' is not a frame of the scene"),
    Case("map", "over the size limit", "300,000 bytes with obstacles.max_map_bytes 200,000", {"mutate": "oversize"},
         MAP, "bytes is over the limit of 200000 bytes"),
    # ---- runtime parameters (rcl_interfaces/Parameter on /cdik/parameter_updates; the services say the same)
    Case("parameter", "out of range", "clearance = -0.01", {"name": "clearance", "double": -0.01},
         "parameter clearance (parameter topic)",
         "'clearance' = -0.01 m is out of the allowed range [0, 0.5]"),
    Case("parameter", "not finite", "clearance = NaN", {"name": "clearance", "double": NAN},
         "parameter clearance (parameter topic)",
         "'clearance' = nan is not a number (NaN)"),
    Case("parameter", "wrong type", "clearance = 'wide'", {"name": "clearance", "string": "wide"},
         "parameter clearance (parameter topic)",
         "'clearance' has type double, got a value of type string"),
    Case("parameter", "unknown name", "no_such_gain = 1.0", {"name": "no_such_gain", "double": 1.0},
         "parameter no_such_gain (parameter topic)",
         "'no_such_gain' is not declared"),
    Case("parameter", "read-only", "robots = ['left']", {"name": "robots", "strings": ["left"]},
         "parameter robots (parameter topic)", "'robots' is read-only"),
    Case("parameter", "shorter than a cycle", "hold_timeout = 0.001 s (the loop period is 8 ms)",
         {"name": "hold_timeout", "double": 0.001}, "parameter hold_timeout (parameter topic)",
         "is shorter than the loop period 0.008000 s"),
    # ---- config files (cdik_node --check-config: exit 2)
    Case("config", "unknown choice", "loop: {trigger: sometimes}", {"yaml": "loop: {trigger: sometimes}\n"},
         reason="loop.trigger|'sometimes'|timer, pose"),
    Case("config", "out of range", "status: {rate: 0}", {"yaml": "status: {rate: 0}\n"},
         reason="status.rate|0 is out of range|(0, 1000] Hz"),
    Case("config", "domain out of range", "dds: {domain_id: 300}", {"yaml": "dds: {domain_id: 300}\n"},
         reason="dds.domain_id|300|0..232"),
    Case("config", "relative topic", "topics: {joint_command: cdik/joint_command}",
         {"yaml": "topics: {joint_command: cdik/joint_command}\n"}, reason="topics.joint_command|not absolute"),
    Case("config", "parameter out of range", "parameters: {clearance: -1}", {"yaml": "parameters: {clearance: -1}\n"},
         reason="parameters.clearance|-1|range"),
    Case("config", "unknown field", "loop: {rate_hz: 3}", {"yaml": "loop: {rate_hz: 3}\n"},
         reason="loop.rate_hz|unknown field"),
    Case("config", "unknown chain", "topics: {chains: {leftarm: {target_pose: /x}}}",
         {"yaml": "topics: {chains: {leftarm: {target_pose: /x}}}\n"}, reason="topics.chains.leftarm|no chain 'leftarm'"),
    Case("config", "hold shorter than a cycle", "parameters: {hold_timeout: 0.001}",
         {"yaml": "parameters: {hold_timeout: 0.001}\n"}, reason="parameters.hold_timeout|shorter than the loop period"),
    Case("config", "wrong type", "status: {rate: fast}", {"yaml": "status: {rate: fast}\n"},
         reason="status.rate|fast"),
    Case("config", "not YAML", "loop: {trigger: [", {"yaml": "loop: {trigger: [\n"}, reason="cdik.yaml"),
    Case("config", "missing scene file", "scene: /nonexistent/scene.yaml", {"yaml": "scene: /nonexistent/scene.yaml\n"},
         reason="/nonexistent/scene.yaml"),
    Case("config", "QoS profile not in the file", "qos: {pose_reader: no_such_profile}",
         {"yaml": "qos: {pose_reader: no_such_profile}\n", "exit": 1}, reason="no_such_profile"),
    Case("config", "map limit out of range", "obstacles: {max_map_bytes: 10}", {"yaml": "obstacles: {max_map_bytes: 10}\n"},
         reason="obstacles.max_map_bytes|10|1024"),
]

KINDS = {"pose": "Operator pose", "joint_state": "Joint state", "map": "OctoMap", "parameter": "Parameter",
         "config": "Config file"}


def markdown():
    """The README's table: one row a class."""
    rows = ["| # | input | class | bad input | diagnostic |", "|---|---|---|---|---|"]
    for number, case in enumerate(CORPUS, 1):
        if case.kind == "config":
            diagnostic = f"`--check-config` exit {case.make.get('exit', 2)}: " + \
                ", ".join(f"`{f}`" for f in case.reason.split("|"))
        else:
            diagnostic = f"status `{case.status_input}`: `{case.reason}`; log `rejected {case.status_input}: ...`"
        rows.append(f"| {number} | {KINDS[case.kind]} | {case.name} | {case.what.replace('|', '/')} | {diagnostic} |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="print the README table")
    if parser.parse_args().markdown:
        print(markdown(), end="")
