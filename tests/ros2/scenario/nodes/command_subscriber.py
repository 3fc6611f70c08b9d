#!/usr/bin/env python3
"""rclpy command subscriber: sensor_msgs/JointState on /cdik/joint_command with ROS 2's default QoS (depth 10:
RELIABLE, VOLATILE, no deadline), as a robot driver or a plotting tool subscribes.

It records, per command, the receipt time (monotonic) and the node's own header.stamp (cdik stamps each command
with its cycle's wall time), so that the test can tell a gap the node made (stamps apart) from one of the delivery
(stamps in step, receipts apart), and the joint names / finiteness / motion. It also records the QoS the command
writer offers, as the ROS graph reports it. Listens until SIGUSR1 (or --duration s from the first command), writes
--summary-json (and with --csv every command's receipt time and positions, which the test measures afterwards
with cdik-measure), exits 0 (1: no command within --wait s).
"""
import argparse
import math
import signal
import time

from sensor_msgs.msg import JointState

import rclpy_support as rs

NAME = "cdik_command_subscriber"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--topic", default="/cdik/joint_command")
    parser.add_argument("--duration", type=float, default=120.0, help="at most this long from the first command, s")
    parser.add_argument("--wait", type=float, default=30.0, help="s to wait for the first command")
    parser.add_argument("--summary-json")
    parser.add_argument("--csv", help="receipt time (monotonic, s) and positions of every command")
    args = parser.parse_args()
    stop = []
    signal.signal(signal.SIGUSR1, lambda *_: stop.append(time.monotonic()))
    node, executor = rs.start(NAME)
    s = {"receipt_monotonic": [], "stamp_ns": [], "joint_names": [], "name_changes": 0, "non_finite": 0,
         "max_abs_velocity": 0.0}
    positions = []  # per command, written at the end

    def on_command(command):
        s["receipt_monotonic"].append(time.monotonic())
        s["stamp_ns"].append(command.header.stamp.sec * 1_000_000_000 + command.header.stamp.nanosec)
        names = list(command.name)
        if not s["joint_names"]:
            s["joint_names"] = names
        s["name_changes"] += names != s["joint_names"]
        values = list(command.position) + list(command.velocity)
        if len(values) != 2 * len(names) or not all(map(math.isfinite, values)):
            s["non_finite"] += 1
        elif command.velocity:
            s["max_abs_velocity"] = max(s["max_abs_velocity"], max(map(abs, command.velocity)))
        if args.csv and len(command.position) == len(names):
            positions.append((s["receipt_monotonic"][-1], list(command.position)))

    subscription = node.create_subscription(JointState, args.topic, on_command, 10)
    s["requested"] = {"reliability": subscription.qos_profile.reliability.name,
                      "durability": subscription.qos_profile.durability.name,
                      "depth": subscription.qos_profile.depth}
    code = 1
    try:
        if rs.spin_until(executor, lambda: s["receipt_monotonic"], args.wait):
            rs.say(NAME, "first command received")
            first = s["receipt_monotonic"][0]
            rs.spin_until(executor, lambda: stop or time.monotonic() - first >= args.duration, args.duration + 5)
            # After listening, not before: the graph query runs on the spinning thread, and one took 334 ms on
            # Jazzy while the depth-10 history overflowed (30 commands dropped by the subscriber itself).
            s["command_writers"] = rs.graph_qos(node, args.topic)
            code = 0
        else:
            rs.say(NAME, "no command received")
    except rs.STOPPED:
        pass
    s["cpu_s"] = time.process_time()  # the whole process, every thread: a busy subscriber shows here
    rs.say(NAME, f"done: {len(s['stamp_ns'])} commands")
    rs.write_json(args.summary_json, s)
    if args.csv:
        with open(args.csv, "w") as out:
            out.write(",".join(["t"] + s["joint_names"]) + "\n")
            out.writelines(f"{t:.6f}," + ",".join(repr(q) for q in row) + "\n" for t, row in positions)
    rs.finish(node)
    return code


if __name__ == "__main__":
    raise SystemExit(main())
