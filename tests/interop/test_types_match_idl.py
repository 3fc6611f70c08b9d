"""The Python ROS 2 types (ros2_types.py) against cdik's IDL (idl/), member by member.

ros2_types.py is written from the ROS message definitions, independently of idl/. A @final struct whose members
differ on the two sides does not match on the wire (or decodes garbage), so a drift on either side (a field added
to cdik_msgs/Status, a ROS type written wrongly) fails here, by name, instead of as a silent non-match in the
process tests. The service types with rmw_cyclonedds's request header are checked as that header followed by
the idl/ struct (see REQUEST_HEADER).
"""
import os
import re
import sys
import typing
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ros2_types  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402

SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", Path(__file__).resolve().parents[2]))

IDL_PRIMITIVES = {"double": "float64", "float": "float32", "boolean": "bool", "string": "str", "octet": "byte",
                  "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16", "int32": "int32",
                  "uint32": "uint32", "int64": "int64", "uint64": "uint64"}


def idl_structs(root=SOURCE_DIR / "idl"):
    """{'pkg::msg::dds_::T_': [(member, normalised type), ...]} from every IDL file under root."""
    structs = {}
    for path in sorted(root.rglob("*.idl")):
        text = re.sub(r"/\*.*?\*/", "", path.read_text(), flags=re.S)
        text = re.sub(r"//[^\n]*", "", text)
        modules = []
        current = None
        for token in re.findall(r"module\s+\w+\s*\{|struct\s+\w+\s*\{|\};|[^;{}]+;", text):
            token = token.strip()
            if token.startswith("module"):
                modules.append(token.split()[1].rstrip("{"))
            elif token.startswith("struct"):
                current = "::".join(modules + [token.split()[1].rstrip("{")])
                structs[current] = []
            elif token == "};":
                if current is not None:
                    current = None
                elif modules:
                    modules.pop()
            elif current is not None and not token.startswith("#"):
                member = re.match(r"(?:@\w+\s+)*(.+?)\s+(\w+)\s*(\[\s*(\d+)\s*\])?\s*;$", token)
                assert member, f"{path}: cannot read member '{token}'"
                kind = normalise_idl(member.group(1).replace(" ", ""))
                if member.group(4):
                    kind = f"array[{kind},{member.group(4)}]"
                structs[current].append((member.group(2), kind))
    return structs


def normalise_idl(kind):
    if kind.startswith("sequence<"):
        return f"sequence[{normalise_idl(kind[len('sequence<'):-1])}]"
    if kind.startswith("string<"):
        return f"str<={kind[len('string<'):-1]}"
    return IDL_PRIMITIVES.get(kind, kind)


def normalise_python(hint):
    """The same normal form from a cyclonedds annotation."""
    if hint is str:
        return "str"
    if hint is bool:
        return "bool"
    if isinstance(hint, type) and issubclass(hint, IdlStruct):
        return hint.__idl_typename__.replace(".", "::")
    meta = typing.get_args(hint)
    if meta:  # Annotated[base, idl-meta]
        spec = meta[1]
        name = type(spec).__name__
        if name == "sequence":
            return f"sequence[{normalise_python(spec.subtype)}]"
        if name == "bounded_str":
            return f"str<={spec.max_length}"
        if name == "array":
            return f"array[{normalise_python(spec.subtype)},{spec.length}]"
        if isinstance(spec, str):
            return spec
    raise AssertionError(f"unknown annotation {hint!r}")


# rmw_cyclonedds's request header, in the normal form: the first two members of each type of
# ros2_types.WITH_REQUEST_HEADER. Those types are a wire layout of the service types (the header, then the ROS
# fields, under the service type's DDS name), not a ROS type, so idl/ has no struct equal to them; they are checked
# as this header followed by the idl/ struct of their name. Only the registry exempts a type from the plain
# comparison: a header type missing from it fails there (its first members are not in idl/).
REQUEST_HEADER = [("guid", "uint64"), ("seq", "int64")]

PYTHON_TYPES = [c for c in vars(ros2_types).values()
                if isinstance(c, type) and issubclass(c, IdlStruct) and c is not IdlStruct]
PLAIN_TYPES = [c for c in PYTHON_TYPES
               if c not in ros2_types.WITH_REQUEST_HEADER and c not in ros2_types.HUMBLE_LAYOUTS]


def members_and_idl(python_type):
    """(the Python type's members in the normal form, the idl/ struct of its DDS name)."""
    structs = idl_structs()
    name = python_type.__idl_typename__.replace(".", "::")
    assert name in structs, f"{name}: no such struct in idl/ (known: {sorted(structs)})"
    assert python_type.__idl_annotations__.get("extensibility") == "final", f"{name} must be @final"
    hints = typing.get_type_hints(python_type, include_extras=True)
    return [(member, normalise_python(hint)) for member, hint in hints.items()], structs[name]


@pytest.mark.parametrize("python_type", PLAIN_TYPES, ids=lambda c: c.__name__)
def test_python_type_equals_idl(python_type):
    python_members, idl_members = members_and_idl(python_type)
    assert python_members == idl_members, f"{python_type.__name__}: tests/interop/ros2_types.py differs from idl/"


@pytest.mark.parametrize("python_type", ros2_types.WITH_REQUEST_HEADER, ids=lambda c: c.__name__)
def test_service_type_with_header_is_the_header_then_the_idl(python_type):
    assert python_type in PYTHON_TYPES, f"{python_type.__name__} is not an IdlStruct of ros2_types.py"
    assert "::srv::dds_::" in python_type.__idl_typename__, "only service types carry the request header"
    python_members, idl_members = members_and_idl(python_type)
    assert python_members[:2] == REQUEST_HEADER, f"{python_type.__name__}: not rmw_cyclonedds's request header"
    assert python_members[2:] == idl_members, f"{python_type.__name__}: the fields after the header differ from idl/"


@pytest.mark.parametrize("python_type", list(ros2_types.HUMBLE_LAYOUTS), ids=lambda c: c.__name__)
def test_humble_layout_equals_its_idl(python_type):
    """Humble's layouts (same DDS name as the idl/ type, other members) against components/ros_dds/idl. Nested
    types are compared by DDS name: Humble's Marker inside its MarkerArray has the standard name."""
    structs = idl_structs(SOURCE_DIR / "components" / "ros_dds" / "idl")
    idl_name = ros2_types.HUMBLE_LAYOUTS[python_type]
    assert idl_name in structs, f"{idl_name}: no such struct in components/ros_dds/idl"
    hints = typing.get_type_hints(python_type, include_extras=True)
    python_members = [(member, normalise_python(hint)) for member, hint in hints.items()]
    idl_members = [(member, kind.replace("visualization_msgs_humble::", "visualization_msgs::"))
                   for member, kind in structs[idl_name]]
    assert python_members == idl_members, f"{python_type.__name__} differs from {idl_name}"
