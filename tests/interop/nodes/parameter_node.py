"""Parameter node: changes cdik's parameters from another DDS vendor and listens to /parameter_events.

Two ways, both as a ROS 2 peer on Cyclone DDS can (../shared/NOTES-ros2-wire.md):
- the parameter topic: an rcl_interfaces/Parameter on /cdik/parameter_updates, the outcome on
  /cdik/parameter_update_results (matched by this writer's GUID and the sample's sequence number);
- the service topics rq/cdik/set_parametersRequest / rr/cdik/set_parametersReply as an rmw_cyclonedds client:
  the request header {guid, seq} in front of the request, and the reply taken only when it echoes that header
  (ros2_types.ServiceClient; cdik reads and answers this layout for every Cyclone DDS writer).
QoS: ROS 2's defaults (RELIABLE, VOLATILE; services KEEP_LAST 10, parameter events KEEP_LAST 1000).

Commands on stdin, one a line: `topic NAME VALUE` or `service NAME VALUE` (a double). Each prints
`done <way> NAME <accepted|rejected> ...`. Stdin closed or SIGTERM: the summary (every change with its
monotonic time and outcome, every parameter event received) is written and the node exits.
"""
import argparse
import queue
import sys
import threading
import time

from common import StopFlag, log, participant, take_valid, wait_matched, write_json
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from ros2_types import (Parameter, ParameterEvent, ParameterUpdateResult, ServiceClient,
                        SetParametersRequestWithHeader, SetParametersResponseWithHeader, default_qos,
                        double_parameter, parameter_events_qos)

REPLY_TIMEOUT_S = 10.0


def value_text(value):
    return {1: value.bool_value, 2: value.integer_value, 3: value.double_value, 4: value.string_value}.get(
        value.type, f"type {value.type}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--node", default="/cdik", help="the parameter server's fully qualified name")
    parser.add_argument("--wait", type=float, default=30.0)
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    stop = StopFlag()
    prefix = args.node.strip("/")
    dp = participant(args.domain)
    events = DataReader(dp, Topic(dp, "rt/parameter_events", ParameterEvent), qos=parameter_events_qos())
    updates = DataWriter(dp, Topic(dp, f"rt/{prefix}/parameter_updates", Parameter), qos=default_qos(10))
    results = DataReader(dp, Topic(dp, f"rt/{prefix}/parameter_update_results", ParameterUpdateResult),
                         qos=default_qos(100))
    set_client = ServiceClient(dp, args.node, "set_parameters", SetParametersRequestWithHeader,
                               SetParametersResponseWithHeader)
    summary = {"events": [], "changes": []}

    def record_events():
        for event in take_valid(events, 64):
            summary["events"].append({
                "monotonic": time.monotonic(), "node": event.node,
                "new": {p.name: value_text(p.value) for p in event.new_parameters},
                "changed": {p.name: value_text(p.value) for p in event.changed_parameters},
                "deleted": [p.name for p in event.deleted_parameters]})

    lines = queue.Queue()

    def read_stdin():
        for line in sys.stdin:
            lines.put(line.strip())
        lines.put(None)

    threading.Thread(target=read_stdin, daemon=True).start()
    endpoints = {"parameter_events": events, "parameter_updates": updates, "parameter_update_results": results,
                 "set_parametersRequest": set_client.writer, "set_parametersReply": set_client.reader}
    for name, endpoint in endpoints.items():
        if not wait_matched(endpoint, args.wait, stop):
            log("parameters", f"{name} did not match the node")
            write_json(args.summary_json, summary)
            return 1
    log("parameters", "ready")

    def await_sample(reader, accept):
        deadline = time.monotonic() + REPLY_TIMEOUT_S
        while time.monotonic() < deadline and not stop.stopped:
            for sample in take_valid(reader, 16):
                if accept(sample):
                    return sample
            record_events()
            time.sleep(0.002)
        return None

    while not stop.stopped:
        record_events()
        try:
            line = lines.get(timeout=0.01)
        except queue.Empty:
            continue
        if line is None:
            break
        if not line:
            continue
        way, name, text = line.split()
        change = {"way": way, "name": name, "value": float(text), "monotonic": time.monotonic()}
        if way == "topic":
            updates.write(double_parameter(name, float(text)))
            change["sequence_number"] = sum(1 for c in summary["changes"] if c["way"] == "topic") + 1
            result = await_sample(results, lambda r: bytes(r.request_writer_guid) == updates.guid.bytes
                                  and r.request_sequence_number == change["sequence_number"])
            change["accepted"] = bool(result and result.successful)
            change["reason"] = result.reason if result else "no result on the results topic"
            change["value_after"] = result.value.double_value if result else None
        elif way == "service":
            refused_before = len(set_client.not_taken)
            seq = set_client.send(parameters=[double_parameter(name, float(text))])
            response = set_client.take_reply(seq, REPLY_TIMEOUT_S, idle=record_events)
            change["request_header"] = [set_client.guid, seq]
            change["reply_header"] = [response.guid, response.seq] if response else None
            change["accepted"] = bool(response and len(response.results) == 1 and response.results[0].successful)
            change["reason"] = response.results[0].reason if response else "no reply with this request's header"
            # Replies on the reply topic that carried another header while this one waited: none is expected,
            # this node being the service's only client.
            change["replies_refused"] = len(set_client.not_taken) - refused_before
        else:
            raise SystemExit(f"parameters: unknown way '{way}' (topic | service)")
        change["done_monotonic"] = time.monotonic()
        summary["changes"].append(change)
        log("parameters", f"done {way} {name} {'accepted' if change['accepted'] else 'rejected'} {change['reason']}")
    deadline = time.monotonic() + 0.5  # the last change's event may still be on its way
    while time.monotonic() < deadline:
        record_events()
        time.sleep(0.01)
    write_json(args.summary_json, summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
