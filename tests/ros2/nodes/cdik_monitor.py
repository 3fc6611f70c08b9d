#!/usr/bin/env python3
"""rclpy subscriber for the cdik CLI tests: /cdik/joint_command and (optionally) /cdik/status with DEFAULT QoS
(`create_subscription(T, topic, cb, 10)`: RELIABLE, VOLATILE, KEEP_LAST 10), what a plain rclpy node uses.

usage: cdik_monitor.py [--status] [--every S]
Prints one JSON line per status received ({"kind": "status", ...}: the fields the tests check) and, every S
seconds, one summary of the commands ({"kind": "commands", "count": ..., "t": ..., "names", "position"}), with
time.monotonic() stamps taken on receipt, so the test computes rates from the counts. --status needs the
cdik_msgs package (an overlay on the tree); without it only commands are watched.
"""
import argparse
import json
import time

import rclpy
from rclpy.node import Node
from rclpy.utilities import get_rmw_implementation_identifier
from sensor_msgs.msg import JointState

STATUS_FIELDS = ("state", "cycle_count", "deadline_miss_count", "rejected_input_count", "last_rejected_input",
                 "last_rejection_reason", "hold_reason", "parameter_change", "parameter_received_cycle",
                 "parameter_adopted_cycle", "parameter_adoption_delay_us", "step_status", "command_deadline_miss_count",
                 "overrun_count")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--status", action="store_true")
    parser.add_argument("--every", type=float, default=0.25)
    args = parser.parse_args()
    rclpy.init()
    node = Node("cdik_test_monitor")
    commands = {"count": 0, "names": [], "position": []}

    def on_command(message):
        commands["count"] += 1
        commands["names"], commands["position"] = list(message.name), list(message.position)

    def on_status(message):
        fields = {name: getattr(message, name) for name in STATUS_FIELDS}
        print(json.dumps({"kind": "status", "t": time.monotonic(), **fields}), flush=True)

    node.create_subscription(JointState, "/cdik/joint_command", on_command, 10)
    if args.status:
        from cdik_msgs.msg import Status  # the overlay's package: imported only when asked for
        node.create_subscription(Status, "/cdik/status", on_status, 10)
    print(f"monitor up: rmw {get_rmw_implementation_identifier()} status {args.status}", flush=True)
    next_summary = time.monotonic()
    try:
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.02)
            now = time.monotonic()
            if now >= next_summary:
                print(json.dumps({"kind": "commands", "t": now, **commands}), flush=True)
                next_summary = now + args.every
    except KeyboardInterrupt:  # SIGINT from the test: a normal end
        pass
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
