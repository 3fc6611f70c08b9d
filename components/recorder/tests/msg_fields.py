"""The fields of a ROS 2 .msg text, for comparing schemas field for field (a test helper).

Comments, blank lines and constants (`TYPE NAME=value`) are left out: none of them is on the wire. Types are
normalised so that two spellings of one wire type compare equal: an unqualified message type is qualified with
the file's package (`Point` in geometry_msgs -> geometry_msgs/Point), `pkg/msg/T` is `pkg/T`, and `char` is
`uint8` (rosidl maps .msg `char` to IDL uint8). Defaults (`float64 w 1.0`) are kept apart.
"""
import re

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
              "int64", "uint64", "string", "wstring"}


def normalise_type(text, package):
    match = re.match(r"^([A-Za-z0-9_/]+)(<=\d+)?(\[[^\]]*\])?$", text)
    if not match:
        raise ValueError(f"not a .msg type: {text}")
    base, bound, array = match.group(1), match.group(2) or "", match.group(3) or ""
    if base == "char":
        base = "uint8"
    elif base not in PRIMITIVES:
        parts = base.split("/")
        base = f"{package}/{parts[0]}" if len(parts) == 1 else f"{parts[0]}/{parts[-1]}"
    return base + bound + array


def fields(text, package):
    """[(type, name, default or None)] of a .msg text."""
    out = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        type_text, rest = line.split(None, 1)
        name_part = rest.strip()
        if "=" in name_part.split()[0] or re.match(r"^[A-Z][A-Z0-9_]*\s*=", name_part):
            continue  # a constant
        pieces = name_part.split(None, 1)
        out.append((normalise_type(type_text, package), pieces[0], pieces[1].strip() if len(pieces) > 1 else None))
    return out


def sections(full_text):
    """A rosbag2 schema split into {type: text}: the first is the top-level type (key None)."""
    parts = re.split(r"\n={80}\nMSG: ([^\n]+)\n", full_text)
    found = {None: parts[0]}
    for name, text in zip(parts[1::2], parts[2::2]):
        found[name] = text
    return found
