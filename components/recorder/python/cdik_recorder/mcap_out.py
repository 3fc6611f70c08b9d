"""An MCAP file laid out as rosbag2_storage_mcap writes one (profile "ros2").

One schema per type (name pkg/msg/T, encoding "ros2msg", the .msg text with its dependencies), one channel per
topic (the ROS topic name, message encoding "cdr", metadata `offered_qos_profiles` and `topic_type_hash`), the
messages' CDR bytes as received (encapsulation header included), and a "rosbag2" metadata record with
ROS_DISTRO. Times are ns since the Unix epoch (CLOCK_REALTIME), as rosbag2's.
"""
from mcap.writer import CompressionType, Writer

from . import __version__
from .msg_schema import full_text

COMPRESSION = {"none": CompressionType.NONE, "lz4": CompressionType.LZ4, "zstd": CompressionType.ZSTD}


class McapRecording:
    def __init__(self, path, registry, ros_distro="jazzy", compression="zstd", library=None):
        self.path = path
        self.registry = registry
        self._file = open(path, "wb")
        self._writer = Writer(self._file, compression=COMPRESSION[compression])
        self._writer.start(profile="ros2", library=library or f"cdik-record {__version__}")
        self._writer.add_metadata("rosbag2", {"ROS_DISTRO": ros_distro})
        self._schemas = {}
        self.channels = {}   # ROS topic -> channel id
        self.counts = {}     # ROS topic -> messages written
        self.bytes = {}      # ROS topic -> payload bytes written
        self.finished = False

    def schema_id(self, dds_name):
        if dds_name not in self._schemas:
            struct = self.registry.structs[dds_name]
            text = full_text(self.registry, dds_name)
            self._schemas[dds_name] = self._writer.register_schema(struct.ros_name, "ros2msg", text.encode())
        return self._schemas[dds_name]

    def add_channel(self, topic, dds_name, offered_qos_profiles, type_hash=""):
        """Registers the topic's channel (once; later calls keep the first)."""
        if topic not in self.channels:
            metadata = {"offered_qos_profiles": offered_qos_profiles, "topic_type_hash": type_hash or ""}
            self.channels[topic] = self._writer.register_channel(topic, "cdr", self.schema_id(dds_name), metadata)
            self.counts[topic] = 0
            self.bytes[topic] = 0
        return self.channels[topic]

    def add_message(self, topic, data, log_time_ns, publish_time_ns):
        self.counts[topic] += 1
        self.bytes[topic] += len(data)
        self._writer.add_message(self.channels[topic], log_time=int(log_time_ns), data=bytes(data),
                                 publish_time=int(publish_time_ns), sequence=self.counts[topic])

    def finish(self):
        if not self.finished:
            self._writer.finish()
            self._file.close()
            self.finished = True
