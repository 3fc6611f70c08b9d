"""The recorder's schemas against the real ROS 2 message definitions, field for field.

The schema of each recorded type is derived from idl/ (msg_schema.py); here every type that the real Humble and
Jazzy builds in ../shared/ros2-*/ define (share/<pkg>/msg/<T>.msg) is compared with them: the same fields, in
the same order, with the same types (constants and comments are not on the wire and not compared; defaults
neither). Humble is compared with the Humble layouts laid over idl/ (cdik-record --ros-distro humble), Jazzy
with idl/ itself. cdik_msgs is compared with its ROS 2 interface package in components/msgs/ros2. Every section
of each full schema (the dependencies rosbag2 appends) is compared too. Skips when ../shared is absent.
"""
import sys

import pytest

import recorder_support as support
from cdik_recorder.idl_model import TypeRegistry
from cdik_recorder.locations import default_idl_roots
from cdik_recorder.msg_schema import full_text, own_text, short_name
from msg_fields import fields, sections

sys.path.insert(0, str(support.SOURCE_DIR / "tests" / "ros2"))
import ros2_support  # noqa: E402


def without_defaults(parsed):
    return [(type_, name) for type_, name, _ in parsed]


def compare(registry, msg_dir_of):
    """{ros name: problem} over every struct whose .msg `msg_dir_of(package)` has; and the names compared."""
    problems, compared = {}, []
    for dds_name, struct in sorted(registry.structs.items()):
        package, _, name = struct.ros_name.split("/")
        msg_dir = msg_dir_of(package)
        if msg_dir is None or not (msg_dir / f"{name}.msg").is_file():
            continue
        real = without_defaults(fields((msg_dir / f"{name}.msg").read_text(), package))
        ours = without_defaults(fields(own_text(registry, dds_name), package))
        compared.append(struct.ros_name)
        if real != ours:
            problems[struct.ros_name] = {"real": real, "schema": ours}
            continue
        # The full schema: every appended section is the named type's own text.
        for section, text in sections(full_text(registry, dds_name)).items():
            if section is not None:
                dependency = registry.get(section)
                assert dependency is not None and short_name(dependency.dds_name) == section
                assert text.rstrip("\n") == own_text(registry, dependency.dds_name).rstrip("\n"), section
    return problems, compared


@pytest.mark.parametrize("distro", ros2_support.DISTROS)
def test_schemas_equal_the_real_ros2_definitions(distro):
    archive = ros2_support.tarball(distro)
    if archive is None:
        pytest.skip(f"no ROS 2 {distro} build in {ros2_support.shared_dir()}")
    share = ros2_support.unpack(distro, archive) / "share"
    registry = TypeRegistry.load(*default_idl_roots(distro))
    problems, compared = compare(registry, lambda package: share / package / "msg"
                                 if (share / package / "msg").is_dir() else None)
    absent = sorted(s.ros_name for s in registry.structs.values()
                    if s.ros_name not in compared and not s.ros_name.startswith("cdik_msgs/"))
    print(f"{distro}: {len(compared)} types equal field for field; not in this build: {absent}")
    assert not problems, problems
    assert len(compared) >= 20, compared


def test_cdik_msgs_schemas_equal_its_ros2_package():
    msg_dir = support.SOURCE_DIR / "components" / "msgs" / "ros2" / "cdik_msgs" / "msg"
    registry = TypeRegistry.load(*default_idl_roots())
    problems, compared = compare(registry, lambda package: msg_dir if package == "cdik_msgs" else None)
    assert not problems, problems
    assert sorted(compared) == sorted(f"cdik_msgs/msg/{p.stem}" for p in msg_dir.glob("*.msg"))
