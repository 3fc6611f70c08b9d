"""cdik_msgs as a ROS 2 interface package (cdik_msgs/ beside this file) against cdik's IDL and real ROS 2.

(a) The .msg files equal idl/cdik_msgs/msg/*.idl field for field (names, order, types), trailing comments and the
    state constants included. Pure parsing: runs everywhere, no ROS needed.
(b) For each ROS 2 distro in ../shared: the package builds with plain CMake against the unpacked tree (colcon is
    not in it), `ros2 interface show cdik_msgs/msg/Status` lists the fields, and with the real cdik_node running
    (UDP profile) `ros2 topic echo --once /cdik/status cdik_msgs/msg/Status` decodes a status, on both RMWs.
(c) Jazzy: the RIHS01 type hashes rosidl generated equal what components/ros_dds/type_hash/ros_type_hash.py
    computes from the IDL (skipped while that script does not exist).

The package is built once per distro and session, under the build folder (<build>/ros2-packages/<distro>/), never
in the source tree. Run in a network namespace of its own: tests/ros2/run_ros2_pytest.sh (ctest does).
"""
import json
import re
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]
sys.path.insert(0, str(REPO / "tests" / "ros2"))
import ros2_support as ros2  # noqa: E402

PACKAGE = HERE / "cdik_msgs"
IDL_ROOT = REPO / "idl"
IDL_DIR = IDL_ROOT / "cdik_msgs" / "msg"
TYPE_HASH_SCRIPT = REPO / "components" / "ros_dds" / "type_hash" / "ros_type_hash.py"

# ------------------------------------------------------------------------------------------------ (a) parsing
# Both sides are brought to one normal form, the ROS one: "float64", "string<=8", "pkg/msg/T", "T[]", "T[<=4]",
# "T[16]".

IDL_PRIMITIVES = {
    "double": "float64", "float": "float32", "long double": "float128", "boolean": "bool", "octet": "byte",
    "char": "char", "wchar": "wchar", "string": "string", "wstring": "wstring",
    "short": "int16", "unsigned short": "uint16", "long": "int32", "unsigned long": "uint32",
    "long long": "int64", "unsigned long long": "uint64",
    **{f"{s}int{n}": f"{s}int{n}" for s in ("", "u") for n in (8, 16, 32, 64)},
}
MSG_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
                  "uint32", "int64", "uint64", "string", "wstring"}


def _idl_type(text):
    text = " ".join(text.split())
    if text.startswith("sequence<"):
        inner = text[len("sequence<"):-1]
        element, _, bound = inner.rpartition(",") if re.search(r",\s*\d+\s*$", inner) else (inner, "", "")
        return _idl_type(element) + (f"[<={bound.strip()}]" if bound else "[]")
    match = re.fullmatch(r"(w?string)\s*<\s*(\d+)\s*>", text)
    if match:
        return f"{match.group(1)}<={match.group(2)}"
    if "::" in text:  # pkg::msg::dds_::T_ (the DDS name) -> pkg/msg/T
        parts = [p for p in text.split("::") if p]
        if len(parts) == 4 and parts[2] == "dds_" and parts[3].endswith("_"):
            return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"
        raise AssertionError(f"IDL type '{text}' is not a ROS 2 DDS name pkg::msg::dds_::T_")
    if text not in IDL_PRIMITIVES:
        raise AssertionError(f"unknown IDL type '{text}'")
    return IDL_PRIMITIVES[text]


def parse_idl(path):
    """{'struct': 'Status', 'fields': [(name, type, comment)], 'constants': {NAME: value}} of the one struct in
    the file. Constants come from the file's comment listing ("//   0 STARTING"): IDL has them only as prose."""
    lines = re.sub(r"/\*.*?\*/", "", path.read_text(), flags=re.S).splitlines()
    struct, fields, constants, depth_in_struct = None, [], {}, None
    for line in lines:
        code, _, comment = line.partition("//")
        code, comment = code.strip(), " ".join(comment.split())
        listed = re.fullmatch(r"(\d+)\s+([A-Z][A-Z0-9_]*)\b.*", comment) if not code else None
        if listed and struct is None:
            constants[listed.group(2)] = int(listed.group(1))
        if not code or code.startswith("#"):
            continue
        opened = re.match(r"struct\s+(\w+)\s*\{", code)
        if opened:
            assert struct is None, f"{path.name}: more than one struct (the mirror expects one per file)"
            struct, depth_in_struct = opened.group(1), True
            continue
        if depth_in_struct and code.startswith("}"):
            depth_in_struct = False
            continue
        if depth_in_struct:
            member = re.fullmatch(r"(?:@\w+(?:\([^)]*\))?\s+)*(.+?)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?\s*;", code)
            assert member, f"{path.name}: cannot read member '{code}'"
            kind = _idl_type(member.group(1)) + (f"[{member.group(3)}]" if member.group(3) else "")
            fields.append((member.group(2), kind, comment))
    assert struct and struct.endswith("_"), f"{path.name}: no struct T_ found"
    return {"struct": struct[:-1], "fields": fields, "constants": constants}


def _msg_type(text, package):
    match = re.fullmatch(r"([\w/]+?)(<=\d+)?(\[(?:<=)?\d*\])?", text)
    assert match, f"cannot read .msg type '{text}'"
    base, bound, array = match.group(1), match.group(2) or "", match.group(3) or ""
    if base not in MSG_PRIMITIVES:
        parts = base.split("/")
        if len(parts) == 1:    # a type of this package
            parts = [package, parts[0]]
        if len(parts) == 2:    # pkg/T
            parts = [parts[0], "msg", parts[1]]
        base = "/".join(parts)
    return base + bound + array


def parse_msg(path, package="cdik_msgs"):
    """The same form from a .msg file: fields (name, type, trailing comment) and constants {NAME: (type, value)}."""
    fields, constants = [], {}
    for line in path.read_text().splitlines():
        code, _, comment = line.partition("#")
        code, comment = code.strip(), " ".join(comment.split())
        if not code:
            continue
        constant = re.fullmatch(r"(\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(.+)", code)
        if constant:
            constants[constant.group(2)] = (_msg_type(constant.group(1), package), int(constant.group(3)))
            continue
        field = re.fullmatch(r"(\S+)\s+(\w+)(?:\s+(.+))?", code)
        assert field, f"{path.name}: cannot read '{code}'"
        assert not field.group(3), f"{path.name}: {field.group(2)} has a default value; the IDL has none"
        fields.append((field.group(2), _msg_type(field.group(1), package), comment))
    return {"fields": fields, "constants": constants}


def _differences(idl, msg):
    """Human-readable differences between the IDL's and the .msg's members (empty: equal)."""
    problems = []
    idl_names, msg_names = [f[0] for f in idl["fields"]], [f[0] for f in msg["fields"]]
    for name in idl_names:
        if name not in msg_names:
            problems.append(f"field '{name}' is in the IDL but not in the .msg")
    for name in msg_names:
        if name not in idl_names:
            problems.append(f"field '{name}' is in the .msg but not in the IDL")
    common = [n for n in idl_names if n in msg_names]
    if [n for n in msg_names if n in idl_names] != common:
        problems.append(f"field order differs: IDL {common}, .msg {[n for n in msg_names if n in idl_names]}")
    idl_by, msg_by = {f[0]: f for f in idl["fields"]}, {f[0]: f for f in msg["fields"]}
    for name in common:
        if idl_by[name][1] != msg_by[name][1]:
            problems.append(f"field '{name}': IDL type {idl_by[name][1]}, .msg type {msg_by[name][1]}")
        if idl_by[name][2] != msg_by[name][2]:
            problems.append(f"field '{name}': comment differs: IDL '{idl_by[name][2]}', .msg '{msg_by[name][2]}'")
    msg_constants = {k: v for k, (_, v) in msg["constants"].items()}
    if idl["constants"] != msg_constants:
        problems.append(f"constants differ: IDL comments list {idl['constants']}, .msg has {msg_constants}")
    state = dict((f[0], f[1]) for f in msg["fields"]).get("state")
    for name, (kind, _) in msg["constants"].items():
        if state and kind != state:
            problems.append(f"constant {name} is {kind}, the state field is {state}")
    return problems


IDL_FILES = sorted(IDL_DIR.glob("*.idl"))


def test_every_idl_type_has_a_msg_and_is_built():
    idl_names = {p.stem for p in IDL_FILES}
    msg_names = {p.stem for p in (PACKAGE / "msg").glob("*.msg")}
    assert idl_names == msg_names, (f"IDL types without .msg: {sorted(idl_names - msg_names)}; "
                                    f".msg without IDL: {sorted(msg_names - idl_names)}")
    listed = set(re.findall(r'"msg/(\w+)\.msg"', (PACKAGE / "CMakeLists.txt").read_text()))
    assert listed == msg_names, f"rosidl_generate_interfaces lists {sorted(listed)}, msg/ has {sorted(msg_names)}"


@pytest.mark.parametrize("idl_path", IDL_FILES, ids=lambda p: p.stem)
def test_msg_equals_idl(idl_path):
    idl = parse_idl(idl_path)
    assert idl["struct"] == idl_path.stem, f"{idl_path.name}: struct {idl['struct']}_ in a file named otherwise"
    msg_path = PACKAGE / "msg" / f"{idl_path.stem}.msg"
    assert msg_path.is_file(), f"no {msg_path.relative_to(REPO)} for {idl_path.relative_to(REPO)}"
    problems = _differences(idl, parse_msg(msg_path))
    assert not problems, (f"{msg_path.relative_to(REPO)} differs from {idl_path.relative_to(REPO)}:\n  " +
                          "\n  ".join(problems))


def _swap_lines(text, first, second):
    lines = text.splitlines()
    i, j = (next(n for n, line in enumerate(lines) if line.startswith(p)) for p in (first, second))
    lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines) + "\n"


def test_the_comparison_catches_drift(tmp_path):
    # The checks above are only worth something if they fail on a real difference: change a copy and look.
    original = (PACKAGE / "msg" / "Status.msg").read_text()
    idl = parse_idl(IDL_DIR / "Status.idl")
    cases = {
        "type": (original.replace("uint64 cycle_count", "uint32 cycle_count"), "'cycle_count': IDL type uint64"),
        "name": (original.replace("float64 ik_time_us ", "float64 ik_time_s "), "'ik_time_us' is in the IDL"),
        "order": (_swap_lines(original, "float64 ik_time_us ", "float64 cds_time_us "), "field order differs"),
        "comment": (original.replace("# us, the whole last cycle", "# the cycle"), "comment differs"),
        "constant": (original.replace("FAULT=3", "FAULT=5"), "constants differ"),
    }
    for what, (text, expected) in cases.items():
        changed = tmp_path / f"{what}.msg"
        changed.write_text(text)
        problems = "\n".join(_differences(idl, parse_msg(changed)))
        assert expected in problems, f"{what}: expected '{expected}' among: {problems or 'no differences'}"


# --------------------------------------------------------------------------------------------- (b) real ROS 2

_built = {}  # distro -> install prefix, for this session


def built_package(distro):
    """cdik_msgs built against the distro's tree (once per session; fails with the build log's tail)."""
    build = ros2.require_ros2(distro)
    if distro not in _built:
        work = ros2.build_dir() / "ros2-packages" / distro / "cdik_msgs"
        _built[distro] = ros2.build_ros2_package(build, PACKAGE, work)
    return build, _built[distro]


def _field_names(msg_name):
    return [f[0] for f in parse_msg(PACKAGE / "msg" / f"{msg_name}.msg")["fields"]]


@pytest.mark.parametrize("distro", ros2.DISTROS)
def test_interface_show(distro, tmp_path):
    build, install = built_package(distro)
    env = ros2.Ros2Env(build, "rmw_cyclonedds_cpp", 80, tmp_path, overlays=[install])
    done = env.ros2(["interface", "show", "cdik_msgs/msg/Status"], timeout=30)
    assert done.returncode == 0, f"{done.stdout}\n{done.stderr}"
    # Top-level lines only (nested types are shown indented by a tab).
    shown = [line.split()[1] for line in done.stdout.splitlines()
             if line and not line.startswith(("\t", "#")) and len(line.split()) >= 2 and "=" not in line.split()[1]]
    assert shown == _field_names("Status"), done.stdout
    assert "uint8 STARTING=0" in done.stdout and "uint8 STOPPED=4" in done.stdout, done.stdout
    assert "\tstring chain" in done.stdout, "ChainStatus should be shown nested:\n" + done.stdout
    # The generated Python module loads too (ros2 topic echo needs it).
    check = ros2.run([ros2.DEBIAN_PYTHON, "-c", "from cdik_msgs.msg import Status, ParameterUpdateResult as P; "
                      "print(Status.STOPPED, len(P().request_writer_guid))"], 30, env=env.env)
    assert check.stdout.split() == ["4", "16"], check


def _yaml_scalar(text, key):
    match = re.search(rf"^{key}: (.*)$", text, flags=re.M)
    return match.group(1).strip() if match else None


ECHO_CASES = [(d, r) for d in ros2.DISTROS for r in ros2.RMWS]


@pytest.mark.parametrize("distro,rmw", ECHO_CASES, ids=[f"{d}-{r.split('_')[1]}" for d, r in ECHO_CASES])
def test_topic_echo_status_from_cdik_node(distro, rmw, tmp_path):
    build, install = built_package(distro)
    ros2.require_cdik("cdik_node")
    domain = 81 + ECHO_CASES.index((distro, rmw))  # distinct per case for runs without a namespace
    # No wait for operator poses (5 s by default): the loop runs at once, so the status carries real counters.
    with ros2.CdikNode(domain, tmp_path / "cdik", extra_yaml="startup: {first_pose_wait: 0.0}\n") as node, \
            ros2.Ros2Env(build, rmw, domain, tmp_path / "ros", overlays=[install]) as env:
        ros2.wait_for_output(node.child, r"loop running", 15)
        # --once: the status writer is RELIABLE + TRANSIENT_LOCAL KEEP_LAST 1, so the first sample is the newest.
        done = env.ros2(["topic", "echo", "--once", "/cdik/status", "cdik_msgs/msg/Status"], timeout=30)
        print(f"\n{distro} {rmw}: ros2 topic echo --once /cdik/status (first lines)\n" +
              "\n".join(done.stdout.splitlines()[:12]))
        assert done.returncode == 0, f"rc {done.returncode}\n{done.stdout}\n{done.stderr}\ncdik:\n{node.output()}"
        state, cycles = _yaml_scalar(done.stdout, "state"), _yaml_scalar(done.stdout, "cycle_count")
        assert state is not None and cycles is not None, done.stdout
        assert 0 <= int(state) <= 4, f"state {state}"
        assert int(cycles) > 0, "the loop runs: its cycle count grows\n" + done.stdout
        assert _yaml_scalar(done.stdout, "step_status") == "ok", done.stdout
        assert 0.0 < float(_yaml_scalar(done.stdout, "cycle_time_us")) < 8000.0, "within the 125 Hz period"
        assert re.search(r"^- chain: arm$", done.stdout, flags=re.M), "the ur10e_box chain 'arm':\n" + done.stdout
        sec = re.search(r"^\s+sec: (\d+)$", done.stdout, flags=re.M)
        assert sec and int(sec.group(1)) > 1_600_000_000, "header.stamp should be wall-clock time:\n" + done.stdout
        assert float(_yaml_scalar(done.stdout, "map_write_to_use_ms")) >= -1.0
        assert node.child.poll() is None, f"cdik_node died:\n{node.output()}"


# ------------------------------------------------------------------------------------------- (c) type hashes

def _hashes_from_json(install):
    hashes = {}
    for path in (install / "share" / "cdik_msgs" / "msg").glob("*.json"):
        for entry in json.loads(path.read_text()).get("type_hashes", []):
            hashes[entry["type_name"]] = entry["hash_string"]
    return hashes


def _hashes_from_script():
    """{'cdik_msgs/msg/Status': 'RIHS01_...'} from `ros_type_hash.py --list <idl root>`: any line naming a type
    (ROS or DDS form) and a RIHS01 hash."""
    done = ros2.run([sys.executable, TYPE_HASH_SCRIPT, "--list", IDL_ROOT], 60)
    assert done.returncode == 0, f"{TYPE_HASH_SCRIPT.name} --list failed ({done.returncode}):\n{done.stderr}"
    hashes = {}
    for line in done.stdout.splitlines():
        digest = re.search(r"RIHS01_[0-9a-f]{64}", line)
        name = re.search(r"\b(\w+)/msg/(\w+)\b|\b(\w+)::msg::dds_::(\w+)_\b", line)
        if digest and name:
            package, type_name = (name.group(1), name.group(2)) if name.group(1) else (name.group(3), name.group(4))
            hashes[f"{package}/msg/{type_name}"] = digest.group(0)
    return hashes, done.stdout


@pytest.mark.parametrize("msg_name", [p.stem for p in IDL_FILES])
def test_jazzy_type_hash_equals_ros_type_hash_script(msg_name):
    if not TYPE_HASH_SCRIPT.is_file():
        pytest.skip(f"{TYPE_HASH_SCRIPT.relative_to(REPO)} does not exist yet: nothing to compare rosidl's "
                    "RIHS01 hashes with")
    _, install = built_package("jazzy")
    type_name = f"cdik_msgs/msg/{msg_name}"
    generated = _hashes_from_json(install)
    assert type_name in generated, f"rosidl wrote no hash for {type_name} ({sorted(generated)})"
    computed, listing = _hashes_from_script()
    assert type_name in computed, f"{TYPE_HASH_SCRIPT.name} --list names no {type_name}:\n{listing}"
    assert computed[type_name] == generated[type_name], (
        f"{type_name}: rosidl (Jazzy) {generated[type_name]}, {TYPE_HASH_SCRIPT.name} {computed[type_name]}")
