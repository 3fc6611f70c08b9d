#!/usr/bin/env python3
"""Computes the ROS 2 type hashes (RIHS01) of cdik's IDL types, byte for byte as ROS 2 Jazzy does.

Iron and later RMWs announce `typehash=RIHS01_<64 hex>;` in the USER_DATA of every DataWriter and DataReader.
The hash is defined by REP 2011 and implemented by rosidl_generator_type_description (ros2/rosidl); this script
re-implements that algorithm on cdik's IDL tree (stdlib only: it runs at build time):

  1. Each type becomes an individual TypeDescription (type_description_interfaces): its ROS name
     ("pkg/msg/Name") and, per field in declaration order, {name, type: {type_id, capacity, string_capacity,
     nested_type_name}, default_value}.
  2. The full description of a type is {type_description: <its own>, referenced_type_descriptions: <every
     type it reaches through nested fields, transitively, sorted by name>}.
  3. default_value is deleted from every field (defaults do not change the hash), the result is serialised
     with Python's json.dumps(separators=(', ', ': '), ensure_ascii=True, no indent, keys in the order above),
     and the hash is "RIHS01_" + the lowercase hex SHA-256 of that UTF-8 text.

Services are hashed the way rosidl_parser models them in Jazzy: besides <Srv>_Request and <Srv>_Response there is
a generated <Srv>_Event message {service_msgs/msg/ServiceEventInfo info, <Srv>_Request[<=1] request,
<Srv>_Response[<=1] response}, and the service type itself is a description with the three fields
request_message, response_message, event_message. Those types are synthesised here, not read from IDL.

What a Jazzy RMW puts in the USER_DATA of service endpoints: the request reader and writer carry the hash of
<Srv>_Request, the reply writer and reader that of <Srv>_Response; the service-level hash is not on the wire
(rmw_fastrtps_cpp rmw_service.cpp / rmw_client.cpp pass type_supports->request_typesupport / response_typesupport
hashes; read off the wire from Jazzy's rmw_fastrtps_cpp and rmw_cyclonedds_cpp alike). The C++ table therefore
maps each DDS type name (`pkg::srv::dds_::Srv_Request_`) to the hash of that message.

Usage:
  ros_type_hash.py IDL_ROOT --output type_hashes.cpp   # the C++ table (cdik/ros_dds/type_hash.hpp)
  ros_type_hash.py IDL_ROOT --list                     # "<ros type name> <hash>" lines
  ros_type_hash.py IDL_ROOT --json                     # full type descriptions and hashes, for tests
"""

import argparse
import hashlib
import json
import os
import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

# type_description_interfaces/msg/FieldType.msg: one id per value type, plus a fixed offset for each kind of
# container (FIELD_TYPE_<T>_ARRAY = T + 48, _BOUNDED_SEQUENCE = T + 96, _UNBOUNDED_SEQUENCE = T + 144).
FIELD_TYPE_NESTED_TYPE = 1
PRIMITIVE_FIELD_TYPES = {
    'int8': 2, 'uint8': 3, 'int16': 4, 'uint16': 5, 'int32': 6, 'uint32': 7, 'int64': 8, 'uint64': 9,
    'float': 10, 'double': 11,  # 12 (long double) is left out: rosidl's own table cannot hash it either
    'char': 13, 'wchar': 14, 'boolean': 15, 'octet': 16,
}
FIELD_TYPE_STRING = 17
FIELD_TYPE_WSTRING = 18
FIELD_TYPE_BOUNDED_STRING = 21
FIELD_TYPE_BOUNDED_WSTRING = 22
CONTAINER_OFFSETS = {None: 0, 'array': 48, 'bounded_sequence': 96, 'unbounded_sequence': 144}

# ROS char versus uint8: no override table is needed. rosidl_adapter turns a .msg `char` into IDL `uint8` (and
# `byte` into `octet`) before anything is hashed, so Jazzy itself hashes rmw_dds_common/msg/Gid.data (char[16]
# in Gid.msg) and service_msgs/msg/ServiceEventInfo.client_gid as FIELD_TYPE_UINT8_ARRAY (51): exactly what
# cdik's `uint8 data[16]` gives. FIELD_TYPE_CHAR (13) only comes from an IDL that says `char`.

# IDL spellings that are valid IDL but have no FieldType (rosidl raises on them too): say what to write instead.
UNSUPPORTED_TYPE_NAMES = {
    'short': 'int16', 'long': 'int32 or int64 (long double has no FieldType)', 'unsigned': 'uint16/uint32/uint64',
    'int': 'int32', 'any': None, 'fixed': None, 'map': None,
}

RIHS01_PREFIX = 'RIHS01_'


class IdlError(Exception):
    """An IDL construct this reader does not understand; str() is "file:line: message"."""

    def __init__(self, path, line, message):
        super().__init__(f'{path}:{line}: {message}')


# --- Types ---------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class FieldType:
    """One field's type, in the terms of type_description_interfaces/msg/FieldType."""
    value_id: int                 # FieldType id of the element type (1 for a nested type)
    container: str = None         # None, 'array', 'bounded_sequence', 'unbounded_sequence'
    capacity: int = 0             # array size or sequence bound
    string_capacity: int = 0      # bound of a bounded (w)string element
    nested_type_name: str = ''    # "pkg/msg/Name" of a nested element type

    def serialise(self):
        return {
            'type_id': self.value_id + CONTAINER_OFFSETS[self.container],
            'capacity': self.capacity,
            'string_capacity': self.string_capacity,
            'nested_type_name': self.nested_type_name,
        }


@dataclass(frozen=True)
class Field:
    name: str
    type: FieldType
    origin: tuple = ('<synthesised>', 0)  # (file, line), for errors about this field


@dataclass
class TypeDef:
    ros_name: str          # "pkg/msg/Name", "pkg/srv/Name_Request", "pkg/srv/Name"
    fields: list
    dds_name: str          # "pkg::msg::dds_::Name_"; empty for a service (no DDS type of its own)
    origin: tuple = ('<synthesised>', 0)


def dds_name_of(ros_name):
    pkg, kind, name = ros_name.split('/')
    return f'{pkg}::{kind}::dds_::{name}_'


def nested(ros_name):
    return FieldType(FIELD_TYPE_NESTED_TYPE, nested_type_name=ros_name)


# --- IDL reader ----------------------------------------------------------------------------------------------
# A reader for exactly the IDL subset cdik's tree uses (the form ROS 2's own generated IDL has, as fastddsgen
# reads it): include guards and #include lines, nested modules, @final structs whose members are primitives,
# (bounded) strings, fully qualified struct names, sequence<T> / sequence<T, N> and one-dimensional arrays.
# Anything else is an error naming file and line, never silently skipped: a wrong hash would only show up as a
# warning on some ROS peer.

_STRING_OR_COMMENT = re.compile(r'("(?:[^"\\\n]|\\.)*")|//[^\n]*|/\*.*?\*/', re.S)
_TOKEN = re.compile(r'\s+|(?P<id>[A-Za-z_][A-Za-z0-9_]*)|(?P<num>[0-9]+)|(?P<p>::|[{}<>;,\[\]@])')
_DIRECTIVE = re.compile(
    r'\s*#\s*(?:include\s+"(?P<include>[^"]+)"|ifndef\s+(?P<ifndef>\w+)|define\s+(?P<define>\w+)|endif)\s*$')


def _blank_comments(text):
    """Comments become blanks (newlines kept, so line numbers stay right); string literals stay."""
    def repl(m):
        return m.group(1) if m.group(1) else re.sub(r'[^\n]', ' ', m.group(0))
    return _STRING_OR_COMMENT.sub(repl, text)


def _tokenise(path, text, idl_root):
    tokens = []  # (kind, value, line)
    guards = []
    for line_no, line in enumerate(_blank_comments(text).split('\n'), start=1):
        if line.lstrip().startswith('#'):
            m = _DIRECTIVE.match(line)
            if not m:
                raise IdlError(path, line_no, f'unsupported preprocessor line {line.strip()!r} '
                               '(only include guards and #include "pkg/kind/Name.idl")')
            if m.group('include') and not (idl_root / m.group('include')).is_file():
                raise IdlError(path, line_no, f'#include "{m.group("include")}" is not a file under {idl_root}')
            if m.group('ifndef'):
                guards.append(m.group('ifndef'))
            if m.group('define') and m.group('define') not in guards:
                raise IdlError(path, line_no, f'#define {m.group("define")} is not an include guard')
            continue
        pos = 0
        while pos < len(line):
            m = _TOKEN.match(line, pos)
            if not m:
                raise IdlError(path, line_no, f'unexpected text {line[pos:].strip()!r}')
            pos = m.end()
            if m.lastgroup:
                tokens.append((m.lastgroup, m.group(m.lastgroup), line_no))
    return tokens


class _Parser:
    def __init__(self, path, tokens):
        self.path = path
        self.tokens = tokens
        self.pos = 0

    def error(self, message, token=None):
        token = token or self.peek()
        raise IdlError(self.path, token[2], message)

    def peek(self, ahead=0):
        i = self.pos + ahead
        if i < len(self.tokens):
            return self.tokens[i]
        return ('eof', '<end of file>', self.tokens[-1][2] if self.tokens else 1)

    def take(self, value=None, kind=None):
        token = self.peek()
        if (value is not None and token[1] != value) or (kind is not None and token[0] != kind):
            self.error(f'expected {value or kind}, found {token[1]!r}')
        self.pos += 1
        return token

    def take_number(self):
        return int(self.take(kind='num')[1])

    def parse_file(self):
        structs = []  # (module path, struct name, [Field-like tuples], line)
        while self.peek()[0] != 'eof':
            self.parse_definition((), structs)
        return structs

    def parse_definition(self, modules, structs):
        annotations = []
        while self.peek()[1] == '@':
            self.take('@')
            annotations.append(self.take(kind='id'))
        token = self.peek()
        if token[1] == 'module' and not annotations:
            self.take('module')
            name = self.take(kind='id')[1]
            self.take('{')
            while self.peek()[1] != '}':
                self.parse_definition(modules + (name,), structs)
            self.take('}')
            self.take(';')
        elif token[1] == 'struct':
            for annotation in annotations:
                if annotation[1] != 'final':
                    # Extensibility does not change the ROS hash, but only @final is what ROS puts on the wire.
                    self.error(f'unsupported annotation @{annotation[1]} (cdik structs are @final)', annotation)
            self.take('struct')
            name_token = self.take(kind='id')
            self.take('{')
            members = []
            while self.peek()[1] != '}':
                members.append(self.parse_member())
            self.take('}')
            self.take(';')
            if not members:
                # rosidl gives an empty message the member `uint8 structure_needs_at_least_one_member`; write it.
                self.error(f'struct {name_token[1]} is empty: declare uint8 structure_needs_at_least_one_member '
                           'as ROS does', name_token)
            structs.append((modules, name_token[1], members, name_token[2]))
        else:
            self.error(f'unsupported definition starting with {token[1]!r} '
                       '(only module and @final struct are understood)')

    def parse_member(self):
        line = self.peek()[2]
        if self.peek()[1] == '@':
            # @key and friends: ROS topics are keyless, and no member annotation changes the hash.
            self.error('member annotations are not understood (ROS types have no @key)')
        element, container, capacity = self.parse_type()
        name = self.take(kind='id')[1]
        if self.peek()[1] == '[':
            if container is not None:
                self.error(f'{name}: an array of sequences has no ROS form')
            self.take('[')
            container, capacity = 'array', self.take_number()
            self.take(']')
            if self.peek()[1] == '[':
                self.error(f'{name}: multi-dimensional arrays have no ROS form')
        if self.peek()[1] == ',':
            self.error(f'{name}: declare one member per line (a, b lists are not understood)')
        self.take(';')
        if container == 'array' and capacity == 0:
            self.error(f'{name}: zero-length array')
        value_id, string_capacity, nested_name = element
        return name, value_id, container, capacity, string_capacity, nested_name, line

    def parse_type(self):
        """Returns ((value_id, string_capacity, nested scoped name), container, capacity)."""
        token = self.peek()
        if token[1] == 'sequence':
            self.take('sequence')
            self.take('<')
            element, inner, _ = self.parse_type()
            if inner is not None:
                self.error('a sequence of sequences has no ROS form', token)
            bound = 0
            if self.peek()[1] == ',':
                self.take(',')
                bound = self.take_number()
                if bound == 0:
                    self.error('sequence bound 0', token)
            self.take('>')
            return element, ('bounded_sequence' if bound else 'unbounded_sequence'), bound
        return self.parse_element_type(), None, 0

    def parse_element_type(self):
        token = self.take(kind='id')
        word = token[1]
        if word in ('string', 'wstring'):
            bounded_id = FIELD_TYPE_BOUNDED_STRING if word == 'string' else FIELD_TYPE_BOUNDED_WSTRING
            if self.peek()[1] == '<':
                self.take('<')
                bound = self.take_number()
                self.take('>')
                return bounded_id, bound, ''
            return (FIELD_TYPE_STRING if word == 'string' else FIELD_TYPE_WSTRING), 0, ''
        if word in PRIMITIVE_FIELD_TYPES:
            return PRIMITIVE_FIELD_TYPES[word], 0, ''
        if word in UNSUPPORTED_TYPE_NAMES:
            hint = UNSUPPORTED_TYPE_NAMES[word]
            self.error(f'type {word!r} has no ROS 2 FieldType' + (f'; write {hint}' if hint else ''), token)
        parts = [word]
        while self.peek()[1] == '::':
            self.take('::')
            parts.append(self.take(kind='id')[1])
        if len(parts) != 4 or parts[1] not in ('msg', 'srv') or parts[2] != 'dds_' or not parts[3].endswith('_'):
            self.error(f'type {"::".join(parts)!r}: nested types must be fully qualified DDS names '
                       '(pkg::msg::dds_::Name_)', token)
        return FIELD_TYPE_NESTED_TYPE, 0, f'{parts[0]}/{parts[1]}/{parts[3][:-1]}'


def read_idl_tree(idl_root):
    """Reads every <pkg>/<msg|srv>/<Name>.idl under idl_root into TypeDefs (messages, requests, responses)."""
    idl_root = Path(idl_root)
    files = sorted(idl_root.glob('*/*/*.idl'))
    if not files:
        raise IdlError(idl_root, 0, 'no <pkg>/<msg|srv>/<Name>.idl files here')
    types = {}
    services = []  # (pkg, name, origin)
    for path in files:
        rel = path.relative_to(idl_root)
        pkg, kind, file_name = rel.parts
        name = path.stem
        if kind not in ('msg', 'srv'):
            raise IdlError(path, 1, f'folder {kind!r}: only msg and srv are supported')
        structs = _Parser(path, _tokenise(path, path.read_text(encoding='utf-8'), idl_root)).parse_file()
        expected = [f'{name}_'] if kind == 'msg' else [f'{name}_Request_', f'{name}_Response_']
        found = [s[1] for s in structs]
        if sorted(found) != sorted(expected):
            raise IdlError(path, structs[0][3] if structs else 1,
                           f'expected struct(s) {", ".join(expected)} in module {pkg}::{kind}::dds_, found '
                           f'{", ".join(found) or "none"}')
        for modules, struct_name, members, line in structs:
            if modules != (pkg, kind, 'dds_'):
                raise IdlError(path, line, f'struct {struct_name} is in module {"::".join(modules)}, '
                               f'expected {pkg}::{kind}::dds_')
            ros_name = f'{pkg}/{kind}/{struct_name[:-1]}'
            fields = []
            for field_name, value_id, container, capacity, string_capacity, nested_name, field_line in members:
                if field_name in (f.name for f in fields):
                    raise IdlError(path, field_line, f'{struct_name}: member {field_name} declared twice')
                field_type = FieldType(value_id, container, capacity, string_capacity, nested_name)
                fields.append(Field(field_name, field_type, (path, field_line)))
            types[ros_name] = TypeDef(ros_name, fields, dds_name_of(ros_name), (path, line))
        if kind == 'srv':
            services.append((pkg, name, (path, 1)))
    return types, services


# --- Types ROS generates for services ------------------------------------------------------------------------

TIME = TypeDef('builtin_interfaces/msg/Time', [
    Field('sec', FieldType(PRIMITIVE_FIELD_TYPES['int32'])),
    Field('nanosec', FieldType(PRIMITIVE_FIELD_TYPES['uint32'])),
], 'builtin_interfaces::msg::dds_::Time_')

# service_msgs/msg/ServiceEventInfo (Jazzy): uint8 event_type, builtin_interfaces/Time stamp, char[16] client_gid
# (IDL uint8[16], see above), int64 sequence_number. Its constants are not part of the hash.
SERVICE_EVENT_INFO = TypeDef('service_msgs/msg/ServiceEventInfo', [
    Field('event_type', FieldType(PRIMITIVE_FIELD_TYPES['uint8'])),
    Field('stamp', nested(TIME.ros_name)),
    Field('client_gid', FieldType(PRIMITIVE_FIELD_TYPES['uint8'], 'array', 16)),
    Field('sequence_number', FieldType(PRIMITIVE_FIELD_TYPES['int64'])),
], 'service_msgs::msg::dds_::ServiceEventInfo_')


def _add_builtin(types, typedef):
    """Adds a type the service model needs; one the IDL tree also defines must be the same type."""
    own = types.get(typedef.ros_name)
    if own is None:
        types[typedef.ros_name] = typedef
    elif [(f.name, f.type) for f in own.fields] != [(f.name, f.type) for f in typedef.fields]:
        raise IdlError(*own.origin, f'{typedef.ros_name} differs from the ROS 2 Jazzy definition the service '
                       'types are hashed with')


def add_service_types(types, services):
    """Adds <Srv>_Event and the service type <Srv> for each service, as rosidl_parser's Service does."""
    if services:
        _add_builtin(types, TIME)
        _add_builtin(types, SERVICE_EVENT_INFO)
    for pkg, name, origin in services:
        base = f'{pkg}/srv/{name}'
        request, response, event = f'{base}_Request', f'{base}_Response', f'{base}_Event'
        types[event] = TypeDef(event, [
            Field('info', nested(SERVICE_EVENT_INFO.ros_name)),
            Field('request', FieldType(FIELD_TYPE_NESTED_TYPE, 'bounded_sequence', 1, nested_type_name=request)),
            Field('response', FieldType(FIELD_TYPE_NESTED_TYPE, 'bounded_sequence', 1, nested_type_name=response)),
        ], dds_name_of(event), origin)
        types[base] = TypeDef(base, [
            Field('request_message', nested(request)),
            Field('response_message', nested(response)),
            Field('event_message', nested(event)),
        ], '', origin)


# --- Descriptions and hashes ---------------------------------------------------------------------------------

def individual_description(typedef):
    # default_value is part of the description but never of the hash; IDL from fastddsgen carries no defaults.
    return {
        'type_name': typedef.ros_name,
        'fields': [{'name': f.name, 'type': f.type.serialise(), 'default_value': ''} for f in typedef.fields],
    }


def full_description(types, ros_name):
    """TypeDescription: the type plus every type it references, transitively, sorted by name."""
    referenced = set()
    pending = [ros_name]
    while pending:
        for f in types[pending.pop()].fields:
            nested_name = f.type.nested_type_name
            if not nested_name:
                continue
            if nested_name not in types:
                raise IdlError(*f.origin, f'{f.name}: unknown type {nested_name} (no IDL file defines it)')
            if nested_name not in referenced:
                referenced.add(nested_name)
                pending.append(nested_name)
    return {
        'type_description': individual_description(types[ros_name]),
        'referenced_type_descriptions': [individual_description(types[name]) for name in sorted(referenced)],
    }


def rihs01(description):
    hashable = json.loads(json.dumps(description))  # a deep copy
    for td in [hashable['type_description']] + hashable['referenced_type_descriptions']:
        for f in td['fields']:
            del f['default_value']
    text = json.dumps(hashable, skipkeys=False, ensure_ascii=True, check_circular=True, allow_nan=False,
                      indent=None, separators=(', ', ': '), sort_keys=False)
    return RIHS01_PREFIX + hashlib.sha256(text.encode('utf-8')).hexdigest()


def compute(idl_root):
    """{ros name: (TypeDef, full description, hash)} for every type of the tree and its service types."""
    types, services = read_idl_tree(idl_root)
    add_service_types(types, services)
    result = {}
    for name in sorted(types):
        description = full_description(types, name)
        result[name] = (types[name], description, rihs01(description))
    return result


# --- Output --------------------------------------------------------------------------------------------------

CPP_TEMPLATE = '''\
// Generated by components/ros_dds/type_hash/ros_type_hash.py from the IDL tree: do not edit.
// The ROS 2 Jazzy type hash (RIHS01, REP 2011) of each DDS type cdik's IDL defines, as rosidl computes it.
#include "cdik/ros_dds/type_hash.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace cdik::ros_dds {{
namespace {{

struct TypeHashEntry {{
  std::string_view dds_type_name;
  std::string_view hash;
}};

// Sorted by dds_type_name, for the binary search below.
constexpr std::array<TypeHashEntry, {count}> kTypeHashes{{{{
{entries}
}}}};

constexpr bool isSortedAndUnique() {{
  for (std::size_t i = 1; i < kTypeHashes.size(); ++i) {{
    if (!(kTypeHashes[i - 1].dds_type_name < kTypeHashes[i].dds_type_name)) {{
      return false;
    }}
  }}
  return true;
}}
static_assert(isSortedAndUnique(), "kTypeHashes must be sorted by DDS type name");

constexpr std::string_view kUserDataKey = "typehash=";

}}  // namespace

std::string_view rosTypeHash(std::string_view dds_type_name) {{
  const auto by_name = [](const TypeHashEntry& entry, std::string_view name) {{ return entry.dds_type_name < name; }};
  const auto it = std::lower_bound(kTypeHashes.begin(), kTypeHashes.end(), dds_type_name, by_name);
  if (it == kTypeHashes.end() || it->dds_type_name != dds_type_name) {{
    return {{}};
  }}
  return it->hash;
}}

std::string typeHashUserData(std::string_view dds_type_name) {{
  const std::string_view hash = rosTypeHash(dds_type_name);
  if (hash.empty()) {{
    return {{}};
  }}
  std::string user_data;
  user_data.reserve(kUserDataKey.size() + hash.size() + 1);
  user_data.append(kUserDataKey).append(hash).append(";");
  return user_data;
}}

}}  // namespace cdik::ros_dds
'''


def render_cpp(computed):
    rows = sorted((typedef.dds_name, type_hash) for typedef, _, type_hash in computed.values() if typedef.dds_name)
    lines = []
    for name, type_hash in rows:
        one_line = f'    {{"{name}", "{type_hash}"}},'
        # The project's clang-format layout: one line when it fits in 120 columns, else the hash below the name.
        lines.append(one_line if len(one_line) <= 120 else f'    {{"{name}",\n     "{type_hash}"}},')
    entries = '\n'.join(lines)
    return CPP_TEMPLATE.format(count=len(rows), entries=entries)


def write_file(path, text):
    """Writes through a temporary file, so a failed run never leaves half a source file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix='.tmp')
    with os.fdopen(fd, 'w', encoding='utf-8') as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('idl_root', help='folder holding <pkg>/<msg|srv>/<Name>.idl')
    parser.add_argument('--output', '-o', help='C++ source file to write (rosTypeHash / typeHashUserData)')
    parser.add_argument('--list', action='store_true', help='print "<ros type name> <hash>" lines')
    parser.add_argument('--json', action='store_true',
                        help='print {ros type name: {dds_type_name, type_description_msg, hash}} as JSON')
    args = parser.parse_args(argv)
    if not (args.output or args.list or args.json):
        parser.error('nothing to do: give --output, --list or --json')
    try:
        computed = compute(args.idl_root)
    except IdlError as e:
        print(f'ros_type_hash.py: error: {e}', file=sys.stderr)
        return 1
    if args.output:
        write_file(args.output, render_cpp(computed))
    if args.list:
        for name, (_, _, type_hash) in computed.items():
            print(name, type_hash)
    if args.json:
        dump = {name: {'dds_type_name': typedef.dds_name, 'type_description_msg': description, 'hash': type_hash}
                for name, (typedef, description, type_hash) in computed.items()}
        print(json.dumps(dump, indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
