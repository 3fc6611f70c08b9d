"""Obstacle node: octomap_msgs/Octomap on /octomap_binary, as octomap_server publishes its binary map.

octomap_msgs' binaryMapToMsg: `binary = true`, `id = tree.getTreeType()` ("OcTree"), `resolution`, and `data` =
the bytes of `writeBinaryData()`, i.e. an OctoMap .bt file without its text header. This node reads a .bt file,
checks and strips the header (`# Octomap OcTree binary file`, then `id`, `size`, `res` lines up to `data`), and
publishes what is left. QoS as octomap_server's latched maps: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (cdik's
`cdik_obstacle_reader` asks for exactly that). With --rate the map is republished (a new stamp each time), as a
mapping server does while it maps; every write waits for the readers' acknowledgement first, because a newer
KEEP_LAST 1 sample would replace one still in transfer.
"""
import argparse
import time

from common import StopFlag, log, participant, ros_time_now, wait_matched, write_json
from cyclonedds.pub import DataWriter
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from ros2_types import Header, Octomap, latched_qos

BT_MAGIC = b"# Octomap OcTree binary file"


def read_bt(path):
    """(tree id, resolution, binary data) of an OctoMap binary file."""
    raw = open(path, "rb").read()
    if not raw.startswith(BT_MAGIC):
        raise SystemExit(f"obstacle: {path} is not an OctoMap binary file (no '{BT_MAGIC.decode()}' line)")
    tree_id, resolution, offset = "OcTree", None, 0
    while True:
        end = raw.index(b"\n", offset)
        line = raw[offset:end].decode("ascii", errors="replace").strip()
        offset = end + 1
        if line.startswith("#") or not line:
            continue
        key, _, value = line.partition(" ")
        if key == "id":
            tree_id = value.strip()
        elif key == "res":
            resolution = float(value)
        elif key == "data":
            break
    if resolution is None:
        raise SystemExit(f"obstacle: {path} has no 'res' line")
    return tree_id, resolution, raw[offset:]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--file", required=True, help="OctoMap .bt file")
    parser.add_argument("--topic", default="/octomap_binary")
    parser.add_argument("--frame-id", default="world")
    parser.add_argument("--rate", type=float, default=0.0, help="republish at this rate, Hz (0: once)")
    parser.add_argument("--wait", type=float, default=30.0, help="s to wait for a reader")
    parser.add_argument("--summary-json")
    args = parser.parse_args()
    stop = StopFlag()
    tree_id, resolution, data = read_bt(args.file)
    payload = list(memoryview(data).cast("b"))  # int8[] as in octomap_msgs
    dp = participant(args.domain)
    writer = DataWriter(dp, Topic(dp, "rt" + args.topic, Octomap), qos=latched_qos())
    summary = {"id": tree_id, "resolution": resolution, "bytes": len(data), "written": 0, "write_monotonic": []}
    log("obstacle", f"{args.file}: {tree_id} at {resolution} m, {len(data)} bytes of binary data")
    if not wait_matched(writer, args.wait, stop):
        log("obstacle", "no map reader matched")
        write_json(args.summary_json, summary)
        return 1
    while not stop.stopped:
        message = Octomap(header=Header(stamp=ros_time_now(), frame_id=args.frame_id), binary=True, id=tree_id,
                          resolution=resolution, data=payload)
        writer.write(message)
        summary["written"] += 1
        summary["write_monotonic"].append(time.monotonic())
        writer.wait_for_acks(duration(seconds=5))
        log("obstacle", f"map {summary['written']} written and acknowledged")
        if args.rate <= 0:
            break
        next_write = time.monotonic() + 1.0 / args.rate
        while not stop.stopped and time.monotonic() < next_write:
            time.sleep(0.01)
    # Latched: stay alive (the sample stays available to late readers) until stopped.
    while not stop.stopped:
        time.sleep(0.05)
    write_json(args.summary_json, summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
