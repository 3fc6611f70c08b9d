"""Witness node: what a plain ROS 2-style subscriber receives on cdik's topics, one JSON line per message.

The recorder's tests compare a recording with this: the witness decodes with tests/interop/ros2_types.py (types
written from the ROS message definitions, not from idl/), the recording is read with mcap-ros2-support, so the
two sides share no code. Each line: topic, receipt time (ns, CLOCK_REALTIME) and every field of the message.
"""
import argparse
import json
import time

import recorder_support  # noqa: F401  (sys.path: tests/interop and its nodes)
from common import StopFlag, log, participant, take_valid
from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from recorder_support import plain
from ros2_types import (JointState, Octomap, ParameterEvent, PoseStamped, Status, default_qos, latched_qos,
                        parameter_events_qos, sensor_data_qos)

# ROS topic -> (type, QoS a subscriber of it asks for: what cdik's writers and the peers offer, qos/README.md).
TOPICS = {
    "/arm/target_pose": (PoseStamped, lambda: sensor_data_qos(depth=200)),
    "/cdik/joint_command": (JointState, lambda: default_qos(200)),
    "/cdik/status": (Status, lambda: default_qos(200)),
    "/octomap_binary": (Octomap, lambda: latched_qos()),
    "/parameter_events": (ParameterEvent, lambda: parameter_events_qos()),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--out", required=True, help="JSON lines file")
    parser.add_argument("--topic", action="append", help="only these topics (default: all of TOPICS)")
    args = parser.parse_args()
    stop = StopFlag()
    dp = participant(args.domain)
    waitset = WaitSet(dp)
    readers = {}
    for name in args.topic or TOPICS:
        message_type, qos = TOPICS[name]
        readers[name] = DataReader(dp, Topic(dp, "rt" + name, message_type), qos=qos())
        waitset.attach(ReadCondition(readers[name], SampleState.Any | ViewState.Any | InstanceState.Any))
    log("witness", f"listening on {', '.join(readers)}")
    counts = {name: 0 for name in readers}
    with open(args.out, "w") as out:
        while not stop.stopped:
            waitset.wait(duration(milliseconds=50))
            for name, reader in readers.items():
                while True:
                    batch = take_valid(reader, 256)
                    if not batch:
                        break
                    now = time.time_ns()
                    for sample in batch:
                        out.write(json.dumps({"topic": name, "received_ns": now, "values": plain(sample)}) + "\n")
                        counts[name] += 1
            out.flush()
    log("witness", f"done: {counts}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
