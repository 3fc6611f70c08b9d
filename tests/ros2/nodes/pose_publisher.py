#!/usr/bin/env python3
"""rclpy operator for the cdik CLI tests: geometry_msgs/PoseStamped on a topic at a rate, around one pose.

usage: pose_publisher.py TOPIC X Y Z QX QY QZ QW [--qos default|deadline] [--rate HZ] [--amplitude M]
                         [--frame-id F] [--seconds S]
--qos default: `create_publisher(PoseStamped, topic, 10)`, ROS 2's default profile (RELIABLE, VOLATILE, KEEP_LAST 10,
  no deadline), what a plain rclpy node uses. --qos deadline: the same plus an offered 12 ms deadline (a QoSProfile
  with deadline), which cdik's deadline pose reader monitors.
The position moves on a small circle (radius --amplitude, one turn in 4 s) about the given pose, so that the
node's joint commands change while it tracks. Stamps are the node's clock (wall time), as rclpy stamps.
Writes follow an absolute monotonic schedule (a late wake-up never bunches writes). Runs until killed or --seconds.
"""
import argparse
import math
import time

import rclpy
from geometry_msgs.msg import PoseStamped
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.utilities import get_rmw_implementation_identifier


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("topic")
    parser.add_argument("pose", nargs=7, type=float, metavar="X Y Z QX QY QZ QW")
    parser.add_argument("--qos", choices=("default", "deadline"), default="default")
    parser.add_argument("--rate", type=float, default=125.0)
    parser.add_argument("--amplitude", type=float, default=0.02)
    parser.add_argument("--frame-id", default="world")
    parser.add_argument("--seconds", type=float, default=120.0)
    args = parser.parse_args()
    rclpy.init()
    node = Node("cdik_test_operator")
    if args.qos == "default":
        publisher = node.create_publisher(PoseStamped, args.topic, 10)
    else:
        publisher = node.create_publisher(
            PoseStamped, args.topic, QoSProfile(depth=10, deadline=Duration(seconds=0, nanoseconds=12_000_000)))
    x, y, z, qx, qy, qz, qw = args.pose
    message = PoseStamped()
    message.header.frame_id = args.frame_id
    message.pose.orientation.x, message.pose.orientation.y = qx, qy
    message.pose.orientation.z, message.pose.orientation.w = qz, qw
    # The test waits for this line: the node is up, on the RMW it really loaded.
    print(f"pose publisher up: rmw {get_rmw_implementation_identifier()} qos {args.qos} topic {args.topic}",
          flush=True)
    period = 1.0 / args.rate
    start = time.monotonic()
    count = 0
    try:
        while rclpy.ok() and time.monotonic() - start < args.seconds:
            scheduled = start + count * period
            delay = scheduled - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            phase = 2.0 * math.pi * (time.monotonic() - start) / 4.0
            message.pose.position.x = x + args.amplitude * math.cos(phase) - args.amplitude
            message.pose.position.y = y + args.amplitude * math.sin(phase)
            message.pose.position.z = z
            message.header.stamp = node.get_clock().now().to_msg()
            publisher.publish(message)
            count += 1
    except KeyboardInterrupt:  # SIGINT from the test: a normal end
        pass
    print(f"pose publisher published {count}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
