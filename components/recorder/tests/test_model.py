"""The recorder's model without DDS on the wire: the IDL read back, the schemas, the QoS metadata, the stamps.

- Every struct of idl/ becomes a Cyclone type that encodes exactly as tests/interop/ros2_types.py's hand-written
  ROS 2 types do (the interop suite's reference encoding), and decodes their bytes back to equal values.
- Every schema is one mcap-ros2-support can build a decoder from, in rosbag2's layout (each dependency once,
  the delimiter line, `MSG: pkg/Type`), and decodes an encoded default message of its type.
- offered_qos_profiles round-trips and reads rosbag2's Jazzy string form too; the replay's offer follows rosbag2.
- A leading header stamp is read and rewritten in place, either byte order.
"""
import dataclasses

import pytest
import yaml
from cyclonedds.core import Policy, Qos
from cyclonedds.util import duration
from mcap_ros2._dynamic import generate_dynamic

import recorder_support  # noqa: F401  (sys.path)
import ros2_types
from cdik_recorder import qos_profiles, stamps
from cdik_recorder.dds_types import DdsTypes
from cdik_recorder.idl_model import IdlError, TypeRegistry, _Parser
from cdik_recorder.locations import default_idl_roots
from cdik_recorder.msg_schema import DELIMITER, full_text
from msg_fields import sections


@pytest.fixture(scope="module")
def registry():
    return TypeRegistry.load(*default_idl_roots())


def reference_types():
    """ros2_types' ROS 2 message types (services with rmw_cyclonedds's request header are wire layouts, not
    ROS types; Gid is Jazzy's 16 bytes, as idl/)."""
    return [value for value in vars(ros2_types).values()
            if isinstance(value, type) and hasattr(value, "__idl_typename__") and "::msg::" in value.__idl_typename__]


def sample_of(cls):
    """A sample with every field set to something that is not its default (so an order error shows)."""
    values = {}
    for f in dataclasses.fields(cls):
        default = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
        if isinstance(default, bool):
            values[f.name] = True
        elif isinstance(default, int):
            values[f.name] = 7
        elif isinstance(default, float):
            values[f.name] = 0.25
        elif isinstance(default, str):
            values[f.name] = "abc"
        elif isinstance(default, list) and default and isinstance(default[0], int):
            values[f.name] = [3] * len(default)
        elif dataclasses.is_dataclass(default):
            values[f.name] = sample_of(type(default))
    return cls(**values)


def test_the_idl_types_encode_as_the_reference_ros2_types(registry):
    """ros2_types' Humble* classes are Humble's layouts under the same DDS name: compared with --ros-distro
    humble's types (idl/ with components/ros_dds/idl laid over it), the others with idl/'s."""
    types = DdsTypes(registry)
    humble = DdsTypes(TypeRegistry.load(*default_idl_roots("humble")))
    compared = []
    for reference in reference_types():
        struct = registry.structs.get(reference.__idl_typename__)
        assert struct is not None, f"{reference.__idl_typename__} is not in idl/"
        ours = (humble if reference.__name__.startswith("Humble") else types)[struct.dds_name]
        sample = sample_of(reference)
        data = sample.serialize()
        decoded = ours.deserialize(data)
        assert decoded.serialize() == data, struct.dds_name
        compared.append(struct.ros_name)
    assert len(compared) >= 15, compared
    # A default of every type (the visual topics' too) encodes: no type is left unbuildable.
    for dds_name in registry.structs:
        assert types[dds_name]().serialize()[:2] == b"\x00\x01"


def test_every_schema_is_rosbag2_s_layout_and_decodes(registry):
    types = DdsTypes(registry)
    for dds_name, struct in registry.structs.items():
        text = full_text(registry, dds_name)
        parts = sections(text)
        names = [name for name in parts if name]
        assert len(names) == len(set(names)), f"{struct.ros_name}: a dependency twice"
        assert text.count(DELIMITER) == len(names)
        decoder = generate_dynamic(struct.ros_name, text)[struct.ros_name]
        decoder(types[dds_name]().serialize())
    # The documented shape, on a type with nested dependencies.
    pose = full_text(registry, "geometry_msgs::msg::dds_::PoseStamped_")
    assert pose == ("std_msgs/Header header\ngeometry_msgs/Pose pose\n\n" + DELIMITER + "MSG: geometry_msgs/Pose\n"
                    "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n\n" + DELIMITER +
                    "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n\n" + DELIMITER +
                    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n\n" + DELIMITER +
                    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\n" + DELIMITER +
                    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n")


def test_unsupported_idl_is_refused_with_its_file(tmp_path):
    with pytest.raises(IdlError, match="bad.idl.*'union' is not supported"):
        _Parser(tmp_path / "bad.idl", "module a { union U switch (long) { case 1: long x; }; };").parse()
    with pytest.raises(IdlError, match="appendable"):
        _Parser(tmp_path / "bad.idl", "module a { module msg { module dds_ { @appendable struct T_ { long x; };"
                                      " }; }; };").parse()
    (tmp_path / "a" / "msg").mkdir(parents=True)
    (tmp_path / "a" / "msg" / "T.idl").write_text("module a { module msg { module dds_ { @final struct T_ {"
                                                   " b::msg::dds_::U_ u; }; }; }; };")
    with pytest.raises(IdlError, match="unknown type b::msg::dds_::U_"):
        TypeRegistry.load(tmp_path)


def test_multi_word_types_bounds_and_arrays(tmp_path):
    (tmp_path / "p" / "msg").mkdir(parents=True)
    (tmp_path / "p" / "msg" / "T.idl").write_text(
        "module p { module msg { module dds_ { @final struct T_ { unsigned long long a; long long b; "
        "unsigned short c; string<8> d; sequence<string<4>, 3> e; octet f[4]; sequence<double> g; }; }; }; };")
    registry = TypeRegistry.load(tmp_path)
    assert full_text(registry, "p::msg::dds_::T_") == ("uint64 a\nint64 b\nuint16 c\nstring<=8 d\n"
                                                       "string<=4[<=3] e\nbyte[4] f\nfloat64[] g\n")
    cls = DdsTypes(registry)["p::msg::dds_::T_"]
    value = cls(a=2**63, b=-5, c=9, d="abcd", e=["x", "yz"], f=bytes([1, 2, 3, 4]), g=[0.5])
    assert cls.deserialize(value.serialize()) == value


def test_qos_metadata_round_trips_and_reads_the_jazzy_form():
    offered = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(1),
                  Policy.Deadline(duration(milliseconds=12)))
    profile = qos_profiles.profile_from_qos(offered)
    assert profile["reliability"] == 2 and profile["durability"] == 2 and profile["deadline"] == {
        "sec": 0, "nsec": 12_000_000} and profile["lifespan"] == qos_profiles.RMW_INFINITE
    text = qos_profiles.profiles_yaml([profile])
    assert qos_profiles.parse_profiles(text) == [profile]
    assert list(yaml.safe_load(text)[0]) == ["history", "depth", "reliability", "durability", "deadline", "lifespan",
                                             "liveliness", "liveliness_lease_duration",
                                             "avoid_ros_namespace_conventions"]
    jazzy = ("- history: unknown\n  depth: 0\n  reliability: reliable\n  durability: transient_local\n"
             "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n"
             "    nsec: 854775807\n  liveliness: automatic\n  liveliness_lease_duration:\n    sec: 9223372036\n"
             "    nsec: 854775807\n  avoid_ros_namespace_conventions: false\n")
    parsed = qos_profiles.parse_profiles(jazzy)[0]
    assert (parsed["history"], parsed["reliability"], parsed["durability"], parsed["liveliness"]) == (3, 1, 1, 1)
    replay = qos_profiles.replay_profile([parsed])
    assert (replay["history"], replay["depth"]) == (1, 10)  # unknown history: ROS 2's default depth
    assert "TransientLocal" in str(qos_profiles.writer_qos(replay))
    # Publishers that disagree on a policy that matters for matching: ROS 2's default profile.
    assert qos_profiles.replay_profile([profile, parsed])["reliability"] == 1
    # The reader: RELIABLE / TRANSIENT_LOCAL only when every publisher offers it.
    assert "BestEffort" in str(qos_profiles.reader_qos([profile, parsed]))
    assert "TransientLocal" in str(qos_profiles.reader_qos([parsed]))


def test_header_stamps_in_place(registry):
    pose = ros2_types.PoseStamped(header=ros2_types.Header(stamp=ros2_types.Time(sec=12, nanosec=345), frame_id="w"))
    data = pose.serialize()
    assert stamps.has_leading_stamp(registry, "geometry_msgs::msg::dds_::PoseStamped_")
    assert stamps.has_leading_stamp(registry, "rcl_interfaces::msg::dds_::ParameterEvent_")
    assert not stamps.has_leading_stamp(registry, "tf2_msgs::msg::dds_::TFMessage_")
    assert stamps.read_stamp_ns(data) == 12_000_000_345
    moved = ros2_types.PoseStamped.deserialize(stamps.with_stamp(data, 99_000_000_001))
    assert (moved.header.stamp.sec, moved.header.stamp.nanosec, moved.header.frame_id) == (99, 1, "w")
    big_endian = b"\x00\x00\x00\x00" + (3).to_bytes(4, "big") + (4).to_bytes(4, "big")
    assert stamps.read_stamp_ns(big_endian) == 3_000_000_004
    assert stamps.read_stamp_ns(stamps.with_stamp(big_endian, 5_000_000_006)) == 5_000_000_006
