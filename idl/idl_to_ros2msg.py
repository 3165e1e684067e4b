#!/usr/bin/env python3
"""Generates the MCAP channel schemas (ros2msg text) from idl/ehs_topics.idl.

Run by CMake at build time, like fastddsgen; the output is never committed.
The CDR that fastddsgen's code writes for a struct decodes with a ros2msg
schema that lists the same members in the same order (docs/recording.md):

    IDL                     ros2msg          CDR
    unsigned long long      uint64           8 bytes
    long long               int64            8 bytes
    unsigned long / long    uint32 / int32   4 bytes
    unsigned short / short  uint16 / int16   2 bytes
    octet                   uint8            1 byte
    boolean                 bool             1 byte
    double / float          float64/float32  8 / 4 bytes
    enum E                  uint32           4 bytes (the enumerator's index)
    string, string<N>       string           uint32 length incl. NUL, bytes, NUL
    T x[N]                  T[N] x           N elements
    struct S                S (nested, "MSG: ehs_msgs/S" after a line of 80 '=')

Anything else (unions, sequences, typedefs, maps, long double, wide strings,
multi-dimensional arrays) is refused with the file and line, so the IDL stays
within what Foxglove, PlotJuggler and mcap-ros2-support decode.

usage: idl_to_ros2msg.py IDL OUT.cpp
"""
import re
import sys

PACKAGE = "ehs_msgs"
SEPARATOR = "=" * 80

PRIMITIVES = {
    "unsigned long long": "uint64",
    "long long": "int64",
    "unsigned long": "uint32",
    "long": "int32",
    "unsigned short": "uint16",
    "short": "int16",
    "octet": "uint8",
    "boolean": "bool",
    "double": "float64",
    "float": "float32",
}


def fail(path, line, what):
    sys.exit(f"{path}:{line}: {what}")


def strip_comments(text):
    # Keep newlines so line numbers stay right.
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def parse(path):
    text = strip_comments(open(path, encoding="utf-8").read())
    structs, enums, order = {}, set(), []
    block = None  # (kind, name, members, line)
    for n, raw in enumerate(text.split("\n"), start=1):
        line = re.sub(r"@\w+(\([^)]*\))?", "", raw).strip()
        if not line:
            continue
        if block is None:
            m = re.match(r"^(module|struct|enum)\s+(\w+)\s*(\{)?\s*$", line)
            if line.startswith(("};", "}")) and re.match(r"^\}\s*;?\s*$", line):
                continue  # end of a module
            if m and m.group(1) == "module":
                continue
            if m:
                block = (m.group(1), m.group(2), [], n)
                continue
            if line == "{":
                continue
            fail(path, n, f"not supported by the ros2msg generator: '{line}' "
                          "(only modules, structs and enums)")
        kind, name, members, start = block
        if line == "{":
            continue
        if re.match(r"^\}\s*;\s*$", line):
            if kind == "struct":
                structs[name] = members
                order.append(name)
            else:
                enums.add(name)
            block = None
            continue
        if kind == "enum":
            for e in filter(None, (x.strip() for x in line.split(","))):
                if not re.match(r"^\w+$", e):
                    fail(path, n, f"enumerator '{e}' with a value is not supported")
            continue
        m = re.match(r"^(.+?)\s+(\w+)\s*(\[\s*(\d+)\s*\])?\s*;$", line)
        if not m:
            fail(path, n, f"member '{line}' is not 'TYPE name;' or 'TYPE name[N];'")
        typ = re.sub(r"\s+", " ", m.group(1))
        members.append((typ, m.group(2), m.group(4), n))
    if block is not None:
        fail(path, block[3], f"{block[0]} {block[1]} is not closed")
    return structs, enums, order


def ros_type(path, typ, line, structs, enums):
    if typ in PRIMITIVES:
        return PRIMITIVES[typ]
    if typ == "string" or re.match(r"^string\s*<\s*\d+\s*>$", typ):
        return "string"
    if typ in enums:
        return "uint32"
    if typ in structs:
        return typ
    fail(path, line, f"type '{typ}' has no ros2msg equivalent (see idl/idl_to_ros2msg.py)")


def schema_text(path, name, structs, enums):
    def body(s):
        lines = []
        for typ, member, count, line in structs[s]:
            t = ros_type(path, typ, line, structs, enums)
            lines.append(f"{t}[{count}] {member}" if count else f"{t} {member}")
        return "\n".join(lines) + "\n"

    deps, todo = [], [name]
    while todo:  # nested structs, depth first, each once
        for typ, _, _, _ in structs[todo.pop(0)]:
            if typ in structs and typ not in deps and typ != name:
                deps.append(typ)
                todo.append(typ)
    text = body(name)
    for d in deps:
        text += f"{SEPARATOR}\nMSG: {PACKAGE}/{d}\n" + body(d)
    return text


def cpp_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", '\\n"\n    "') + '"'


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    idl, out = sys.argv[1], sys.argv[2]
    structs, enums, order = parse(idl)
    rows = []
    for name in order:
        text = schema_text(idl, name, structs, enums)
        rows.append(f"    {{{cpp_string(name)}, {cpp_string(PACKAGE + '/msg/' + name)},\n"
                    f"     {cpp_string(text)}}},")
    with open(out, "w", encoding="utf-8") as f:
        f.write("// Generated from idl/ehs_topics.idl by idl/idl_to_ros2msg.py. Do not edit.\n"
                "#include \"recording/topic_schemas.h\"\n\n"
                "namespace ehs::recording {\n\n"
                "const std::vector<TopicSchema>& topic_schemas() {\n"
                "  static const std::vector<TopicSchema> kSchemas = {\n"
                + "\n".join(rows) + "\n  };\n  return kSchemas;\n}\n\n"
                "}  // namespace ehs::recording\n")


if __name__ == "__main__":
    main()
