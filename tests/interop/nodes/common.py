"""What the Python ROS 2-style nodes share: the participant, stop signals, stamps, waiting, JSON output.

Each node is its own process with its own Cyclone DDS participant (as an rclpy process on rmw_cyclonedds is);
Cyclone's configuration comes from CYCLONEDDS_URI (interfaces, peers, multicast), as for any Cyclone process.
Times in the summaries are CLOCK_MONOTONIC seconds (time.monotonic()), the same clock in every process on the
host (and across network namespaces), so the test can line up what different nodes saw.
"""
import json
import signal
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.sub import InvalidSample  # noqa: E402

import ros2_types  # noqa: E402,F401  (re-exported for the nodes)


class StopFlag:
    """Set by SIGINT / SIGTERM: a node finishes its loop, writes its summary and exits 0."""

    def __init__(self):
        self.stopped = False
        signal.signal(signal.SIGINT, self._stop)
        signal.signal(signal.SIGTERM, self._stop)

    def _stop(self, *_):
        self.stopped = True


def participant(domain):
    return DomainParticipant(int(domain))


def ros_time_now():
    """builtin_interfaces/Time of CLOCK_REALTIME now (what rclpy's clock stamps)."""
    now_ns = time.time_ns()
    return ros2_types.Time(sec=now_ns // 1_000_000_000, nanosec=now_ns % 1_000_000_000)


def log(node, text):
    print(f"{node}: {text}", flush=True)


def wait_matched(endpoint, timeout_s, stop=None):
    """True once a writer (publication) or reader (subscription) has a matched peer."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if stop is not None and stop.stopped:
            return False
        status = (endpoint.get_publication_matched_status() if hasattr(endpoint, "get_publication_matched_status")
                  else endpoint.get_subscription_matched_status())
        if status.current_count > 0:
            return True
        time.sleep(0.005)
    return False


def take_valid(reader, n=64):
    """The data samples waiting in `reader` (not the instance-state notices, e.g. a writer that went away)."""
    return [sample for sample in reader.take(N=n) if not isinstance(sample, InvalidSample)]


def write_json(path, value):
    if path:
        Path(path).write_text(json.dumps(value, indent=1))
