"""Status listener: cdik_msgs/Status on /cdik/status, one JSON line per status (flushed, so a test can watch it).

QoS: ROS 2's default (RELIABLE, VOLATILE) with a deeper history so no status of the 25 Hz stream is dropped
between takes; cdik's status writer (RELIABLE, TRANSIENT_LOCAL) matches it (qos/README.md).
"""
import argparse
import json
import time

from common import StopFlag, log, participant, take_valid
from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from ros2_types import STATUS_STATES, Status, default_qos


def row(status, now):
    chains = [{"chain": c.chain, "min_distance": c.min_distance, "closest_pair": c.closest_pair,
               "constraints_active": c.constraints_active, "target_valid": c.target_valid,
               "position_error_m": c.position_error_m} for c in status.chains]
    return {"monotonic": now, "state": STATUS_STATES.get(status.state, str(status.state)),
            "cycle_count": status.cycle_count, "overrun_count": status.overrun_count,
            "deadline_miss_count": status.deadline_miss_count,
            "command_deadline_miss_count": status.command_deadline_miss_count,
            "rejected_input_count": status.rejected_input_count,
            "last_rejected_input": status.last_rejected_input,
            "last_rejection_reason": status.last_rejection_reason, "map_version": status.map_version,
            "map_age_s": status.map_age_s, "map_stale": status.map_stale,
            "parameter_change": status.parameter_change, "hold_reason": status.hold_reason, "chains": chains}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--topic", default="/cdik/status")
    parser.add_argument("--out", required=True, help="JSON lines file")
    args = parser.parse_args()
    stop = StopFlag()
    dp = participant(args.domain)
    reader = DataReader(dp, Topic(dp, "rt" + args.topic, Status), qos=default_qos(100))
    waitset = WaitSet(dp)
    waitset.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    count = 0
    with open(args.out, "w") as out:
        while not stop.stopped:
            waitset.wait(duration(milliseconds=50))
            now = time.monotonic()
            for status in take_valid(reader, 64):
                out.write(json.dumps(row(status, now)) + "\n")
                count += 1
            out.flush()
    log("status", f"done: {count} statuses")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
