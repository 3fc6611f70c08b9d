"""cdik-record: records ROS 2 topics from DDS into an MCAP file, as `ros2 bag record -s mcap` does.

A Cyclone DDS participant (the DDS of rmw_cyclonedds) watches discovery (DCPSPublication): every ROS topic
(`rt/...`) with a publisher whose type is in the project's IDL is recorded, or only those named with --topic.
Topics that appear later (the visual topics, a map server started afterwards) are picked up when their first
publisher is discovered. Each topic's reader asks what all its publishers offer (rosbag2's adaptation: RELIABLE
and TRANSIENT_LOCAL only when every publisher offers them), and its MCAP channel carries those publishers'
profiles. Messages are stored as they arrived (CDR with the encapsulation header); log_time is the receipt time,
publish_time the message's own header stamp when its type starts with one (else, or when it is zero, the
writer's DDS source timestamp), both in ns of CLOCK_REALTIME.
"""
import argparse
import json
import re
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication
from cyclonedds.core import Policy, ReadCondition, SampleState, ViewState, InstanceState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from .dds_raw import take_raw
from .dds_types import DdsTypes
from .idl_model import TypeRegistry
from .locations import default_idl_roots
from .mcap_out import McapRecording
from .qos_profiles import profile_from_qos, profiles_yaml, reader_qos
from .stamps import has_leading_stamp, read_stamp_ns

ROS_TOPIC_PREFIX = "rt"


def ros_topic(dds_topic):
    """rt/a/b -> /a/b; None for a DDS topic that is not a ROS topic (services, ros_discovery_info, ...)."""
    return dds_topic[len(ROS_TOPIC_PREFIX):] if dds_topic.startswith(ROS_TOPIC_PREFIX + "/") else None


def type_hash_of(qos):
    """The RIHS01 type hash a ROS 2 endpoint announces in USER_DATA (`typehash=RIHS01_<hex>;`), or ""."""
    user_data = qos[Policy.Userdata]
    if user_data is None:
        return ""
    match = re.search(rb"typehash=(RIHS01_[0-9a-fA-F]+)", bytes(user_data.data))
    return match.group(1).decode() if match else ""


@dataclass
class RecordedTopic:
    """One recorded topic: its reader (recreated when a new publisher needs a weaker request), the offers."""
    name: str
    dds_name: str
    reader: DataReader
    condition: ReadCondition
    profiles: dict = field(default_factory=dict)  # publication key -> profile
    type_hash: str = ""
    stamped: bool = False


class Recorder:
    def __init__(self, participant, registry, recording, topics=None, exclude=(), log=print):
        self.participant = participant
        self.registry = registry
        self.types = DdsTypes(registry)
        self.recording = recording
        self.wanted = set(topics) if topics else None
        self.exclude = [re.compile(pattern) for pattern in exclude]
        self.log = log
        self.topics = {}
        self._ignored = set()
        self.waitset = WaitSet(participant)
        self.publications = BuiltinDataReader(participant, BuiltinTopicDcpsPublication)
        self.waitset.attach(ReadCondition(self.publications, SampleState.Any | ViewState.Any | InstanceState.Any))

    def _wanted(self, topic):
        if self.wanted is not None and topic not in self.wanted:
            return False
        return not any(pattern.search(topic) for pattern in self.exclude)

    def discover(self):
        """New publishers: a reader for each new topic, or a new reader when the request must weaken."""
        for endpoint in self.publications.take(N=64):
            if getattr(endpoint, "topic_name", None) is None or endpoint.participant_key == self.participant.guid:
                continue  # a publication gone away (no data), or one of this participant's own
            topic = ros_topic(endpoint.topic_name)
            if topic is None or not self._wanted(topic):
                continue
            struct = self.registry.get(endpoint.type_name) if "::" in endpoint.type_name else None
            if struct is None:
                if (topic, endpoint.type_name) not in self._ignored:
                    self._ignored.add((topic, endpoint.type_name))
                    self.log(f"cdik-record: not recording {topic}: type {endpoint.type_name} is not in "
                             f"{[str(r) for r in self.registry.roots]}")
                continue
            profile = profile_from_qos(endpoint.qos)
            recorded = self.topics.get(topic)
            if recorded is None:
                self._subscribe(topic, struct.dds_name, {endpoint.key: profile}, type_hash_of(endpoint.qos))
            elif endpoint.key not in recorded.profiles:
                profiles = {**recorded.profiles, endpoint.key: profile}
                if reader_qos(list(profiles.values())) != reader_qos(list(recorded.profiles.values())):
                    self.log(f"cdik-record: {topic}: a new publisher offers less; its reader is recreated")
                    self._drain(recorded)
                    self.waitset.detach(recorded.condition)
                    recorded.reader.__del__()  # deletes the DDS reader now (idempotent; GC would later)
                    self._subscribe(topic, struct.dds_name, profiles, recorded.type_hash)
                else:
                    recorded.profiles = profiles

    def _subscribe(self, topic, dds_name, profiles, type_hash):
        qos = reader_qos(list(profiles.values()))
        reader = DataReader(self.participant, Topic(self.participant, ROS_TOPIC_PREFIX + topic, self.types[dds_name]),
                            qos=qos)
        condition = ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)
        self.waitset.attach(condition)
        self.topics[topic] = RecordedTopic(topic, dds_name, reader, condition, profiles, type_hash,
                                           has_leading_stamp(self.registry, dds_name))
        self.log(f"cdik-record: recording {topic} ({self.registry.structs[dds_name].ros_name}, "
                 f"{'reliable' if 'Reliable' in str(qos) else 'best effort'}, "
                 f"{'transient local' if 'TransientLocal' in str(qos) else 'volatile'})")

    def _drain(self, recorded):
        for data, info in take_raw(recorded.reader):
            self._store(recorded, data, info, time.time_ns())

    def _add_channel(self, recorded):
        """The topic's channel, made at its first message (by then its publishers are usually all known)."""
        if recorded.name not in self.recording.channels:
            self.recording.add_channel(recorded.name, recorded.dds_name,
                                       profiles_yaml(recorded.profiles.values()), recorded.type_hash)

    def finish(self):
        """Takes what is left; topics without a message still get their channel (rosbag2 lists them too)."""
        for recorded in self.topics.values():
            self._drain(recorded)
            self._add_channel(recorded)

    def _store(self, recorded, data, info, received_ns):
        self._add_channel(recorded)
        stamp = read_stamp_ns(data) if recorded.stamped else None
        publish_ns = stamp if stamp else info.source_timestamp
        self.recording.add_message(recorded.name, data, received_ns, publish_ns)

    def spin_once(self, timeout_s=0.05):
        self.waitset.wait(duration(seconds=timeout_s))
        self.discover()
        for recorded in list(self.topics.values()):
            while True:
                batch = take_raw(recorded.reader)
                if not batch:
                    break
                received_ns = time.time_ns()
                for data, info in batch:
                    self._store(recorded, data, info, received_ns)

    def summary(self):
        return {"file": str(self.recording.path),
                "topics": {topic: {"messages": self.recording.counts.get(topic, 0),
                                   "bytes": self.recording.bytes.get(topic, 0),
                                   "type": self.registry.structs[t.dds_name].ros_name,
                                   "publishers": len(t.profiles)}
                           for topic, t in sorted(self.topics.items())}}


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="cdik-record", description=__doc__.split("\n\n")[0])
    parser.add_argument("output", help="the MCAP file to write")
    parser.add_argument("--domain", type=int, default=0, help="DDS domain (ROS_DOMAIN_ID)")
    parser.add_argument("--topic", action="append", default=[],
                        help="ROS topic to record (repeatable; default: every ROS topic of a known type)")
    parser.add_argument("--exclude", action="append", default=[], help="regex of topics not to record")
    parser.add_argument("--duration", type=float, default=0.0, help="s to record (0: until SIGINT / SIGTERM)")
    parser.add_argument("--idl", action="append", default=[],
                        help="IDL root folder (repeatable; later ones override types of earlier ones)")
    parser.add_argument("--ros-distro", choices=["humble", "jazzy"], default="jazzy",
                        help="the layout of types that changed between distros (visualization_msgs/Marker)")
    parser.add_argument("--compression", choices=["none", "lz4", "zstd"], default="zstd")
    parser.add_argument("--summary-json", help="write the per-topic counts here at the end")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    stop = {"now": False}

    def on_signal(*_):
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    registry = TypeRegistry.load(*(args.idl or default_idl_roots(args.ros_distro)))
    participant = DomainParticipant(args.domain)
    recording = McapRecording(Path(args.output), registry, args.ros_distro, args.compression)
    recorder = Recorder(participant, registry, recording, args.topic, args.exclude,
                        log=lambda text: print(text, flush=True))
    print(f"cdik-record: writing {args.output} (domain {args.domain}, {len(registry.structs)} types known)",
          flush=True)
    end = time.monotonic() + args.duration if args.duration > 0 else None
    try:
        while not stop["now"] and (end is None or time.monotonic() < end):
            recorder.spin_once()
        recorder.finish()
    finally:
        recording.finish()
    summary = recorder.summary()
    summary["file_bytes"] = Path(args.output).stat().st_size
    if args.summary_json:
        Path(args.summary_json).write_text(json.dumps(summary, indent=1))
    counts = ", ".join(f"{topic} {info['messages']}" for topic, info in summary["topics"].items())
    print(f"cdik-record: done, {summary['file_bytes']} bytes: {counts}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
