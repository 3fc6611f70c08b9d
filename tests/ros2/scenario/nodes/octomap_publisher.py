#!/usr/bin/env python3
"""rclpy octomap publisher: octomap_msgs/Octomap on /octomap_binary as octomap_server publishes its binary map.

octomap_msgs' binaryMapToMsg fills `binary = true`, `id = tree.getTreeType()` ("OcTree"), `resolution` and
`data` = the bytes of writeBinaryData(), i.e. a .bt file without its text header; the test strips that header
(tests/interop/nodes/obstacle_node.py: read_bt) and hands the bytes over as --data. QoS as octomap_server's
latched map topics: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1. With --rate the map goes out again at that rate with a
new stamp, as a mapping server republishes while it maps (cdik's default obstacle_timeout, 1 s, counts a map older
than that as stale).
"""
import argparse
import array
import time
from pathlib import Path

import rclpy
from octomap_msgs.msg import Octomap
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

import rclpy_support as rs

NAME = "cdik_octomap_publisher"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True, help="the tree's binary data (a .bt file without its header)")
    parser.add_argument("--id", default="OcTree")
    parser.add_argument("--resolution", type=float, required=True)
    parser.add_argument("--topic", default="/octomap_binary")
    parser.add_argument("--frame-id", default="world")
    parser.add_argument("--rate", type=float, default=0.0, help="republish at this rate, Hz (0: once)")
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    node, executor = rs.start(NAME)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    publisher = node.create_publisher(Octomap, args.topic, latched)
    message = Octomap(binary=True, id=args.id, resolution=args.resolution)
    message.header.frame_id = args.frame_id
    message.data = array.array("b", Path(args.data).read_bytes())
    summary = {"id": args.id, "resolution": args.resolution, "bytes": len(message.data), "write_monotonic": []}
    try:
        while True:
            message.header.stamp = node.get_clock().now().to_msg()
            publisher.publish(message)
            summary["write_monotonic"].append(time.monotonic())
            if len(summary["write_monotonic"]) == 1:
                rs.say(NAME, f"published {args.id} at {args.resolution:g} m, {len(message.data)} bytes")
            summary["readers"] = rs.graph_qos(node, args.topic, publishers=False)
            rs.write_json(args.summary_json, summary)
            period = 1.0 / args.rate if args.rate > 0 else 3600.0
            next_write = time.monotonic() + period
            rs.spin_until(executor, lambda: time.monotonic() >= next_write, period + 1.0, step=0.05)
            if not rclpy.ok():
                break
    except rs.STOPPED:
        pass
    rs.write_json(args.summary_json, summary)
    rs.finish(node)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
