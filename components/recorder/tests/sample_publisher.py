"""Sample publisher for the replay test: a few seconds of cdik-like traffic with known values.

/arm/target_pose at 125 Hz (BEST_EFFORT, 12 ms deadline, as the operator), /cdik/status at 25 Hz (RELIABLE,
TRANSIENT_LOCAL, as cdik's status writer), /octomap_binary once (latched, as octomap_server). It waits until
every writer has a matched reader (the recorder's), publishes for --duration s, then exits.
"""
import argparse
import time

import recorder_support  # noqa: F401  (sys.path)
from common import log, participant, ros_time_now, wait_matched
from cyclonedds.pub import DataWriter
from cyclonedds.topic import Topic
from ros2_types import (ChainStatus, Header, Octomap, Point, Pose, PoseStamped, Status, latched_qos,
                        sensor_data_qos)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--duration", type=float, default=4.0)
    args = parser.parse_args()
    dp = participant(args.domain)
    poses = DataWriter(dp, Topic(dp, "rt/arm/target_pose", PoseStamped), qos=sensor_data_qos(1, 0.012))
    status = DataWriter(dp, Topic(dp, "rt/cdik/status", Status), qos=latched_qos())
    octomap = DataWriter(dp, Topic(dp, "rt/octomap_binary", Octomap), qos=latched_qos())
    for writer in (poses, status, octomap):
        if not wait_matched(writer, 30):
            log("publisher", "no reader matched")
            return 1
    octomap.write(Octomap(header=Header(stamp=ros_time_now(), frame_id="world"), id="OcTree", resolution=0.02,
                          data=[i % 256 - 128 for i in range(1000)]))
    start, tick = time.monotonic(), 0
    while tick * 0.008 < args.duration:
        time.sleep(max(0.0, start + tick * 0.008 - time.monotonic()))
        poses.write(PoseStamped(header=Header(stamp=ros_time_now(), frame_id="world"),
                                pose=Pose(position=Point(x=0.001 * tick, y=-0.5, z=0.25))))
        if tick % 5 == 0:
            status.write(Status(header=Header(stamp=ros_time_now()), state=1, cycle_count=tick,
                                chains=[ChainStatus(chain="arm", min_distance=0.01 + 1e-6 * tick)], step_status="ok"))
        tick += 1
    status.wait_for_acks(int(2e9))
    log("publisher", f"done: {tick} poses")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
