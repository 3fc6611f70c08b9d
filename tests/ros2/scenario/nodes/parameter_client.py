#!/usr/bin/env python3
"""rclpy parameter client of /cdik: sets `clearance` on request and records /parameter_events.

The client is rclpy's own: rclpy.parameter_client.AsyncParameterClient where the distro has it (Iron and later:
Jazzy), else (Humble has no parameter_client module) a plain rclpy client of rcl_interfaces/srv/SetParameters on
/cdik/set_parameters, which is what AsyncParameterClient wraps. After each set it reads the value back
(AsyncParameterClient.get_parameters / rcl_interfaces/srv/GetParameters).

The values to set are given up front (--values); each SIGUSR1 sets the next one, so the test decides when.
Prints `ready: <way>` once the services are there, `done clearance <value> <accepted|rejected>` after each set.
The summary (--summary-json) is rewritten after each set and each event: every set with its monotonic send and
reply times, the reply, the read-back value; every ParameterEvent of /cdik.
"""
import argparse
import signal
import time

from rcl_interfaces.msg import ParameterEvent
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.qos import qos_profile_parameter_events

import rclpy_support as rs

NAME = "cdik_parameter_client"

try:
    from rclpy.parameter_client import AsyncParameterClient
except ImportError:  # Humble
    AsyncParameterClient = None


class ServiceClients:
    """The two calls the test needs, the way AsyncParameterClient makes them (Humble has no such class)."""

    def __init__(self, node, remote):
        self.set_client = node.create_client(SetParameters, f"{remote}/set_parameters")
        self.get_client = node.create_client(GetParameters, f"{remote}/get_parameters")

    def wait_for_services(self, timeout_sec):
        return all(c.wait_for_service(timeout_sec=timeout_sec) for c in (self.set_client, self.get_client))

    def set_parameters(self, parameters):
        return self.set_client.call_async(SetParameters.Request(parameters=[p.to_parameter_msg() for p in parameters]))

    def get_parameters(self, names):
        return self.get_client.call_async(GetParameters.Request(names=names))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--node", default="/cdik")
    parser.add_argument("--name", default="clearance")
    parser.add_argument("--values", required=True, help="comma-separated doubles, one per SIGUSR1")
    parser.add_argument("--wait", type=float, default=30.0)
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    values = [float(v) for v in args.values.split(",")]
    requested = []
    signal.signal(signal.SIGUSR1, lambda *_: requested.append(time.monotonic()))
    node, executor = rs.start(NAME)
    way = "AsyncParameterClient" if AsyncParameterClient else "rclpy SetParameters client"
    client = AsyncParameterClient(node, args.node) if AsyncParameterClient else ServiceClients(node, args.node)
    summary = {"way": way, "sets": [], "events": []}

    def on_event(event):
        if event.node != args.node:
            return
        summary["events"].append({
            "monotonic": time.monotonic(), "node": event.node,
            "new": {p.name: parameter_value_to_python(p.value) for p in event.new_parameters},
            "changed": {p.name: parameter_value_to_python(p.value) for p in event.changed_parameters}})
        rs.write_json(args.summary_json, summary)

    node.create_subscription(ParameterEvent, "/parameter_events", on_event, qos_profile_parameter_events)
    try:
        if not client.wait_for_services(timeout_sec=args.wait):
            rs.say(NAME, f"the parameter services of {args.node} did not appear")
            return 1
        rs.say(NAME, f"ready: {way}")
        rs.write_json(args.summary_json, summary)
        while values:
            executor.spin_once(timeout_sec=0.01)
            if not requested:
                continue
            requested.pop(0)
            value = values.pop(0)
            entry = {"value": value, "requested_monotonic": time.monotonic()}
            future = client.set_parameters([Parameter(args.name, Parameter.Type.DOUBLE, value)])
            rs.spin_until(executor, future.done, args.wait, step=0.001)
            entry["reply_monotonic"] = time.monotonic()
            result = future.result().results[0] if future.done() else None
            entry["successful"] = bool(result and result.successful)
            entry["reason"] = result.reason if result else "no reply"
            read = client.get_parameters([args.name])
            rs.spin_until(executor, read.done, args.wait)
            entry["read_back"] = parameter_value_to_python(read.result().values[0]) if read.done() else None
            summary["sets"].append(entry)
            rs.write_json(args.summary_json, summary)
            rs.say(NAME, f"done {args.name} {value} {'accepted' if entry['successful'] else 'rejected'}: {entry}")
        while True:  # the events of the last change may still come
            executor.spin_once(timeout_sec=0.1)
    except rs.STOPPED:
        pass
    finally:
        rs.write_json(args.summary_json, summary)
        rs.finish(node)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
