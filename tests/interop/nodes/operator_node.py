"""Operator node: geometry_msgs/PoseStamped on /<chain>/target_pose at 125 Hz from a trajectory file.

QoS: ROS 2's sensor-data profile (BEST_EFFORT, VOLATILE) with KEEP_LAST 1 and a 12 ms deadline offered, which
is what cdik's pose reader (`cdik_pose_reader`: BEST_EFFORT, deadline 12 ms) needs (qos/README.md): a writer
offering no deadline would not match it. Trajectory CSV: t,chain,x,y,z,qx,qy,qz,qw (s, m), as cdik-track and
cdik-circumnavigation write it, poses in the scene frame.

Start as cdik-operator does: wait for the node's pose reader, publish the first sample until the first joint
command arrives (the node is starting), then play the trajectory on the wall clock. Each write is scheduled on an
absolute monotonic timeline (period 1 / rate); the sample is the one for the elapsed trajectory time, so a late
wake-up never slows the trajectory down.
"""
import argparse
import csv
import time

from common import StopFlag, log, participant, take_valid, ros_time_now, wait_matched, write_json
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from ros2_types import Header, JointState, Point, Pose, PoseStamped, Quaternion, sensor_data_qos


def read_trajectory(path, chain):
    samples = []
    with open(path, newline="") as handle:
        for row in csv.DictReader(handle):
            if row["chain"] != chain:
                continue
            samples.append((float(row["t"]), tuple(float(row[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw"))))
    if not samples:
        raise SystemExit(f"operator: no samples for chain '{chain}' in {path}")
    return samples


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--trajectory", required=True)
    parser.add_argument("--chain", default="arm")
    parser.add_argument("--topic", default="/{chain}/target_pose")
    parser.add_argument("--frame-id", default="world")
    parser.add_argument("--rate", type=float, default=125.0)
    parser.add_argument("--deadline", type=float, default=0.012, help="offered deadline, s")
    parser.add_argument("--duration", type=float, default=-1.0, help="s of trajectory (default: all)")
    parser.add_argument("--wait", type=float, default=30.0, help="s to wait for the node")
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    stop = StopFlag()
    samples = read_trajectory(args.trajectory, args.chain)
    end_t = samples[-1][0] if args.duration < 0 else min(args.duration, samples[-1][0])
    dp = participant(args.domain)
    topic = Topic(dp, "rt" + args.topic.replace("{chain}", args.chain), PoseStamped)
    writer = DataWriter(dp, topic, qos=sensor_data_qos(depth=1, deadline_s=args.deadline))
    commands = DataReader(dp, Topic(dp, "rt/cdik/joint_command", JointState), qos=sensor_data_qos())

    def pose(values):
        x, y, z, qx, qy, qz, qw = values
        return PoseStamped(header=Header(stamp=ros_time_now(), frame_id=args.frame_id),
                           pose=Pose(position=Point(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw)))

    summary = {"written": 0, "late_writes": 0, "max_lateness_ms": 0.0}
    if not wait_matched(writer, args.wait, stop):
        log("operator", "the node's pose reader did not match")
        write_json(args.summary_json, summary)
        return 1
    log("operator", "pose reader matched")
    period = 1.0 / args.rate
    # Hold the first pose until the node answers with a command.
    deadline = time.monotonic() + args.wait
    while not stop.stopped and not take_valid(commands, 16):
        if time.monotonic() > deadline:
            log("operator", "no joint command from the node")
            write_json(args.summary_json, summary)
            return 1
        writer.write(pose(samples[0][1]))
        summary["written"] += 1
        time.sleep(period)
    start = time.monotonic()
    summary["play_start_monotonic"] = start
    log("operator", f"playing {end_t:.3f} s of trajectory at {args.rate:g} Hz")
    cursor = 0
    tick = 0
    while not stop.stopped:
        scheduled = start + tick * period
        now = time.monotonic()
        if scheduled > now:
            time.sleep(scheduled - now)
            now = time.monotonic()
        lateness = now - scheduled
        if lateness > period:  # a host stall: skip to the next period boundary rather than write in a burst
            summary["late_writes"] += 1
            tick = int((now - start) / period) + 1
            continue
        summary["max_lateness_ms"] = max(summary["max_lateness_ms"], lateness * 1e3)
        t = now - start
        if t > end_t:
            break
        while cursor + 1 < len(samples) and samples[cursor + 1][0] <= t:
            cursor += 1
        writer.write(pose(samples[cursor][1]))
        summary["written"] += 1
        tick += 1
    summary["play_end_monotonic"] = time.monotonic()
    summary["offered_deadline_missed"] = writer.get_offered_deadline_missed_status().total_count
    log("operator", f"done: {summary}")
    write_json(args.summary_json, summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
