"""ROS 2 message types and QoS profiles as a ROS 2 node on rmw_cyclonedds puts them on the wire.

The one Python module of ROS 2 types for cdik's tests (the interop suite in this folder and
components/parameters/tests/test_cyclone_peer.py). Each class is an `@final` IDL struct whose typename is the
ROS 2 DDS name (`pkg::msg::dds_::T_`), field for field as rosidl generates it, so a Cyclone DDS participant using
them is, on the wire, a ROS 2 node (../shared/NOTES-ros2-wire.md). Written from the ROS message definitions, not
from cdik's IDL files: the wire test compares cdik's C++ encoding with this one. cdik's own types (cdik_msgs) are
at the end; test_types_match_idl.py checks them (and these) against idl/ field by field.

Services: the request and response types carry rmw_cyclonedds's request header (WITH_REQUEST_HEADER), and
ServiceClient is a client as rmw_cyclonedds makes one (it picks its replies by that header): the one emulation of
an rmw_cyclonedds client for every Python peer.

QoS: the ROS 2 profiles (rclpy/rclcpp presets) with XCDR1, as rmw_cyclonedds sets them.
"""
import itertools
import time
from dataclasses import dataclass, field

import cyclonedds.idl.annotations as annotate
from cyclonedds.core import Policy, Qos
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import (array, bounded_str, byte, float32, float64, int8, int32, int64, sequence, uint8,
                                   uint32, uint64)
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader, InvalidSample
from cyclonedds.topic import Topic
from cyclonedds.util import duration


def ros_type(name):
    """The DDS type name of ROS type pkg/msg/T."""
    pkg, kind, short = name.split("/")
    return f"{pkg}::{kind}::dds_::{short}_"


@dataclass
@annotate.final
class Time(IdlStruct, typename=ros_type("builtin_interfaces/msg/Time")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
@annotate.final
class Duration(IdlStruct, typename=ros_type("builtin_interfaces/msg/Duration")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
@annotate.final
class Header(IdlStruct, typename=ros_type("std_msgs/msg/Header")):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
@annotate.final
class Point(IdlStruct, typename=ros_type("geometry_msgs/msg/Point")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
@annotate.final
class Quaternion(IdlStruct, typename=ros_type("geometry_msgs/msg/Quaternion")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
@annotate.final
class Pose(IdlStruct, typename=ros_type("geometry_msgs/msg/Pose")):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
@annotate.final
class PoseStamped(IdlStruct, typename=ros_type("geometry_msgs/msg/PoseStamped")):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@dataclass
@annotate.final
class JointState(IdlStruct, typename=ros_type("sensor_msgs/msg/JointState")):
    header: Header = field(default_factory=Header)
    name: sequence[str] = field(default_factory=list)
    position: sequence[float64] = field(default_factory=list)
    velocity: sequence[float64] = field(default_factory=list)
    effort: sequence[float64] = field(default_factory=list)


@dataclass
@annotate.final
class MultiArrayDimension(IdlStruct, typename=ros_type("std_msgs/msg/MultiArrayDimension")):
    label: str = ""
    size: uint32 = 0
    stride: uint32 = 0


@dataclass
@annotate.final
class MultiArrayLayout(IdlStruct, typename=ros_type("std_msgs/msg/MultiArrayLayout")):
    dim: sequence[MultiArrayDimension] = field(default_factory=list)
    data_offset: uint32 = 0


@dataclass
@annotate.final
class Float64MultiArray(IdlStruct, typename=ros_type("std_msgs/msg/Float64MultiArray")):
    layout: MultiArrayLayout = field(default_factory=MultiArrayLayout)
    data: sequence[float64] = field(default_factory=list)


@dataclass
@annotate.final
class Octomap(IdlStruct, typename=ros_type("octomap_msgs/msg/Octomap")):
    header: Header = field(default_factory=Header)
    binary: bool = True
    id: str = "OcTree"
    resolution: float64 = 0.05
    data: sequence[int8] = field(default_factory=list)


@dataclass
@annotate.final
class OctomapWithPose(IdlStruct, typename=ros_type("octomap_msgs/msg/OctomapWithPose")):
    header: Header = field(default_factory=Header)
    origin: Pose = field(default_factory=Pose)
    octomap: Octomap = field(default_factory=Octomap)


# rcl_interfaces: parameters.
PARAMETER_NOT_SET, PARAMETER_BOOL, PARAMETER_INTEGER, PARAMETER_DOUBLE, PARAMETER_STRING = 0, 1, 2, 3, 4


@dataclass
@annotate.final
class ParameterValue(IdlStruct, typename=ros_type("rcl_interfaces/msg/ParameterValue")):
    type: uint8 = 0
    bool_value: bool = False
    integer_value: int64 = 0
    double_value: float64 = 0.0
    string_value: str = ""
    byte_array_value: sequence[byte] = field(default_factory=list)
    bool_array_value: sequence[bool] = field(default_factory=list)
    integer_array_value: sequence[int64] = field(default_factory=list)
    double_array_value: sequence[float64] = field(default_factory=list)
    string_array_value: sequence[str] = field(default_factory=list)


@dataclass
@annotate.final
class Parameter(IdlStruct, typename=ros_type("rcl_interfaces/msg/Parameter")):
    name: str = ""
    value: ParameterValue = field(default_factory=ParameterValue)


@dataclass
@annotate.final
class ParameterEvent(IdlStruct, typename=ros_type("rcl_interfaces/msg/ParameterEvent")):
    stamp: Time = field(default_factory=Time)
    node: str = ""
    new_parameters: sequence[Parameter] = field(default_factory=list)
    changed_parameters: sequence[Parameter] = field(default_factory=list)
    deleted_parameters: sequence[Parameter] = field(default_factory=list)


@dataclass
@annotate.final
class SetParametersResult(IdlStruct, typename=ros_type("rcl_interfaces/msg/SetParametersResult")):
    successful: bool = False
    reason: str = ""


# rcl_interfaces/srv/SetParameters and GetParameters in rmw_cyclonedds's service layout. rmw_cyclonedds puts a
# 16-byte header {uint64 guid; int64 seq} (its cdds_request_header_t, member names included) between the CDR
# encapsulation and every request, and its servers echo it in front of the response (../shared/NOTES-ros2-wire.md,
# "Parameters and services"); cdik's service server reads that layout from every Cyclone DDS writer
# (components/ros_dds/include/cdik/ros_dds/service_server.hpp). An @final struct whose first two members are the
# header, under the service type's own DDS name, is exactly those bytes: a Cyclone DDS participant using these
# types is an rmw_cyclonedds client on the wire. The plain rmw_fastrtps layout is not defined: it needs the
# writer to set related_sample_identity, which Cyclone cannot, so no Python peer has a use for it. These are wire
# layouts rather than ROS types (idl/ has no struct with the header), so test_types_match_idl.py checks each type
# of WITH_REQUEST_HEADER as the header followed by the members of the idl/ struct of its name.
@dataclass
@annotate.final
class SetParametersRequestWithHeader(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Request_"):
    guid: uint64 = 0
    seq: int64 = 0
    parameters: sequence[Parameter] = field(default_factory=list)


@dataclass
@annotate.final
class SetParametersResponseWithHeader(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Response_"):
    guid: uint64 = 0
    seq: int64 = 0
    results: sequence[SetParametersResult] = field(default_factory=list)


@dataclass
@annotate.final
class GetParametersRequestWithHeader(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Request_"):
    guid: uint64 = 0
    seq: int64 = 0
    names: sequence[str] = field(default_factory=list)


@dataclass
@annotate.final
class GetParametersResponseWithHeader(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Response_"):
    guid: uint64 = 0
    seq: int64 = 0
    values: sequence[ParameterValue] = field(default_factory=list)


# The types above whose first two members are rmw_cyclonedds's request header (see test_types_match_idl.py).
WITH_REQUEST_HEADER = (SetParametersRequestWithHeader, SetParametersResponseWithHeader,
                       GetParametersRequestWithHeader, GetParametersResponseWithHeader)


def double_parameter(name, value):
    return Parameter(name=name, value=ParameterValue(type=PARAMETER_DOUBLE, double_value=float(value)))


# rmw_dds_common: the node graph (topic ros_discovery_info). Gid is 16 bytes since 2023 (Humble: 24, same name).
@dataclass
@annotate.final
class Gid(IdlStruct, typename=ros_type("rmw_dds_common/msg/Gid")):
    data: array[uint8, 16] = field(default_factory=lambda: [0] * 16)


@dataclass
@annotate.final
class NodeEntitiesInfo(IdlStruct, typename=ros_type("rmw_dds_common/msg/NodeEntitiesInfo")):
    node_namespace: bounded_str[256] = ""
    node_name: bounded_str[256] = ""
    reader_gid_seq: sequence[Gid] = field(default_factory=list)
    writer_gid_seq: sequence[Gid] = field(default_factory=list)


@dataclass
@annotate.final
class ParticipantEntitiesInfo(IdlStruct, typename=ros_type("rmw_dds_common/msg/ParticipantEntitiesInfo")):
    gid: Gid = field(default_factory=Gid)
    node_entities_info_seq: sequence[NodeEntitiesInfo] = field(default_factory=list)


# The visual topics: /robot_description, /tf, /tf_static, /cdik/markers.
@dataclass
@annotate.final
class String(IdlStruct, typename=ros_type("std_msgs/msg/String")):
    data: str = ""


@dataclass
@annotate.final
class ColorRGBA(IdlStruct, typename=ros_type("std_msgs/msg/ColorRGBA")):
    r: float32 = 0.0
    g: float32 = 0.0
    b: float32 = 0.0
    a: float32 = 0.0


@dataclass
@annotate.final
class Vector3(IdlStruct, typename=ros_type("geometry_msgs/msg/Vector3")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
@annotate.final
class Transform(IdlStruct, typename=ros_type("geometry_msgs/msg/Transform")):
    translation: Vector3 = field(default_factory=Vector3)
    rotation: Quaternion = field(default_factory=Quaternion)


@dataclass
@annotate.final
class TransformStamped(IdlStruct, typename=ros_type("geometry_msgs/msg/TransformStamped")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    transform: Transform = field(default_factory=Transform)


@dataclass
@annotate.final
class TFMessage(IdlStruct, typename=ros_type("tf2_msgs/msg/TFMessage")):
    transforms: sequence[TransformStamped] = field(default_factory=list)


@dataclass
@annotate.final
class CompressedImage(IdlStruct, typename=ros_type("sensor_msgs/msg/CompressedImage")):
    header: Header = field(default_factory=Header)
    format: str = ""
    data: sequence[uint8] = field(default_factory=list)


@dataclass
@annotate.final
class UVCoordinate(IdlStruct, typename=ros_type("visualization_msgs/msg/UVCoordinate")):
    u: float32 = 0.0
    v: float32 = 0.0


@dataclass
@annotate.final
class MeshFile(IdlStruct, typename=ros_type("visualization_msgs/msg/MeshFile")):
    filename: str = ""
    data: sequence[uint8] = field(default_factory=list)


@dataclass
@annotate.final
class Marker(IdlStruct, typename=ros_type("visualization_msgs/msg/Marker")):
    """Iron's and Jazzy's Marker (texture and mesh_file fields)."""
    header: Header = field(default_factory=Header)
    ns: str = ""
    id: int32 = 0
    type: int32 = 0
    action: int32 = 0
    pose: Pose = field(default_factory=Pose)
    scale: Vector3 = field(default_factory=Vector3)
    color: ColorRGBA = field(default_factory=ColorRGBA)
    lifetime: Duration = field(default_factory=Duration)
    frame_locked: bool = False
    points: sequence[Point] = field(default_factory=list)
    colors: sequence[ColorRGBA] = field(default_factory=list)
    texture_resource: str = ""
    texture: CompressedImage = field(default_factory=CompressedImage)
    uv_coordinates: sequence[UVCoordinate] = field(default_factory=list)
    text: str = ""
    mesh_resource: str = ""
    mesh_file: MeshFile = field(default_factory=MeshFile)
    mesh_use_embedded_materials: bool = False


@dataclass
@annotate.final
class MarkerArray(IdlStruct, typename=ros_type("visualization_msgs/msg/MarkerArray")):
    markers: sequence[Marker] = field(default_factory=list)


@dataclass
@annotate.final
class HumbleMarker(IdlStruct, typename=ros_type("visualization_msgs/msg/Marker")):
    """Humble's Marker: the same DDS name, without Iron's texture_resource, texture, uv_coordinates, mesh_file."""
    header: Header = field(default_factory=Header)
    ns: str = ""
    id: int32 = 0
    type: int32 = 0
    action: int32 = 0
    pose: Pose = field(default_factory=Pose)
    scale: Vector3 = field(default_factory=Vector3)
    color: ColorRGBA = field(default_factory=ColorRGBA)
    lifetime: Duration = field(default_factory=Duration)
    frame_locked: bool = False
    points: sequence[Point] = field(default_factory=list)
    colors: sequence[ColorRGBA] = field(default_factory=list)
    text: str = ""
    mesh_resource: str = ""
    mesh_use_embedded_materials: bool = False


@dataclass
@annotate.final
class HumbleMarkerArray(IdlStruct, typename=ros_type("visualization_msgs/msg/MarkerArray")):
    markers: sequence[HumbleMarker] = field(default_factory=list)


# Humble's layouts of names later distros reuse for another layout: checked against components/ros_dds/idl
# (test_types_match_idl.py), by the struct there of the same name in the *_humble package.
HUMBLE_LAYOUTS = {HumbleMarker: "visualization_msgs_humble::msg::dds_::Marker_",
                  HumbleMarkerArray: "visualization_msgs_humble::msg::dds_::MarkerArray_"}


# cdik's own types (idl/cdik_msgs): no ROS package, same naming rules.
@dataclass
@annotate.final
class ParameterUpdateResult(IdlStruct, typename="cdik_msgs::msg::dds_::ParameterUpdateResult_"):
    name: str = ""
    successful: bool = False
    reason: str = ""
    requested_value: ParameterValue = field(default_factory=ParameterValue)
    value: ParameterValue = field(default_factory=ParameterValue)
    request_writer_guid: array[uint8, 16] = field(default_factory=lambda: [0] * 16)
    request_sequence_number: int64 = 0


@dataclass
@annotate.final
class ChainStatus(IdlStruct, typename="cdik_msgs::msg::dds_::ChainStatus_"):
    chain: str = ""
    min_distance: float64 = 0.0
    closest_pair: str = ""
    constraints_active: bool = False
    contact_count: uint32 = 0
    pgs_iterations: uint32 = 0
    pgs_residual: float64 = 0.0
    min_self_distance: float64 = 0.0
    closest_self_pair: str = ""
    target_valid: bool = False
    position_error_m: float64 = 0.0
    orientation_error_rad: float64 = 0.0
    condition: str = ""
    blocking_pair: str = ""
    beyond_reach_m: float64 = 0.0
    condition_episodes: uint32 = 0


STATUS_STATES = {0: "STARTING", 1: "TRACKING", 2: "HOLDING", 3: "FAULT", 4: "STOPPED"}


@dataclass
@annotate.final
class Status(IdlStruct, typename="cdik_msgs::msg::dds_::Status_"):
    header: Header = field(default_factory=Header)
    state: uint8 = 0
    chains: sequence[ChainStatus] = field(default_factory=list)
    ik_time_us: float64 = 0.0
    cds_time_us: float64 = 0.0
    cycle_time_us: float64 = 0.0
    cycle_count: uint64 = 0
    overrun_count: uint64 = 0
    deadline_miss_count: uint64 = 0
    map_age_s: float64 = 0.0
    last_rejected_input: str = ""
    last_rejection_reason: str = ""
    command_deadline_miss_count: uint64 = 0
    rejected_input_count: uint64 = 0
    wakeup_jitter_p99_us: float64 = 0.0
    wakeup_jitter_max_us: float64 = 0.0
    publish_time_us: float64 = 0.0
    step_status: str = ""
    hold_reason: str = ""
    parameter_change: uint64 = 0
    parameter_received_cycle: uint64 = 0
    parameter_adopted_cycle: uint64 = 0
    parameter_adoption_delay_us: float64 = 0.0
    map_version: uint64 = 0
    map_stale: bool = False
    map_write_to_use_ms: float64 = 0.0


# --- QoS: ROS 2's presets (rmw_qos_profile_*), all with XCDR1 -------------------------------------------------


def _qos(*policies):
    return Qos(*policies, Policy.DataRepresentation(use_cdrv0_representation=True))


def _deadline(deadline_s):
    return [Policy.Deadline(duration(seconds=deadline_s))] if deadline_s else []


def sensor_data_qos(depth=5, deadline_s=None):
    """rclpy qos_profile_sensor_data: BEST_EFFORT, VOLATILE, KEEP_LAST 5 (optionally a deadline)."""
    return _qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(depth),
                *_deadline(deadline_s))


def default_qos(depth=10, deadline_s=None):
    """rclpy QoSProfile(depth=10), the default for topics and services: RELIABLE, VOLATILE, KEEP_LAST."""
    return _qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
                Policy.History.KeepLast(depth), *_deadline(deadline_s))


def latched_qos(depth=1):
    """A latched topic (octomap_server's maps): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1."""
    return _qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.TransientLocal,
                Policy.History.KeepLast(depth))


def parameter_events_qos():
    """rmw_qos_profile_parameter_events: RELIABLE, VOLATILE, KEEP_LAST 1000."""
    return default_qos(1000)


def services_qos():
    """rmw_qos_profile_services_default: RELIABLE, VOLATILE, KEEP_LAST 10."""
    return default_qos(10)


# --- A ROS 2 service client as rmw_cyclonedds makes one ------------------------------------------------------

# rmw_cyclonedds numbers the requests of all clients of a process from one counter, starting at 1.
_next_request_sequence = itertools.count(1)


class ServiceClient:
    """A client of service `service` of node `node_fqn`, on the wire as rmw_cyclonedds's (rmw_node.cpp,
    rmw_send_request / rmw_take_response): a request writer on rq/<node>/<service>Request and a reply reader on
    rr/<node>/<service>Reply, services QoS, the types of WITH_REQUEST_HEADER. Every request carries {guid, seq}:
    the guid is the request writer's instance handle unless one is given; seq counts the process's requests from
    1, so clients of different processes use the same numbers and only the guid tells them apart. Every client's
    reader receives every reply of the service, so a reply is this client's only when its header echoes this
    guid (rmw_take_response's filter) and the sequence number of the request waited for (what rclpy matches to
    the pending call). Any other reply is taken off the reader and dropped, as there, and kept in `not_taken` so
    that tests can see what was refused. cdik writes its replies to rmw_fastrtps clients of the same service
    (plain, no header) on the same reply writer, so they reach this reader too: Cyclone DDS itself drops those
    that do not parse as this layout (it logs "deserialization ... failed"), and one that happens to parse
    carries a header no client sent."""

    def __init__(self, participant, node_fqn, service, request_type, response_type, guid=None,
                 sequence_numbers=None):
        assert request_type in WITH_REQUEST_HEADER and response_type in WITH_REQUEST_HEADER
        prefix = node_fqn.strip("/")
        self.request_type = request_type
        self.writer = DataWriter(participant, Topic(participant, f"rq/{prefix}/{service}Request", request_type),
                                 qos=services_qos())
        self.reader = DataReader(participant, Topic(participant, f"rr/{prefix}/{service}Reply", response_type),
                                 qos=services_qos())
        # The Python binding reports the (uint64) instance handle as a signed int: as bits, it is the same guid.
        self.guid = self.writer.instance_handle % 2**64 if guid is None else guid
        # rmw_cyclonedds's process-wide counter; a test that stands for several processes gives each its own.
        self.sequence_numbers = _next_request_sequence if sequence_numbers is None else sequence_numbers
        self.not_taken = []

    def matched(self):
        """True once both endpoints have matched the server's (its reply waits for its own writer's match)."""
        return (self.writer.get_publication_matched_status().current_count > 0 and
                self.reader.get_subscription_matched_status().current_count > 0)

    def send(self, **fields):
        """Writes one request (the ROS fields as keywords); returns its sequence number."""
        seq = next(self.sequence_numbers)
        self.writer.write(self.request_type(guid=self.guid, seq=seq, **fields))
        return seq

    def take_reply(self, seq, timeout_s, idle=None):
        """The reply to request `seq`, None when none came within timeout_s. `idle` runs between polls."""
        deadline = time.monotonic() + timeout_s
        mine = None
        while mine is None and time.monotonic() < deadline:
            for sample in self.reader.take(N=16):
                if isinstance(sample, InvalidSample):
                    continue  # an instance-state notice (e.g. the server's writer went away), not a reply
                if mine is None and sample.guid == self.guid and sample.seq == seq:
                    mine = sample
                else:
                    self.not_taken.append(sample)
            if mine is None:
                if idle is not None:
                    idle()
                time.sleep(0.002)
        return mine

    def call(self, timeout_s, **fields):
        """send() and take_reply(): the reply, or None."""
        return self.take_reply(self.send(**fields), timeout_s)
