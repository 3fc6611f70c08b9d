"""Cyclone DDS Python types built at run time from the IDL model, one per struct of idl/.

Why at run time: a topic whose type appears in idl/ tomorrow (the visual topics) is recorded and replayed with no
generated or hand-written code. Each class is an `@final` IdlStruct under the struct's DDS name, members in IDL
order, so on the wire it is what rosidl + rmw_cyclonedds make of the same type (XCDR1). Every member has a
default (zero, empty, nested default), so offline writers (cdik-track-to-mcap) can fill only what they know.
"""
import dataclasses

import cyclonedds.idl.annotations as annotate
from cyclonedds.idl import IdlMeta, IdlStruct
from cyclonedds.idl import types as t

_PRIMITIVE_TYPES = {
    "boolean": bool, "octet": t.byte, "char": t.char, "wchar": t.wchar, "int8": t.int8, "uint8": t.uint8,
    "int16": t.int16, "uint16": t.uint16, "int32": t.int32, "uint32": t.uint32, "int64": t.int64,
    "uint64": t.uint64, "float": t.float32, "double": t.float64,
}
_PRIMITIVE_DEFAULTS = {"boolean": False, "float": 0.0, "double": 0.0, "char": "\0"}


class DdsTypes:
    """The Python class of every struct of a TypeRegistry, built on first use and cached."""

    def __init__(self, registry):
        self.registry = registry
        self._classes = {}

    def __getitem__(self, dds_name):
        if dds_name not in self._classes:
            self._classes[dds_name] = self._build(dds_name)
        return self._classes[dds_name]

    def for_ros_name(self, ros_name):
        struct = self.registry.get(ros_name)
        if struct is None:
            raise KeyError(f"type {ros_name} is not in the IDL folders {self.registry.roots}")
        return self[struct.dds_name]

    def _element(self, field_type):
        if field_type.is_struct:
            return self[field_type.base]
        if field_type.base in ("string", "wstring"):
            return t.bounded_str[field_type.string_bound] if field_type.string_bound is not None else str
        return _PRIMITIVE_TYPES[field_type.base]

    def _annotation(self, field_type):
        element = self._element(field_type)
        if field_type.sequence:
            return t.sequence[element, field_type.sequence_bound] if field_type.sequence_bound else t.sequence[element]
        if field_type.array_size is not None:
            return t.array[element, field_type.array_size]
        return element

    def _default(self, field_type):
        if field_type.sequence:
            return dataclasses.field(default_factory=list)
        if field_type.array_size is not None:
            size, single = field_type.array_size, self._scalar_default(field_type)
            return dataclasses.field(default_factory=lambda: [single() for _ in range(size)])
        single = self._scalar_default(field_type)
        return dataclasses.field(default_factory=single)

    def _scalar_default(self, field_type):
        if field_type.is_struct:
            return self[field_type.base]
        if field_type.base in ("string", "wstring"):
            return str
        value = _PRIMITIVE_DEFAULTS.get(field_type.base, 0)
        return lambda: value

    def _build(self, dds_name):
        struct = self.registry.structs.get(dds_name)
        if struct is None:
            raise KeyError(f"type {dds_name} is not in the IDL folders {self.registry.roots}")
        class_name = dds_name.replace("::", "_")
        namespace = IdlMeta.__prepare__(class_name, (IdlStruct,), typename=dds_name)
        for member in struct.members:
            namespace["__annotations__"][member.name] = self._annotation(member.type)
            namespace[member.name] = self._default(member.type)
        cls = IdlMeta(class_name, (IdlStruct,), namespace, typename=dds_name)
        cls = annotate.final(cls)
        return dataclasses.dataclass(cls)
