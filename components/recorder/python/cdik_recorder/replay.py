"""cdik-replay: plays an MCAP recording back into DDS, as `ros2 bag play` does.

One writer per recorded topic (its ROS name as `rt/...`, the DDS type of its schema name from the project's IDL,
the QoS its publishers offered, from the channel's offered_qos_profiles), each message written as the bytes
recorded, at its original time: message i goes out at start + (log_time_i - log_time_0) / rate. A ROS 2 type not
in the IDL folders cannot be written (no DDS type to register): such topics are named and skipped.

--restamp moves each header stamp (of types that start with one) by the time between the recording and the
replay, so that a consumer that refuses stale stamps takes the samples (cdik_node's `input.max_pose_age`); the
spacing of the stamps is kept.
"""
import argparse
import signal
import sys
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from mcap.reader import make_reader

from .dds_raw import write_raw
from .dds_types import DdsTypes
from .idl_model import TypeRegistry
from .locations import default_idl_roots
from .qos_profiles import parse_profiles, replay_profile, writer_qos
from .stamps import has_leading_stamp, read_stamp_ns, with_stamp


def open_writers(participant, registry, summary, topics, log):
    """{channel id: (topic, writer, stamped)} for the recorded channels to play."""
    types = DdsTypes(registry)
    writers = {}
    for channel_id, channel in summary.channels.items():
        if topics and channel.topic not in topics:
            continue
        schema = summary.schemas[channel.schema_id]
        struct = registry.get(schema.name)
        if struct is None or channel.message_encoding != "cdr" or not channel.topic.startswith("/"):
            log(f"cdik-replay: skipping {channel.topic}: {schema.name} ({channel.message_encoding}) has no DDS type "
                f"in {[str(r) for r in registry.roots]}")
            continue
        profile = replay_profile(parse_profiles(channel.metadata.get("offered_qos_profiles", "")))
        writer = DataWriter(participant, Topic(participant, "rt" + channel.topic, types[struct.dds_name]),
                            qos=writer_qos(profile))
        writers[channel_id] = (channel.topic, writer, has_leading_stamp(registry, struct.dds_name))
        log(f"cdik-replay: {channel.topic} ({schema.name}, "
            f"{'reliable' if profile['reliability'] == 1 else 'best effort'}, "
            f"{'transient local' if profile['durability'] == 1 else 'volatile'})")
    return writers


def wait_for_subscribers(writers, timeout_s, stop):
    """Waits until every writer has matched a reader, at most timeout_s; returns the topics still unmatched."""
    deadline = time.monotonic() + timeout_s
    while not stop["now"]:
        unmatched = [topic for topic, writer, _ in writers.values()
                     if writer.get_publication_matched_status().current_count == 0]
        if not unmatched or time.monotonic() >= deadline:
            return unmatched
        time.sleep(0.02)
    return []


def play(path, writers, rate, restamp, stop, log):
    """Writes every message of the played channels at its time; returns {topic: messages written}."""
    counts = {topic: 0 for topic, _, _ in writers.values()}
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        start_wall, first_log, shift = None, None, 0
        for _, channel, message in reader.iter_messages(log_time_order=True):
            if stop["now"]:
                break
            if channel.id not in writers:
                continue
            topic, writer, stamped = writers[channel.id]
            if start_wall is None:
                start_wall, first_log = time.monotonic(), message.log_time
                shift = time.time_ns() - message.log_time
            due = start_wall + (message.log_time - first_log) * 1e-9 / rate
            delay = due - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            data = message.data
            if restamp and stamped:
                stamp = read_stamp_ns(data)
                if stamp:
                    data = with_stamp(data, stamp + shift)
            write_raw(writer, data)
            counts[topic] += 1
    return counts


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="cdik-replay", description=__doc__.split("\n\n")[0])
    parser.add_argument("input", help="the MCAP file to play")
    parser.add_argument("--domain", type=int, default=0, help="DDS domain (ROS_DOMAIN_ID)")
    parser.add_argument("--rate", type=float, default=1.0, help="playback speed factor (2: twice as fast)")
    parser.add_argument("--topic", action="append", default=[], help="only these topics (repeatable)")
    parser.add_argument("--restamp", action="store_true", help="move header stamps to the replay's time")
    parser.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                        help="wait up to S seconds for every topic to have a subscriber before playing")
    parser.add_argument("--delay", type=float, default=0.5, help="s between opening the writers and playing "
                        "(discovery)")
    parser.add_argument("--linger", type=float, default=1.0, help="s to stay after the last message (reliable "
                        "delivery, latched topics)")
    parser.add_argument("--idl", action="append", default=[], help="IDL root folder (repeatable)")
    parser.add_argument("--ros-distro", choices=["humble", "jazzy"], default=None,
                        help="type layouts to use (default: the recording's ROS_DISTRO)")
    return parser.parse_args(argv)


def recorded_distro(path):
    with open(path, "rb") as stream:
        for record in make_reader(stream).iter_metadata():
            if record.name == "rosbag2":
                return record.metadata.get("ROS_DISTRO", "jazzy")
    return "jazzy"


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.rate <= 0:
        raise SystemExit("cdik-replay: --rate must be positive")
    stop = {"now": False}

    def on_signal(*_):
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    log = lambda text: print(text, flush=True)  # noqa: E731
    distro = args.ros_distro or recorded_distro(args.input)
    registry = TypeRegistry.load(*(args.idl or default_idl_roots(distro if distro in ("humble", "jazzy") else "jazzy")))
    with open(args.input, "rb") as stream:
        summary = make_reader(stream).get_summary()
    if summary is None:
        raise SystemExit(f"cdik-replay: {args.input} has no summary (an unfinished recording?)")
    participant = DomainParticipant(args.domain)
    writers = open_writers(participant, registry, summary, set(args.topic), log)
    if args.wait_for_subscribers > 0:
        unmatched = wait_for_subscribers(writers, args.wait_for_subscribers, stop)
        if unmatched:
            log(f"cdik-replay: no subscriber yet on {', '.join(unmatched)}; playing anyway")
    time.sleep(args.delay)
    log(f"cdik-replay: playing {args.input} at {args.rate:g}x")
    counts = play(args.input, writers, args.rate, args.restamp, stop, log)
    time.sleep(args.linger)
    for _, writer, _ in writers.values():
        writer.wait_for_acks(duration(seconds=2))
    log("cdik-replay: done, " + ", ".join(f"{topic} {n}" for topic, n in sorted(counts.items())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
