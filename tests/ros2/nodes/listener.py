#!/usr/bin/env python3
"""rclpy listener for the harness tests: waits for N std_msgs/String messages on a topic, prints each, exits 0;
exits 1 when they have not all arrived within the timeout.

usage: listener.py TOPIC [--count N] [--timeout S]
"""
import argparse
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.utilities import get_rmw_implementation_identifier
from std_msgs.msg import String


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("topic")
    parser.add_argument("--count", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=20.0)
    args = parser.parse_args()
    rclpy.init()
    node = Node("harness_listener")
    received = []

    def on_message(message):
        received.append(message.data)
        print(f"heard: {message.data}", flush=True)

    node.create_subscription(String, args.topic, on_message, 10)
    print(f"listener up: rmw {get_rmw_implementation_identifier()} topic {args.topic}", flush=True)
    end = time.monotonic() + args.timeout
    try:
        while rclpy.ok() and len(received) < args.count and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    ok = len(received) >= args.count
    print(f"listener received {len(received)}: {'OK' if ok else 'TIMEOUT'}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
