"""The node's clearance (rho0) for the status panel: asked once by get_parameters, then followed by events.

Why both: /cdik/status does not carry the clearance; the node publishes changes on /parameter_events (VOLATILE,
so a viewer started late has missed the start-up event) and serves get_parameters. The request is made as
rmw_cyclonedds makes it, the {guid, seq} request header in front of the payload (../shared/NOTES-ros2-wire.md,
"Services"), which cdik's parameter services answer in kind; the reply is this client's when it echoes the guid.
"""
import dataclasses
import itertools
import time

import cyclonedds.idl.annotations as annotate
from cyclonedds.idl import IdlMeta, IdlStruct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader, InvalidSample
from cyclonedds.topic import Topic

from .dds_inputs import reader_qos

PARAMETER_DOUBLE = 3
RETRY_S = 1.0


def _with_request_header(dds_name, members):
    """An @final struct `dds_name` of {guid: uint64, seq: int64} followed by `members` ({name: type})."""
    namespace = IdlMeta.__prepare__(dds_name.replace("::", "_"), (IdlStruct,), typename=dds_name)
    namespace["__annotations__"].update({"guid": t.uint64, "seq": t.int64, **members})
    cls = IdlMeta(dds_name.replace("::", "_") + "_with_header", (IdlStruct,), namespace, typename=dds_name)
    return dataclasses.dataclass(annotate.final(cls))


class ClearanceSource:
    """The latest clearance in m (None until known), from the node `node_fqn` (e.g. "/cdik")."""

    def __init__(self, inputs, node_fqn="/cdik", name="clearance"):
        self.inputs = inputs
        self.node_fqn = "/" + node_fqn.strip("/")
        self.name = name
        self.value = None
        participant, value_type = inputs.participant, inputs.types.for_ros_name("rcl_interfaces/msg/ParameterValue")
        self._request_type = _with_request_header("rcl_interfaces::srv::dds_::GetParameters_Request_",
                                                  {"names": t.sequence[str]})
        reply_type = _with_request_header("rcl_interfaces::srv::dds_::GetParameters_Response_",
                                          {"values": t.sequence[value_type]})
        prefix = self.node_fqn.strip("/")
        self._writer = DataWriter(participant, Topic(participant, f"rq/{prefix}/get_parametersRequest",
                                                     self._request_type), qos=reader_qos(False, 10))
        self._reader = DataReader(participant, Topic(participant, f"rr/{prefix}/get_parametersReply", reply_type),
                                  qos=reader_qos(False, 10))
        self._guid = self._writer.instance_handle % 2**64
        self._sequence = itertools.count(1)
        self._pending = None
        self._asked_at = -RETRY_S

    def poll(self, now=None):
        """Follows parameter events, and asks get_parameters until a reply gave the value."""
        now = time.monotonic() if now is None else now
        for event in self.inputs.take("parameter_events"):
            if event.node != self.node_fqn:
                continue
            for parameter in list(event.new_parameters) + list(event.changed_parameters):
                if parameter.name == self.name and parameter.value.type == PARAMETER_DOUBLE:
                    self.value = parameter.value.double_value
        for reply in self._reader.take(N=16):
            if isinstance(reply, InvalidSample) or (reply.guid, reply.seq) != (self._guid, self._pending):
                continue  # another client's reply (every client's reader gets them all), or a notice
            if reply.values:
                if reply.values[0].type == PARAMETER_DOUBLE:
                    self.value = reply.values[0].double_value
                self._pending = None
        if self.value is None and now - self._asked_at >= RETRY_S and \
                self._writer.get_publication_matched_status().current_count > 0:
            self._pending = next(self._sequence)
            self._writer.write(self._request_type(guid=self._guid, seq=self._pending, names=[self.name]))
            self._asked_at = now
        return self.value
