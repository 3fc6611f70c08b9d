"""What the recorder's tests share: where things are, running the tools, reading an MCAP file back with the
independent reader (mcap + mcap-ros2-support), and turning decoded messages into plain values to compare.

The reader is the one Foxglove's Python stack uses; it parses the schema text itself and decodes CDR with its
own code, so a message that decodes there and re-encodes to the very bytes recorded was stored whole and with
the right schema.
"""
import os
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2 import _cdr
from mcap_ros2._dynamic import serialize_dynamic
from mcap_ros2.decoder import DecoderFactory

HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", HERE.parents[2]))
PYTHON_DIR = SOURCE_DIR / "components" / "recorder" / "python"
INTEROP_DIR = SOURCE_DIR / "tests" / "interop"
for path in (PYTHON_DIR, INTEROP_DIR, INTEROP_DIR / "nodes"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))


def tool_command(name):
    """The command line of a recorder tool: the built wrapper (CDIK_RECORDER_BIN, what ctest gives) or the
    module from the source tree with this Python."""
    bin_dir = os.environ.get("CDIK_RECORDER_BIN")
    if bin_dir and (Path(bin_dir) / name).exists():
        return [str(Path(bin_dir) / name)]
    module = {"cdik-record": "record", "cdik-replay": "replay", "cdik-track-to-mcap": "track_to_mcap"}[name]
    return [sys.executable, "-m", f"cdik_recorder.{module}"]


def tool_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(PYTHON_DIR) + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("CDIK_PYTHON", sys.executable)
    return env


def run_tool(name, args, timeout=120):
    done = subprocess.run(tool_command(name) + [str(a) for a in args], capture_output=True, text=True,
                          env=tool_env(), timeout=timeout)
    assert done.returncode == 0, f"{name} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}"
    return done


def plain(value):
    """A decoded message (mcap_ros2's slotted objects, cyclonedds dataclasses) as dicts, lists and scalars."""
    if hasattr(value, "__slots__") and not isinstance(value, (str, bytes)):
        return {name: plain(getattr(value, name)) for name in value.__slots__}
    if hasattr(value, "__dataclass_fields__"):
        return {name: plain(getattr(value, name)) for name in value.__dataclass_fields__}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    return value


@dataclass
class RecordedMessage:
    topic: str
    schema: str
    log_time: int
    publish_time: int
    sequence: int
    data: bytes
    decoded: object


@dataclass
class Recording:
    """Everything the independent reader sees in one MCAP file."""
    header: object
    channels: dict            # topic -> mcap Channel
    schemas: dict             # schema name -> mcap Schema
    statistics: object
    metadata: dict            # name -> dict
    messages: list = field(default_factory=list)

    def on(self, topic):
        return [m for m in self.messages if m.topic == topic]


def read_recording(path):
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        recording = Recording(reader.get_header(), {c.topic: c for c in summary.channels.values()},
                              {s.name: s for s in summary.schemas.values()}, summary.statistics,
                              {m.name: dict(m.metadata) for m in reader.iter_metadata()})
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            recording.messages.append(RecordedMessage(channel.topic, schema.name, message.log_time,
                                                      message.publish_time, message.sequence, message.data,
                                                      decoded))
    return recording


def _encode_with_padding(encoder, message, fill):
    """mcap-ros2-support's encoding of `message` with every alignment gap filled with `fill`."""
    original = _cdr.CdrWriter._align

    def align(writer, size):
        alignment = (writer.offset - 4) % size
        padding = size - alignment if alignment > 0 else 0
        if padding > 0:
            writer.output.write(fill * padding)
            writer.offset += padding

    _cdr.CdrWriter._align = align
    try:
        return encoder(message)
    finally:
        _cdr.CdrWriter._align = original


def reencoded_equal(recording):
    """(checked, mismatches): every message re-encoded by mcap-ros2-support from what it decoded, compared with
    the stored bytes: the encapsulation kind, then every byte that is not alignment padding. Padding is left out
    because Fast CDR does not clear it (a status's "ok" is followed by the 't' of an earlier, longer string), and
    the stored message may end in up to 3 bytes of final padding."""
    encoders = {name: serialize_dynamic(name, schema.data.decode())[name] for name, schema in
                recording.schemas.items()}
    mismatches = []
    for message in recording.messages:
        zeros = _encode_with_padding(encoders[message.schema], message.decoded, b"\0")
        ones = _encode_with_padding(encoders[message.schema], message.decoded, b"\xff")
        stored = bytes(message.data)
        same = (0 <= len(stored) - len(zeros) < 4 and stored[:2] == zeros[:2] and
                all(stored[i] == zeros[i] for i in range(4, len(zeros)) if zeros[i] == ones[i]))
        if not same:
            mismatches.append((message.topic, message.sequence, len(stored), len(zeros)))
    return len(recording.messages), mismatches
