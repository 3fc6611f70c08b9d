"""What the scenario's rclpy nodes share: start-up (one node per process, its RMW printed), spinning until a
condition, and JSON summaries.

These run on Debian's /usr/bin/python3 with a ROS 2 tree sourced (ros2_support.Ros2Env), not in the project's
venv. Times are CLOCK_MONOTONIC seconds (time.monotonic()), one clock for every process of the machine, network
namespaces included, so the test can line up what the nodes and cdik_node's timing log saw.
"""
import json
import time
from pathlib import Path

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.utilities import get_rmw_implementation_identifier

# What ends a spin: SIGINT (rclpy's handler shuts the context down) or SIGTERM.
STOPPED = (KeyboardInterrupt, ExternalShutdownException)


def start(name):
    """rclpy initialised, one node `name` and an executor for it; prints `<name> up: rmw <identifier>`, the RMW
    really loaded (proof that RMW_IMPLEMENTATION reached the process)."""
    rclpy.init()
    node = rclpy.create_node(name)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    say(name, f"up: rmw {get_rmw_implementation_identifier()}")
    return node, executor


def say(name, text):
    print(f"{name}: {text}", flush=True)


def spin_until(executor, condition, timeout, step=0.01):
    """Spins until condition() is true (returns True) or `timeout` s pass (False)."""
    deadline = time.monotonic() + timeout
    while rclpy.ok() and not condition():
        if time.monotonic() > deadline:
            return False
        executor.spin_once(timeout_sec=step)
    return bool(condition())


def matched(endpoint):
    """Matched peers of a publisher (subscriptions) or of a subscription (publishers)."""
    return endpoint.get_subscription_count() if hasattr(endpoint, "get_subscription_count") \
        else endpoint.get_publisher_count()


def graph_qos(node, topic, publishers=True):
    """The QoS each remote endpoint of `topic` offers (publishers) or requests, as the ROS graph reports it."""
    infos = node.get_publishers_info_by_topic(topic) if publishers else node.get_subscriptions_info_by_topic(topic)
    return [{"node": f"{i.node_namespace.rstrip('/')}/{i.node_name}", "reliability": i.qos_profile.reliability.name,
             "durability": i.qos_profile.durability.name, "depth": i.qos_profile.depth,
             "deadline_ns": i.qos_profile.deadline.nanoseconds} for i in infos]


def write_json(path, value):
    if path:
        tmp = Path(str(path) + ".tmp")
        tmp.write_text(json.dumps(value, indent=1))
        tmp.replace(path)  # a reader never sees half a summary


def finish(node):
    node.destroy_node()
    rclpy.try_shutdown()
