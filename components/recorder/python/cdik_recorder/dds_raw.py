"""Serialized samples in and out of Cyclone DDS Python, without decoding them.

Why: rosbag2 stores what arrived, the CDR bytes with their 4-byte encapsulation header, and plays the same bytes
back. The cyclonedds package's DataReader.take() always decodes into Python objects and DataWriter.write() always
encodes one; both wrap the binding's raw calls (ddspy_take / ddspy_write), which pass the serialized sample as
bytes. These two functions call them directly on a reader or writer made the ordinary way (its topic's type
gives the DDS type name and, for Cyclone peers, the type information).
"""
from cyclonedds._clayer import ddspy_take, ddspy_write, ddspy_write_ts
from cyclonedds.core import DDSException, InstanceState, SampleState, ViewState

_ANY = SampleState.Any | ViewState.Any | InstanceState.Any


def take_raw(reader, limit=256):
    """[(bytes, SampleInfo)] of the valid samples waiting in `reader` (at most `limit`), oldest first. Instance
    notices (a writer gone away: no data) are taken and dropped."""
    taken = ddspy_take(reader._ref, _ANY, limit)
    if isinstance(taken, int):
        raise DDSException(taken, f"taking from {reader!r}")
    return [(data, info) for data, info in taken if info.valid_data]


def write_raw(writer, data, source_timestamp_ns=None):
    """Writes one serialized sample (encapsulation header included) as it is, padded to 4 bytes as the
    binding's own write() pads (Cyclone expects whole 4-byte units; CDR readers ignore the tail)."""
    data = bytes(data)
    if len(data) % 4:
        data = data.ljust(len(data) + 4 - len(data) % 4, b"\0")
    result = (ddspy_write(writer._ref, data) if source_timestamp_ns is None
              else ddspy_write_ts(writer._ref, data, int(source_timestamp_ns)))
    if result < 0:
        raise DDSException(result, f"writing to {writer!r}")
