"""The project's IDL contracts (idl/<pkg>/<kind>/*.idl) read into a small type model.

Why a parser of our own: the recorder must know every type cdik puts on the wire, including types that other
components add later (tf2_msgs, visualization_msgs, ...), without code per type, and it needs two things from
each: a Cyclone DDS Python type (to open a reader or writer on the topic) and the ROS 2 `.msg` text (the MCAP
schema). The cyclonedds wheel's own `idlc` (with its Python backend) crashes on start-up in the pinned version,
and it would give only the first of the two anyway. The IDL in idl/ is the rosidl subset: modules, `@final`
structs, members of primitive, string (optionally bounded), struct, `sequence<T[, N]>` and fixed-array types;
anything else is refused with the file and the construct, so a new kind of IDL cannot be recorded wrongly.
"""
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

# IDL primitive type -> canonical IDL 4 name (the multi-word CORBA spellings included).
PRIMITIVES = {
    "boolean": "boolean", "octet": "octet", "char": "char", "wchar": "wchar",
    "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32",
    "int64": "int64", "uint64": "uint64", "float": "float", "double": "double",
    "short": "int16", "unsigned short": "uint16", "long": "int32", "unsigned long": "uint32",
    "long long": "int64", "unsigned long long": "uint64",
}


@dataclass(frozen=True)
class FieldType:
    """One member's type: a primitive, a string or a struct, possibly in a sequence or a fixed array."""
    base: str                        # canonical primitive name, "string", "wstring", or a struct's DDS name
    string_bound: Optional[int] = None   # string<N>
    sequence: bool = False
    sequence_bound: Optional[int] = None  # sequence<T, N>
    array_size: Optional[int] = None      # T name[N]

    @property
    def is_struct(self):
        return self.base not in PRIMITIVES.values() and self.base not in ("string", "wstring")


@dataclass(frozen=True)
class Member:
    name: str
    type: FieldType


@dataclass
class Struct:
    """A struct of idl/: its DDS name (pkg::msg::dds_::T_), its ROS name (pkg/msg/T) and members in order."""
    dds_name: str
    members: List[Member]
    source: Path
    extensibility: str = "final"

    @property
    def ros_name(self):
        return dds_to_ros_name(self.dds_name)


def dds_to_ros_name(dds_name):
    """pkg::msg::dds_::T_ -> pkg/msg/T (the ROS 2 naming rule; ../shared/NOTES-ros2-wire.md)."""
    parts = dds_name.split("::")
    if len(parts) != 4 or parts[2] != "dds_" or not parts[3].endswith("_"):
        raise ValueError(f"{dds_name} is not a ROS 2 DDS type name (pkg::kind::dds_::T_)")
    return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"


def ros_to_dds_name(ros_name):
    """pkg/msg/T (or pkg/T) -> pkg::msg::dds_::T_."""
    parts = ros_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3:
        raise ValueError(f"{ros_name} is not a ROS 2 type name (pkg/msg/T)")
    return f"{parts[0]}::{parts[1]}::dds_::{parts[2]}_"


class IdlError(ValueError):
    pass


_TOKEN = re.compile(r"\s*(::|[A-Za-z_][A-Za-z0-9_]*|\d+|@|[{}();<>,\[\]=\"]|\S)")


def _strip(text):
    """The IDL without comments and preprocessor lines (include guards and #include: every file is loaded)."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))


def _tokens(text):
    position, out = 0, []
    text = text.rstrip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match:
            break
        out.append(match.group(1))
        position = match.end()
    return out


class _Parser:
    def __init__(self, path, text):
        self.path = path
        self.tokens = _tokens(_strip(text))
        self.at = 0
        self.structs = []

    def fail(self, what):
        context = " ".join(self.tokens[max(0, self.at - 4):self.at + 4])
        raise IdlError(f"{self.path}: {what} (near '{context}')")

    def peek(self, offset=0):
        index = self.at + offset
        return self.tokens[index] if index < len(self.tokens) else None

    def take(self, expected=None):
        token = self.peek()
        if token is None:
            self.fail(f"unexpected end, expected {expected or 'more'}")
        if expected is not None and token != expected:
            self.fail(f"expected '{expected}', found '{token}'")
        self.at += 1
        return token

    def annotations(self):
        found = {}
        while self.peek() == "@":
            self.take("@")
            name = self.take()
            value = None
            if self.peek() == "(":
                depth, parts = 0, []
                while True:
                    token = self.take()
                    depth += token == "("
                    depth -= token == ")"
                    parts.append(token)
                    if depth == 0:
                        break
                value = " ".join(parts[1:-1])
            found[name] = value
        return found

    def parse(self):
        self.definitions([])
        return self.structs

    def definitions(self, scope, until=None):
        while self.peek() is not None and self.peek() != until:
            notes = self.annotations()
            keyword = self.take()
            if keyword == "module":
                name = self.take()
                self.take("{")
                self.definitions(scope + [name], until="}")
                self.take("}")
                self.take(";")
            elif keyword == "struct":
                self.struct(scope, notes)
            else:
                self.fail(f"'{keyword}' is not supported by the recorder's IDL reader (modules and structs only)")

    def struct(self, scope, notes):
        name = self.take()
        if self.peek() == ":":
            self.fail("struct inheritance is not supported")
        self.take("{")
        members = []
        while self.peek() != "}":
            self.annotations()  # member annotations (@default, @key, ...) change nothing on the wire here
            member_type = self.type_spec()
            member_name = self.take()
            array_size = None
            if self.peek() == "[":
                self.take("[")
                array_size = int(self.take())
                self.take("]")
                if self.peek() == "[":
                    self.fail("multi-dimensional arrays are not supported")
            self.take(";")
            if array_size is not None:
                member_type = FieldType(member_type.base, member_type.string_bound, member_type.sequence,
                                        member_type.sequence_bound, array_size)
            members.append(Member(member_name, member_type))
        self.take("}")
        self.take(";")
        extensibility = "final" if "final" in notes else "appendable" if "appendable" in notes else (
            "mutable" if "mutable" in notes else notes.get("extensibility", "final") or "final")
        if extensibility != "final":
            self.fail(f"struct {name} is {extensibility}: ROS 2 types are @final (XCDR1)")
        self.structs.append(Struct("::".join(scope + [name]), members, self.path, extensibility))

    def type_spec(self):
        token = self.take()
        if token == "sequence":
            self.take("<")
            element = self.type_spec()
            bound = None
            if self.peek() == ",":
                self.take(",")
                bound = int(self.take())
            self.take(">")
            if element.sequence or element.array_size is not None:
                self.fail("sequences of sequences are not ROS 2 types")
            return FieldType(element.base, element.string_bound, True, bound)
        if token in ("string", "wstring"):
            bound = None
            if self.peek() == "<":
                self.take("<")
                bound = int(self.take())
                self.take(">")
            return FieldType(token, bound)
        if token in ("unsigned", "long"):
            words = [token]
            while self.peek() in ("long", "short") and " ".join(words + [self.peek()]) in PRIMITIVES:
                words.append(self.take())
            name = " ".join(words)
            if name not in PRIMITIVES:
                self.fail(f"unknown type '{name}'")
            return FieldType(PRIMITIVES[name])
        if token in PRIMITIVES:
            return FieldType(PRIMITIVES[token])
        # A scoped struct name: a::b::c (leading :: allowed).
        parts = [] if token == "::" else [token]
        while self.peek() == "::":
            self.take("::")
            parts.append(self.take())
        if not parts or not re.match(r"[A-Za-z_]", parts[0]):
            self.fail(f"unexpected '{token}' where a type was expected")
        return FieldType("::".join(parts))


DISTRO_SUFFIXES = ("_humble", "_jazzy")


def _ros_package_name(dds_name):
    """visualization_msgs_humble::msg::dds_::Marker_ -> visualization_msgs::msg::dds_::Marker_: a package module
    named <pkg>_<distro> (components/ros_dds/idl) holds that distro's layout of <pkg>'s types, which goes on the
    wire under <pkg>'s DDS name."""
    package, _, rest = dds_name.partition("::")
    for suffix in DISTRO_SUFFIXES:
        if package.endswith(suffix):
            return package[:-len(suffix)] + "::" + rest
    return dds_name


def _under_ros_name(struct):
    members = [Member(m.name, FieldType(_ros_package_name(m.type.base), m.type.string_bound, m.type.sequence,
                                        m.type.sequence_bound, m.type.array_size)) if m.type.is_struct else m
               for m in struct.members]
    return Struct(_ros_package_name(struct.dds_name), members, struct.source, struct.extensibility)


@dataclass
class TypeRegistry:
    """Every struct of one or more IDL roots, by DDS name. A later root overrides an earlier one type by type
    (how a Humble layout that kept a later distro's type name, e.g. visualization_msgs/Marker, is chosen)."""
    structs: Dict[str, Struct] = field(default_factory=dict)
    roots: List[Path] = field(default_factory=list)

    @classmethod
    def load(cls, *roots):
        registry = cls()
        for root in roots:
            registry.add_root(Path(root))
        registry.check()
        return registry

    def add_root(self, root):
        if not root.is_dir():
            raise IdlError(f"{root}: no such IDL folder")
        self.roots.append(root)
        for path in sorted(root.rglob("*.idl")):
            if path.parent.name == "srv":
                continue  # service types are not recorded (rosbag2 records topics)
            for struct in _Parser(path, path.read_text()).parse():
                struct = _under_ros_name(struct)
                self.structs[struct.dds_name] = struct

    def check(self):
        """Every struct a member names is known: a recording never meets an unresolvable schema."""
        for struct in self.structs.values():
            for member in struct.members:
                if member.type.is_struct and member.type.base not in self.structs:
                    raise IdlError(f"{struct.source}: {struct.dds_name}.{member.name} names unknown type "
                                   f"{member.type.base}")

    def get(self, name):
        """By DDS name (pkg::msg::dds_::T_) or ROS name (pkg/msg/T, pkg/T)."""
        dds_name = name if "::" in name else ros_to_dds_name(name)
        return self.structs.get(dds_name)

    def dependencies(self, dds_name):
        """The struct names `dds_name` uses directly, in member order, without repeats."""
        seen = []
        for member in self.structs[dds_name].members:
            if member.type.is_struct and member.type.base not in seen:
                seen.append(member.type.base)
        return seen
