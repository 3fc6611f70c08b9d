#!/usr/bin/env python3
"""rclpy talker for the harness tests: std_msgs/String "<text> <n>" on a topic at a rate, until SIGINT or a time.

usage: talker.py TOPIC [--rate HZ] [--seconds S] [--text T]
Runs under Debian's /usr/bin/python3 with a ROS 2 tree sourced (ros2_support.Ros2Env.python).
"""
import argparse
import time

import rclpy
from rclpy.node import Node
from rclpy.utilities import get_rmw_implementation_identifier
from std_msgs.msg import String


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("topic")
    parser.add_argument("--rate", type=float, default=20.0)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--text", default="hello")
    args = parser.parse_args()
    rclpy.init()
    node = Node("harness_talker")
    publisher = node.create_publisher(String, args.topic, 10)
    count = 0

    def tick():
        nonlocal count
        publisher.publish(String(data=f"{args.text} {count}"))
        count += 1

    node.create_timer(1.0 / args.rate, tick)
    # The test reads this line to know the node is up and which RMW it really got.
    print(f"talker up: rmw {get_rmw_implementation_identifier()} topic {args.topic}", flush=True)
    end = time.monotonic() + args.seconds
    try:
        while rclpy.ok() and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
    except KeyboardInterrupt:  # SIGINT from the test: a normal end
        pass
    print(f"talker published {count}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
