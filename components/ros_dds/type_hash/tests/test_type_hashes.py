"""Checks ros_type_hash.py against the type hashes ROS 2 Jazzy itself generated.

The Jazzy build in ../shared/ros2-jazzy/ (env CDIK_SHARED_DIR) ships share/<pkg>/<msg|srv>/<Name>.json from
rosidl_generator_type_description: each holds the full type description and the RIHS01 hash of the type and of
every type it references. Every cdik type of a package that tarball ships must have exactly Jazzy's hash;
cdik_msgs (cdik's own package) must have a hash too, and is compared against rosidl elsewhere.

Run: components/ros_dds/type_hash/tests/run_test.sh [venv]   (or python -m pytest on this file)
"""

import json
import os
import re
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SCRIPT = HERE.parent / 'ros_type_hash.py'
REPO = HERE.parents[3]
IDL_ROOT = REPO / 'idl'
SHARED = Path(os.environ.get('CDIK_SHARED_DIR', REPO.parent / 'shared'))
JAZZY_TARBALL = SHARED / 'ros2-jazzy' / 'ros2-jazzy-min-debian12-amd64.tar.xz'
# share/<pkg>/<msg|srv>/<Name>.json under the tree's top folder; nothing else is extracted.
JAZZY_JSON_MEMBER = re.compile(r'(?:[^/]+/)*share/([^/]+)/(msg|srv)/([^/]+)\.json')
RIHS01 = re.compile(r'RIHS01_[0-9a-f]{64}')
CDIK_PACKAGES = {'cdik_msgs'}  # cdik's own: not in the Jazzy tree
# ROS 2 packages the minimal Jazzy build in ../shared leaves out (the visual topics' types): hashed by the same code,
# with no reference to compare with here; the types they are made of (std_msgs, geometry_msgs, sensor_msgs) are.
NOT_IN_THE_JAZZY_TREE = {'tf2_msgs', 'visualization_msgs'}

# A few hashes copied from Jazzy's JSON files, so the core cases are checked even without ../shared.
KNOWN_JAZZY_HASHES = {
    'rmw_dds_common/msg/Gid': 'RIHS01_ab6f21cfbb0a6dbb837161e1110c2051a2850ed9f9c53944d7115d9bcebedf71',
    'std_msgs/msg/Header': 'RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01',
    'rcl_interfaces/srv/SetParameters_Request':
        'RIHS01_130d46386b7e84ea9ecf60608a4d83cbe5e5cb7c6cc5b712b7a4e3a6c254e932',
    'rcl_interfaces/srv/SetParameters_Response':
        'RIHS01_7a0e8140a0b8d98308fa81a5403a766e610af29a239caf54b7553227906fc266',
    'rcl_interfaces/srv/SetParameters': 'RIHS01_56eed9a67e169f9cb6c1f987bc88f868c14a8fc9f743a263bc734c154015d7e0',
}


def run_script(*args, idl_root=IDL_ROOT, check=True):
    return subprocess.run([sys.executable, str(SCRIPT), str(idl_root), *args],
                          capture_output=True, text=True, check=check)


def without_defaults(description):
    """A type_description_msg without default_value (not hashed; fastddsgen IDL carries no defaults)."""
    copy = json.loads(json.dumps(description))
    for td in [copy['type_description']] + copy['referenced_type_descriptions']:
        for f in td['fields']:
            f.pop('default_value', None)
    return copy


@pytest.fixture(scope='module')
def ours():
    """{ros type name: hash} from --list."""
    lines = run_script('--list').stdout.splitlines()
    return dict(line.split(' ') for line in lines)


@pytest.fixture(scope='module')
def our_descriptions():
    return json.loads(run_script('--json').stdout)


@pytest.fixture(scope='module')
def jazzy(tmp_path_factory):
    """(hashes {type name: hash}, descriptions {top type name: type_description_msg}, packages) of all files."""
    if not JAZZY_TARBALL.is_file():
        pytest.skip(f'no ROS 2 Jazzy tree at {JAZZY_TARBALL} (CDIK_SHARED_DIR={SHARED}): Jazzy hashes not compared')
    dest = tmp_path_factory.mktemp('jazzy_type_descriptions')
    with tarfile.open(JAZZY_TARBALL, 'r:xz') as tar:
        members = [m for m in tar.getmembers() if m.isfile() and JAZZY_JSON_MEMBER.fullmatch(m.name)]
        assert members, f'{JAZZY_TARBALL} holds no share/<pkg>/<msg|srv>/*.json'
        safe = {'filter': 'data'} if hasattr(tarfile, 'data_filter') else {}
        tar.extractall(dest, members=members, **safe)
    hashes, descriptions, packages = {}, {}, set()
    for member in members:
        content = json.loads((dest / member.name).read_text(encoding='utf-8'))
        packages.add(JAZZY_JSON_MEMBER.fullmatch(member.name).group(1))
        description = content['type_description_msg']
        descriptions[description['type_description']['type_name']] = description
        for entry in content['type_hashes']:
            previous = hashes.setdefault(entry['type_name'], entry['hash_string'])
            assert previous == entry['hash_string'], f'Jazzy disagrees with itself on {entry["type_name"]}'
    return hashes, descriptions, packages


def test_every_idl_type_has_a_hash(ours):
    expected = set()
    for path in IDL_ROOT.glob('*/*/*.idl'):
        pkg, kind = path.parent.parent.name, path.parent.name
        if kind == 'msg':
            expected.add(f'{pkg}/msg/{path.stem}')
        else:
            expected.update(f'{pkg}/srv/{path.stem}{suffix}' for suffix in ('', '_Request', '_Response', '_Event'))
    assert expected <= set(ours), f'no hash for {sorted(expected - set(ours))}'
    assert any(name.startswith('cdik_msgs/') for name in ours)
    bad = {name: value for name, value in ours.items() if not RIHS01.fullmatch(value)}
    assert not bad, f'not RIHS01 strings: {bad}'


def test_known_jazzy_hashes(ours):
    mismatches = {name: (ours.get(name), value)
                  for name, value in KNOWN_JAZZY_HASHES.items() if ours.get(name) != value}
    assert not mismatches, f'(ours, Jazzy): {mismatches}'


def test_hashes_match_jazzy(ours, jazzy):
    hashes, _, packages = jazzy
    checked, mismatches, missing = [], [], []
    for name, value in sorted(ours.items()):
        if name.split('/')[0] not in packages:
            assert name.split('/')[0] in CDIK_PACKAGES | NOT_IN_THE_JAZZY_TREE, \
                f'{name}: its package is not in the Jazzy tree'
            continue
        if name not in hashes:
            missing.append(name)
        elif hashes[name] != value:
            mismatches.append(f'{name}: ours {value}, Jazzy {hashes[name]}')
        else:
            checked.append(name)
    assert not missing, f'types of Jazzy packages that Jazzy does not have (misnamed?): {missing}'
    assert not mismatches, 'hashes differ from Jazzy:\n' + '\n'.join(mismatches)
    # Everything but cdik_msgs is compared (service_msgs/msg/ServiceEventInfo is in the tarball too).
    assert len(checked) == len([n for n in ours if n.split('/')[0] not in CDIK_PACKAGES | NOT_IN_THE_JAZZY_TREE])


def test_descriptions_match_jazzy(our_descriptions, jazzy):
    """Same hashes should mean same descriptions; this names the field when a hash ever differs."""
    _, descriptions, _ = jazzy
    differing = []
    for name, entry in sorted(our_descriptions.items()):
        if name in descriptions:
            ours_td, jazzy_td = without_defaults(entry['type_description_msg']), without_defaults(descriptions[name])
            if ours_td != jazzy_td:
                differing.append(f'{name}:\n  ours  {json.dumps(ours_td)}\n  Jazzy {json.dumps(jazzy_td)}')
    assert not differing, 'type descriptions differ from Jazzy:\n' + '\n'.join(differing)


def test_cpp_table_uses_message_hashes(tmp_path, ours):
    """Service endpoints carry the hash of their Request/Response message (as both Jazzy RMWs do)."""
    out = tmp_path / 'type_hashes.cpp'
    run_script('--output', str(out))
    rows = re.findall(r'\{"([^"]+)",\s*"(RIHS01_[0-9a-f]{64})"\}', out.read_text(encoding='utf-8'))
    table = dict(rows)
    assert [name for name, _ in rows] == sorted(table), 'the table must be sorted for the binary search'
    assert table['rcl_interfaces::srv::dds_::SetParameters_Request_'] == \
        ours['rcl_interfaces/srv/SetParameters_Request']
    assert table['rcl_interfaces::srv::dds_::SetParameters_Response_'] == \
        ours['rcl_interfaces/srv/SetParameters_Response']
    assert table['rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_'] == \
        ours['rmw_dds_common/msg/ParticipantEntitiesInfo']
    assert ours['rcl_interfaces/srv/SetParameters'] not in table.values(), 'the service-level hash is not on the wire'
    for dds_name, value in table.items():
        pkg, kind, dds, name = dds_name.split('::')
        assert dds == 'dds_' and name.endswith('_')
        assert ours[f'{pkg}/{kind}/{name[:-1]}'] == value


# FieldType id (less the container offset) -> IDL spelling, for writing Jazzy's types back as cdik-style IDL.
IDL_SPELLING = {2: 'int8', 3: 'uint8', 4: 'int16', 5: 'uint16', 6: 'int32', 7: 'uint32', 8: 'int64', 9: 'uint64',
                10: 'float', 11: 'double', 13: 'char', 14: 'wchar', 15: 'boolean', 16: 'octet', 17: 'string',
                18: 'wstring', 21: 'string', 22: 'wstring'}


def idl_struct(td):
    """One Jazzy individual type description as a cdik-style @final struct."""
    lines = [f'@final struct {td["type_name"].split("/")[2]}_ {{']
    for f in td['fields']:
        container, value_id = divmod(f['type']['type_id'], 48)
        if value_id == 1:
            pkg, kind, name = f['type']['nested_type_name'].split('/')
            element = f'{pkg}::{kind}::dds_::{name}_'
        else:
            element = IDL_SPELLING[value_id] + (f'<{f["type"]["string_capacity"]}>' if value_id in (21, 22) else '')
        capacity = f['type']['capacity']
        lines.append({0: f'{element} {f["name"]};', 1: f'{element} {f["name"]}[{capacity}];',
                      2: f'sequence<{element}, {capacity}> {f["name"]};',
                      3: f'sequence<{element}> {f["name"]};'}[container])
    return '\n'.join(lines) + '\n};\n'


def test_reader_reproduces_every_jazzy_type(tmp_path, jazzy):
    """Every message and service Jazzy ships, written as cdik-style IDL, hashes as Jazzy's: this covers the
    forms cdik's tree does not use yet (float32, int16, fixed arrays, bounded strings, bounded sequences...)."""
    hashes, descriptions, _ = jazzy
    individual = {}
    for description in descriptions.values():
        for td in [description['type_description']] + description['referenced_type_descriptions']:
            individual[td['type_name']] = td
    for name, td in individual.items():
        pkg, kind, short = name.split('/')
        if kind == 'msg':
            body = idl_struct(td)
        elif not short.endswith(('_Request', '_Response', '_Event')):
            body = idl_struct(individual[f'{name}_Request']) + idl_struct(individual[f'{name}_Response'])
        else:
            continue  # written with their service; _Event is synthesised
        path = tmp_path / pkg / kind / f'{short}.idl'
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f'module {pkg} {{ module {kind} {{ module dds_ {{\n{body}}}; }}; }};\n')
    ours = dict(line.split(' ') for line in run_script('--list', idl_root=tmp_path).stdout.splitlines())
    assert set(ours) == set(hashes)
    mismatches = [f'{name}: ours {ours[name]}, Jazzy {hashes[name]}'
                  for name in sorted(ours) if ours[name] != hashes[name]]
    assert not mismatches, 'hashes differ from Jazzy:\n' + '\n'.join(mismatches)


BAD_MEMBERS = [
    ('long count;', "type 'long' has no ROS 2 FieldType"),
    ('double a, b;', 'one member per line'),
    ('sequence<sequence<int32>> nested;', 'sequence of sequences'),
    ('double m[3][3];', 'multi-dimensional'),
    ('foo_msgs::msg::dds_::Nope_ nope;', 'unknown type foo_msgs/msg/Nope'),
    ('Point_ p;', 'fully qualified'),
    ('map<string, double> m;', "type 'map'"),
    ('@key int32 id;', 'member annotations'),
]


@pytest.mark.parametrize('member,message', BAD_MEMBERS)
def test_unsupported_idl_fails_with_file_and_line(tmp_path, member, message):
    path = tmp_path / 'demo_msgs' / 'msg' / 'Bad.idl'
    path.parent.mkdir(parents=True)
    path.write_text('// a test type\nmodule demo_msgs {\n  module msg {\n    module dds_ {\n      @final\n'
                    f'      struct Bad_ {{\n        int32 ok;\n        {member}\n      }};\n    }};\n  }};\n}};\n')
    result = run_script('--list', idl_root=tmp_path, check=False)
    assert result.returncode == 1
    assert f'{path}:8: ' in result.stderr and message in result.stderr, result.stderr


@pytest.mark.parametrize('text,line,message', [
    ('#pragma once\n', 1, 'unsupported preprocessor line'),
    ('#include "demo_msgs/msg/Missing.idl"\n', 1, 'is not a file'),
    ('module demo_msgs { module msg { module dds_ {\n@appendable struct Bad_ { int32 x; };\n}; }; };\n', 2,
     '@appendable'),
    ('module demo_msgs { module msg { module dds_ {\ntypedef double Vec[3];\n}; }; };\n', 2, 'typedef'),
    ('module demo_msgs { module msg {\nstruct Bad_ { int32 x; };\n}; };\n', 2, 'expected demo_msgs::msg::dds_'),
    ('module demo_msgs { module msg { module dds_ {\nstruct Other_ { int32 x; };\n}; }; };\n', 2, 'expected struct'),
    ('module demo_msgs { module msg { module dds_ {\nstruct Bad_ { };\n}; }; };\n', 2, 'is empty'),
])
def test_unsupported_definitions_fail_with_file_and_line(tmp_path, text, line, message):
    path = tmp_path / 'demo_msgs' / 'msg' / 'Bad.idl'
    path.parent.mkdir(parents=True)
    path.write_text(text)
    result = run_script('--list', idl_root=tmp_path, check=False)
    assert result.returncode == 1
    assert f'{path}:{line}: ' in result.stderr and message in result.stderr, result.stderr
