#!/usr/bin/env python3
"""rclpy operator: geometry_msgs/PoseStamped on /arm/target_pose at 125 Hz from a trajectory file, first with
ROS 2's default QoS, then with its sensor-data QoS.

Two publishers on the one topic: `create_publisher(PoseStamped, topic, 10)` (RELIABLE, VOLATILE, KEEP_LAST 10, no
deadline) and `create_publisher(..., qos_profile_sensor_data)` (BEST_EFFORT, KEEP_LAST 5, no deadline). The poses
of trajectory time < --switch-at go out on the first, the rest on the second, so one run drives cdik_node with each
profile in turn without a gap between them. Stamps: the node's clock (wall time), as any rclpy publisher stamps.

Start-up as a teleoperation front end does: wait until both publishers match the node's pose reader, send the
first pose until a joint command comes back, then play on an absolute monotonic schedule (a late wake-up skips to
the next period instead of writing a burst). The trajectory CSV is cdik-circumnavigation's: t,chain,x,y,z,qx,qy,qz,qw.
"""
import argparse
import csv
import math
import time

import rclpy
from geometry_msgs.msg import PoseStamped
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState

import rclpy_support as rs

NAME = "cdik_operator"


def trajectory(path, chain):
    with open(path, newline="") as handle:
        rows = [r for r in csv.DictReader(handle) if r["chain"] == chain]
    if not rows:
        raise SystemExit(f"{NAME}: no samples of chain '{chain}' in {path}")
    return [(float(r["t"]), [float(r[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw")]) for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trajectory", required=True)
    parser.add_argument("--chain", default="arm")
    parser.add_argument("--topic", default="/arm/target_pose")
    parser.add_argument("--frame-id", default="world")
    parser.add_argument("--rate", type=float, default=125.0)
    parser.add_argument("--duration", type=float, required=True, help="s of trajectory to play")
    parser.add_argument("--switch-at", type=float, required=True,
                        help="s of trajectory from which the sensor-data publisher takes over")
    parser.add_argument("--wait", type=float, default=30.0)
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    samples = trajectory(args.trajectory, args.chain)
    node, executor = rs.start(NAME)
    publishers = {"default": node.create_publisher(PoseStamped, args.topic, 10),
                  "sensor_data": node.create_publisher(PoseStamped, args.topic, qos_profile_sensor_data)}
    commands = []
    node.create_subscription(JointState, "/cdik/joint_command", lambda m: commands.append(1), qos_profile_sensor_data)
    summary = {"written": {k: 0 for k in publishers}, "late_writes": 0, "max_lateness_ms": 0.0,
               "max_publish_ms": 0.0, "stalls": []}
    clock = node.get_clock()

    def send(which, values):
        message = PoseStamped()
        message.header.stamp = clock.now().to_msg()
        message.header.frame_id = args.frame_id
        p, o = message.pose.position, message.pose.orientation
        p.x, p.y, p.z, o.x, o.y, o.z, o.w = values
        before = time.monotonic()
        publishers[which].publish(message)
        summary["max_publish_ms"] = max(summary["max_publish_ms"], (time.monotonic() - before) * 1e3)
        summary["written"][which] += 1

    try:
        if not rs.spin_until(executor, lambda: all(rs.matched(p) for p in publishers.values()), args.wait):
            rs.say(NAME, f"the node's pose reader did not match both publishers: "
                         f"{ {k: rs.matched(p) for k, p in publishers.items()} }")
            return 1
        summary["pose_readers"] = rs.graph_qos(node, args.topic, publishers=False)
        rs.say(NAME, f"both publishers matched; readers {summary['pose_readers']}")
        period = 1.0 / args.rate
        give_up = time.monotonic() + args.wait
        while not commands:  # hold the first pose until the node answers
            if time.monotonic() > give_up:
                rs.say(NAME, "no joint command from the node")
                return 1
            send("default", samples[0][1])
            executor.spin_once(timeout_sec=period)
        start = time.monotonic()
        summary["play_start_monotonic"] = start
        rs.say(NAME, f"playing {args.duration:g} s at {args.rate:g} Hz, sensor-data QoS from {args.switch_at:g} s")
        cursor, due = 0, start
        while rclpy.ok():
            pause = due - time.monotonic()
            if pause > 0:
                time.sleep(pause)
            now = time.monotonic()
            late, due = now - due, due + period
            if late > period:  # stalled: no burst of writes, go on from the next period boundary
                summary["late_writes"] += 1
                summary["stalls"].append({"at_s": round(now - start - late, 3), "late_ms": round(late * 1e3, 1)})
                due = start + period * math.ceil((now - start) / period)
                continue
            summary["max_lateness_ms"] = max(summary["max_lateness_ms"], late * 1e3)
            t = now - start
            if t > args.duration:
                break
            while cursor + 1 < len(samples) and samples[cursor + 1][0] <= t:
                cursor += 1
            which = "default" if t < args.switch_at else "sensor_data"
            if which == "sensor_data" and "switch_monotonic" not in summary:
                summary["switch_monotonic"] = now
            send(which, samples[cursor][1])
        summary["play_end_monotonic"] = time.monotonic()
        summary["cpu_s"] = time.process_time()
        rs.say(NAME, f"done: {summary['written']}, {summary['late_writes']} late")
        return 0
    except rs.STOPPED:
        return 1
    finally:
        rs.write_json(args.summary_json, summary)
        rs.finish(node)


if __name__ == "__main__":
    raise SystemExit(main())
