"""cdik-track-to-mcap: an offline cdik-track run as an MCAP file in the live recording's layout.

cdik-track runs cdik's loop offline and writes CSVs (the operator's trajectory in, one row per cycle and chain
out). This writes what the live node and operator would have put on DDS for the same run, with the same topics,
types, schemas and QoS metadata as cdik-record, so the same tools (Foxglove, the read-back tests, cdik-replay)
take both: the targets on /<chain>/target_pose (geometry_msgs/PoseStamped, one per trajectory row), the commands
on /cdik/joint_command (sensor_msgs/JointState, every cycle, all chains in one message, names as the node's
`command.joint_name_prefix: auto`) and /cdik/status (cdik_msgs/Status every --status-every cycles: state
TRACKING, per chain the minimum distance, closest pair, whether constraints shaped the cycle, the tool's
position and orientation error against the target in force, the cycle's timings). An offline run has no
receipt: log_time = publish_time = header stamp = --start-time + t.

Why a converter and not a writer in cdik-track: there is no MCAP library for C++ in Debian 12 and the project
vendors none; the Python writer is the one the live recorder uses.
"""
import argparse
import bisect
import csv
import math
import sys
import time
from pathlib import Path

from .dds_types import DdsTypes
from .idl_model import TypeRegistry
from .locations import default_idl_roots
from .mcap_out import McapRecording
from .qos_profiles import RMW_INFINITE, profiles_yaml

# What cdik_node and the operator offer (qos/README.md), so a replay of an offline run offers the same.
_TWELVE_MS = {"sec": 0, "nsec": 12_000_000}


def _profile(reliability, durability, depth, deadline=RMW_INFINITE):
    return {"history": 1, "depth": depth, "reliability": reliability, "durability": durability,
            "deadline": deadline, "lifespan": RMW_INFINITE, "liveliness": 1,
            "liveliness_lease_duration": RMW_INFINITE, "avoid_ros_namespace_conventions": False}


POSE_QOS = _profile(2, 2, 1, _TWELVE_MS)      # BEST_EFFORT, VOLATILE, deadline 12 ms (the operator)
COMMAND_QOS = _profile(1, 2, 1, _TWELVE_MS)   # cdik_command_reliable_writer
STATUS_QOS = _profile(1, 1, 1)                # cdik_status_writer: RELIABLE, TRANSIENT_LOCAL
STATE_TRACKING = 1


def read_rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def joint_columns(header):
    return [name[2:] for name in header if name.startswith("q_")]


def targets_by_chain(trajectory_rows):
    """{chain: ([t], [(x, y, z, qx, qy, qz, qw)])}, each in time order."""
    chains = {}
    for row in trajectory_rows:
        times, poses = chains.setdefault(row["chain"], ([], []))
        times.append(float(row["t"]))
        poses.append(tuple(float(row[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw")))
    return chains


def target_at(targets, t):
    """The sample in force at t (sample and hold, as the tracker plays the trajectory), or None before it."""
    times, poses = targets
    index = bisect.bisect_right(times, t + 1e-12) - 1
    return poses[index] if index >= 0 else None


def tool_errors(target, tool):
    """(position error m, orientation error rad) between a target and the commanded tool pose."""
    position = math.dist(target[:3], tool[:3])
    dot = abs(sum(a * b for a, b in zip(target[3:], tool[3:])))
    norms = math.sqrt(sum(a * a for a in target[3:]) * sum(b * b for b in tool[3:]))
    return position, 2.0 * math.acos(min(1.0, dot / norms)) if norms > 0 else 0.0


def stamp(types, ns):
    return types.for_ros_name("builtin_interfaces/msg/Time")(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def header(types, ns, frame_id=""):
    return types.for_ros_name("std_msgs/msg/Header")(stamp=stamp(types, ns), frame_id=frame_id)


def convert(trajectory_path, track_path, out_path, start_ns, frame_id="world", status_every=5, registry=None,
            compression="zstd"):
    """Writes the MCAP file; returns {topic: messages}."""
    registry = registry or TypeRegistry.load(*default_idl_roots())
    types = DdsTypes(registry)
    Pose, Point, Quaternion = (types.for_ros_name(f"geometry_msgs/msg/{n}") for n in ("Pose", "Point", "Quaternion"))
    PoseStamped = types.for_ros_name("geometry_msgs/msg/PoseStamped")
    JointState = types.for_ros_name("sensor_msgs/msg/JointState")
    Status = types.for_ros_name("cdik_msgs/msg/Status")
    ChainStatus = types.for_ros_name("cdik_msgs/msg/ChainStatus")
    trajectory = read_rows(trajectory_path)
    track = read_rows(track_path)
    if not track:
        raise SystemExit(f"cdik-track-to-mcap: {track_path} has no rows")
    joints = joint_columns(track[0].keys())
    targets = targets_by_chain(trajectory)
    chains = list(dict.fromkeys(row["chain"] for row in track))
    recording = McapRecording(Path(out_path), registry, compression=compression,
                              library="cdik-track-to-mcap")
    at = lambda t: start_ns + round(float(t) * 1e9)  # noqa: E731
    messages = []  # (time, topic, dds name, qos, data): written in time order at the end

    for chain, (times, poses) in targets.items():
        for t, (x, y, z, qx, qy, qz, qw) in zip(times, poses):
            message = PoseStamped(header=header(types, at(t), frame_id),
                                  pose=Pose(position=Point(x=x, y=y, z=z),
                                            orientation=Quaternion(x=qx, y=qy, z=qz, w=qw)))
            messages.append((at(t), f"/{chain}/target_pose", "geometry_msgs::msg::dds_::PoseStamped_", POSE_QOS,
                             message.serialize()))

    cycles = {}
    for row in track:
        cycles.setdefault(row["t"], []).append(row)
    for cycle, (t, rows) in enumerate(cycles.items()):
        names, positions, velocities = [], [], []
        for row in rows:
            for joint in joints:
                if row[f"q_{joint}"] == "":
                    continue  # a chain with fewer joints than the widest
                names.append(joint if len(chains) == 1 else f"{row['chain']}_{joint}")
                positions.append(float(row[f"q_{joint}"]))
                velocities.append(float(row[f"qd_{joint}"]))
        command = JointState(header=header(types, at(t)), name=names, position=positions, velocity=velocities)
        messages.append((at(t), "/cdik/joint_command", "sensor_msgs::msg::dds_::JointState_", COMMAND_QOS,
                         command.serialize()))
        if cycle % status_every:
            continue
        chain_statuses = []
        for row in rows:
            tool = tuple(float(row[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw"))
            target = target_at(targets[row["chain"]], float(t)) if row["chain"] in targets else None
            position_error, orientation_error = tool_errors(target, tool) if target else (0.0, 0.0)
            chain_statuses.append(ChainStatus(
                chain=row["chain"], min_distance=float(row["min_distance"]), closest_pair=row["closest"],
                constraints_active=row["active"] == "1", target_valid=target is not None,
                position_error_m=position_error, orientation_error_rad=orientation_error, condition="tracking"))
        status = Status(header=header(types, at(t)), state=STATE_TRACKING, chains=chain_statuses,
                        ik_time_us=float(rows[0]["ik_us"]), cds_time_us=float(rows[0]["cds_us"]),
                        cycle_time_us=float(rows[0]["cycle_us"]), cycle_count=cycle + 1, step_status="ok")
        messages.append((at(t), "/cdik/status", "cdik_msgs::msg::dds_::Status_", STATUS_QOS, status.serialize()))

    messages.sort(key=lambda m: m[0])  # stable: within one instant, targets before commands before status
    for when, topic, dds_name, qos, data in messages:
        recording.add_channel(topic, dds_name, profiles_yaml([qos]))
        recording.add_message(topic, data, when, when)
    recording.finish()
    return dict(recording.counts)


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="cdik-track-to-mcap", description=__doc__.split("\n\n")[0])
    parser.add_argument("--trajectory", required=True, help="cdik-track's input CSV: t,chain,x,y,z,qx,qy,qz,qw")
    parser.add_argument("--track", required=True, help="cdik-track's output CSV (--out)")
    parser.add_argument("--out", required=True, help="the MCAP file to write")
    parser.add_argument("--start-time", type=float, default=None,
                        help="s since the Unix epoch of t = 0 (default: now)")
    parser.add_argument("--frame-id", default="world", help="frame of the target poses (the scene frame)")
    parser.add_argument("--status-every", type=int, default=5, help="a status every N cycles (5: the node's 25 Hz)")
    parser.add_argument("--compression", choices=["none", "lz4", "zstd"], default="zstd")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    start_ns = time.time_ns() if args.start_time is None else round(args.start_time * 1e9)
    counts = convert(args.trajectory, args.track, args.out, start_ns, args.frame_id, max(1, args.status_every),
                     compression=args.compression)
    print("cdik-track-to-mcap: wrote " + args.out + ": " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())),
          flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
