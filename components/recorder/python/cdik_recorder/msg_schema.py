"""ROS 2 `.msg` schema text of an IDL struct, laid out as rosbag2 writes an MCAP schema ("ros2msg").

rosbag2_storage_mcap (message_definition_cache.cpp) stores a type's own .msg text, then, for each type it
depends on (in the sorted order of the names the text uses, depth first, each type once), a newline, a line of 80
'=', `MSG: pkg/Type` and that type's text. Readers (mcap-ros2-support, Foxglove, rosbags) parse exactly that. The
text here is derived from the project's IDL (rosidl's mapping run backwards), one `type name` line per field:
constants and comments are not on the wire and not in idl/, so they are not in the schema either.
"""
from .idl_model import dds_to_ros_name

# IDL primitive -> .msg primitive (rosidl_adapter's mapping; `char` and `uint8` are one on the wire).
MSG_PRIMITIVES = {
    "boolean": "bool", "octet": "byte", "char": "char", "int8": "int8", "uint8": "uint8", "int16": "int16",
    "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
    "float": "float32", "double": "float64", "string": "string", "wstring": "wstring",
}
DELIMITER = "=" * 80 + "\n"


def short_name(dds_name):
    """pkg::msg::dds_::T_ -> pkg/T, how a .msg file names another type (and rosbag2 its dependency)."""
    pkg, _, name = dds_to_ros_name(dds_name).split("/")
    return f"{pkg}/{name}"


def field_type_text(field_type):
    """The .msg spelling of one member's type: float64, string<=256, geometry_msgs/Point[], uint8[16], ..."""
    if field_type.is_struct:
        text = short_name(field_type.base)
    else:
        text = MSG_PRIMITIVES[field_type.base]
        if field_type.string_bound is not None:
            text += f"<={field_type.string_bound}"
    if field_type.sequence:
        text += f"[<={field_type.sequence_bound}]" if field_type.sequence_bound is not None else "[]"
    elif field_type.array_size is not None:
        text += f"[{field_type.array_size}]"
    return text


def own_text(registry, dds_name):
    """The .msg text of one struct alone."""
    struct = registry.structs[dds_name]
    return "".join(f"{field_type_text(m.type)} {m.name}\n" for m in struct.members)


def full_text(registry, dds_name):
    """The schema of `dds_name` with its dependencies, as rosbag2_storage_mcap concatenates them."""
    seen = set()

    def append(name):
        result = own_text(registry, name)
        for dependency in sorted(registry.dependencies(name), key=short_name):
            if dependency in seen:
                continue
            seen.add(dependency)
            result += "\n" + DELIMITER + f"MSG: {short_name(dependency)}\n" + append(dependency)
        return result

    return append(dds_name)
