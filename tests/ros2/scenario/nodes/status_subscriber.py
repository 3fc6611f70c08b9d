#!/usr/bin/env python3
"""rclpy status subscriber: cdik_msgs/msg/Status on /cdik/status (the cdik_msgs ROS 2 package built on the tree,
sourced as an overlay), one JSON line per status with its receipt time, flushed as it comes so the test can
watch it (map in use, parameter changes adopted).

QoS: ROS 2's default profile with a deeper history (RELIABLE, VOLATILE, KEEP_LAST 100) so that no status of the
25 Hz stream is dropped between two takes; cdik's status writer (RELIABLE, TRANSIENT_LOCAL) matches it.
"""
import argparse
import json
import time

from cdik_msgs.msg import Status
from rosidl_runtime_py.convert import message_to_ordereddict

import rclpy_support as rs

NAME = "cdik_status_subscriber"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--topic", default="/cdik/status")
    parser.add_argument("--out", required=True, help="JSON lines file")
    args = parser.parse_args()
    node, executor = rs.start(NAME)
    with open(args.out, "w") as out:
        def on_status(status):
            line = message_to_ordereddict(status)
            line["monotonic"] = time.monotonic()
            out.write(json.dumps(line) + "\n")
            out.flush()

        node.create_subscription(Status, args.topic, on_status, 100)
        try:
            while True:
                executor.spin_once(timeout_sec=0.1)
        except rs.STOPPED:
            pass
    rs.finish(node)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
