"""Command listener: checks cdik's sensor_msgs/JointState commands on /cdik/joint_command.

QoS: ROS 2's sensor-data profile (BEST_EFFORT, VOLATILE; cdik's command writer is BEST_EFFORT, so a RELIABLE
reader would not match) with a requested 12 ms deadline (one period + allowance, qos/README.md): Cyclone DDS counts
every 12 ms without a command (requested_deadline_missed), independently of this process's Python timing.

Checked per command: the joint names (--expect-names), every position and velocity finite, positions within the
URDF's limits and |velocities| within its velocity limits (--urdf). Summary: commands, rate over the measured
span, Cyclone's deadline-miss count, gaps over the deadline by receipt time and by header stamp (the node stamps
each command with its cycle time), violations, the joint names seen. --csv: every command's positions, which
the scenario measures afterwards with cdik-measure (the independent distance).
"""
import argparse
import math
import time
import xml.etree.ElementTree as ElementTree

from common import StopFlag, log, participant, take_valid, write_json
from cyclonedds.core import ReadCondition, SampleState, ViewState, InstanceState, WaitSet
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from ros2_types import JointState, sensor_data_qos


def urdf_limits(path):
    """{joint: (lower, upper, velocity)} of the URDF's revolute / prismatic joints (continuous: no position limit)."""
    limits = {}
    for joint in ElementTree.parse(path).getroot().iter("joint"):
        limit = joint.find("limit")
        if limit is None or joint.get("type") not in ("revolute", "prismatic", "continuous"):
            continue
        lower = float(limit.get("lower", "-inf")) if joint.get("type") != "continuous" else -math.inf
        upper = float(limit.get("upper", "inf")) if joint.get("type") != "continuous" else math.inf
        limits[joint.get("name")] = (lower, upper, float(limit.get("velocity", "inf")))
    return limits


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--topic", default="/cdik/joint_command")
    parser.add_argument("--deadline", type=float, default=0.012, help="requested deadline, s")
    parser.add_argument("--duration", type=float, default=10.0, help="s to listen from the first command")
    parser.add_argument("--wait", type=float, default=30.0, help="s to wait for the first command")
    parser.add_argument("--expect-names", default="", help="comma-separated joint names")
    parser.add_argument("--urdf", help="joint limits from this URDF")
    parser.add_argument("--summary-json")
    parser.add_argument("--csv", help="every command's receipt time (monotonic, s) and positions, for cdik-measure")
    args = parser.parse_args()
    stop = StopFlag()
    expected = [n for n in args.expect_names.split(",") if n]
    limits = urdf_limits(args.urdf) if args.urdf else {}
    dp = participant(args.domain)
    reader = DataReader(dp, Topic(dp, "rt" + args.topic, JointState),
                        qos=sensor_data_qos(depth=5, deadline_s=args.deadline))
    waitset = WaitSet(dp)
    waitset.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    s = {"commands": 0, "gaps_over_deadline_receipt": 0, "gaps_over_deadline_stamp": 0, "max_gap_receipt_ms": 0.0,
         "max_gap_stamp_ms": 0.0, "non_finite": 0, "position_limit_violations": 0, "velocity_limit_violations": 0,
         "name_mismatches": 0, "joint_names": [], "violations": [], "max_abs_velocity": 0.0}
    first = last = last_stamp = None
    rows = []  # (receipt time, positions), written at the end
    start_wait = time.monotonic()
    misses_before = None
    while not stop.stopped:
        waitset.wait(duration(milliseconds=50))
        now = time.monotonic()
        for command in take_valid(reader, 64):
            if first is None:
                first = now
                misses_before = reader.get_requested_deadline_missed_status().total_count
                s["first_command_monotonic"] = now
                log("listener", "first command received")
            stamp = command.header.stamp.sec + command.header.stamp.nanosec * 1e-9
            if last is not None:
                gap, stamp_gap = now - last, stamp - last_stamp
                s["max_gap_receipt_ms"] = max(s["max_gap_receipt_ms"], gap * 1e3)
                s["max_gap_stamp_ms"] = max(s["max_gap_stamp_ms"], stamp_gap * 1e3)
                s["gaps_over_deadline_receipt"] += gap > args.deadline
                s["gaps_over_deadline_stamp"] += stamp_gap > args.deadline
            last, last_stamp = now, stamp
            s["commands"] += 1
            names = list(command.name)
            if not s["joint_names"]:
                s["joint_names"] = names
            if expected and names != expected:
                s["name_mismatches"] += 1
            values = list(command.position) + list(command.velocity)
            if len(command.position) != len(names) or len(command.velocity) != len(names):
                s["violations"].append(f"sizes {len(names)} names, {len(command.position)} positions, "
                                       f"{len(command.velocity)} velocities")
            if not all(math.isfinite(v) for v in values):
                s["non_finite"] += 1
                continue
            if args.csv:
                rows.append((now, list(command.position)))
            for name, q, qd in zip(names, command.position, command.velocity):
                s["max_abs_velocity"] = max(s["max_abs_velocity"], abs(qd))
                if name not in limits:
                    continue
                lower, upper, velocity = limits[name]
                if not lower - 1e-9 <= q <= upper + 1e-9:
                    s["position_limit_violations"] += 1
                    s["violations"].append(f"{name} position {q} outside [{lower}, {upper}]")
                if abs(qd) > velocity * (1 + 1e-9):
                    s["velocity_limit_violations"] += 1
                    s["violations"].append(f"{name} velocity {qd} over {velocity}")
        if first is None and now - start_wait > args.wait:
            log("listener", "no command received")
            break
        if first is not None and now - first >= args.duration:
            break
    if first is not None:
        s["last_command_monotonic"] = last
        span = last - first
        s["rate_hz"] = (s["commands"] - 1) / span if span > 0 else 0.0
        s["requested_deadline_missed"] = reader.get_requested_deadline_missed_status().total_count - misses_before
    s["violations"] = s["violations"][:20]
    if args.csv:
        with open(args.csv, "w") as out:
            out.write(",".join(["t"] + s["joint_names"]) + "\n")
            out.writelines(f"{t:.6f}," + ",".join(repr(q) for q in positions) + "\n" for t, positions in rows)
    log("listener", f"done: {s['commands']} commands")
    write_json(args.summary_json, s)
    return 0 if first is not None else 1


if __name__ == "__main__":
    raise SystemExit(main())
