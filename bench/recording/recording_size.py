#!/usr/bin/env python3
"""Where the bytes of a recording go, per channel and per field (issue 12).

    build/venv/bin/python bench/recording/recording_size.py RUN.mcap [--fields]
        [--level 3] [--chunk-messages 1000] [--chunk-span 0.1] [--no-message-index]

Reads RUN.mcap with the official `mcap` reader and re-encodes its messages the
way recording/mcap/mcap_writer.cpp does (message records of 31 bytes of
framing + the CDR payload, in file order, cut into chunks at
--chunk-messages or once a chunk spans --chunk-span seconds of log time (the
writer's FlushPolicy defaults), each chunk zstd-compressed at --level, 16 bytes of message
index per message unless --no-message-index). Prints per channel:

  raw      payload bytes (CDR, with its 4-byte encapsulation)
  alone    the channel's records compressed by themselves (same chunking)
  marginal what the channel costs in the mixed file: compressed size of all
           channels minus that without this channel (what dropping it saves)

and, for the whole file, what the message indexes and the record framing
cost by themselves (the file with every payload emptied).

With --fields, for each fixed-size channel (no strings) every field's marginal
cost: the mixed file's compressed size minus that with the field's bytes
zeroed in every message of the channel (an upper bound of what removing the
field saves, since zeros still cost a little). Needs the `zstandard` module
(a dependency of `mcap`, in build/venv).
"""

import argparse
import os
import struct
import sys

import zstandard
from mcap.reader import make_reader

RECORD_FRAMING = 1 + 8 + 2 + 4 + 8 + 8  # opcode, length, channel, sequence, log, publish
MESSAGE_INDEX_BYTES = 16  # (log time, offset) per message
MESSAGE_INDEX_RECORD = 1 + 8 + 2 + 4  # opcode, length, channel, array length: per channel and chunk
ENCAPSULATION = 4

PRIMITIVE_SIZE = {"bool": 1, "byte": 1, "char": 1, "int8": 1, "uint8": 1, "int16": 2,
                  "uint16": 2, "int32": 4, "uint32": 4, "float32": 4, "int64": 8,
                  "uint64": 8, "float64": 8}


def parse_ros2msg(text):
    """ros2msg text -> {type name: [(field type, field name, array length or None)]}."""
    sections = text.split("=" * 80 + "\n")
    types = {}
    name = ""
    for i, section in enumerate(sections):
        fields = []
        for line in section.splitlines():
            line = line.split("#")[0].strip()
            if not line:
                continue
            if line.startswith("MSG:"):
                name = line.split()[1].split("/")[-1]
                continue
            ftype, fname = line.split()[:2]
            length = None
            if ftype.endswith("]"):
                ftype, n = ftype[:-1].split("[")
                length = int(n)
            fields.append((ftype, fname, length))
        types["" if i == 0 else name] = fields
    return types


def layout(types, type_name="", base=ENCAPSULATION, prefix=""):
    """Fixed-size CDR layout: [(field path, offset, size)], or None with a string.
    Offsets are from the start of the payload; alignment is from the end of the
    encapsulation (classic CDR)."""
    out = []
    pos = base

    def walk(tname, pfx):
        nonlocal pos
        for ftype, fname, length in types[tname]:
            count = length or 1
            if ftype in PRIMITIVE_SIZE:
                size = PRIMITIVE_SIZE[ftype]
                pos += (-(pos - ENCAPSULATION)) % size
                out.append((pfx + fname, pos, size * count))
                pos += size * count
            elif ftype == "string":
                raise ValueError("string")
            else:
                for k in range(count):
                    walk(ftype.split("/")[-1], pfx + fname + (f"[{k}]" if length else "") + ".")

    try:
        walk(type_name, prefix)
    except ValueError:
        return None
    return out


def read(path):
    """Channels, messages in file order, and the bytes of the file's chunk and
    message index records (from the summary's chunk indexes)."""
    channels, messages = {}, []
    with open(path, "rb") as f:
        reader = make_reader(f)
        on_disk = sum(c.chunk_length + c.message_index_length
                      for c in reader.get_summary().chunk_indexes)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            channels[channel.id] = (channel.topic, schema.data.decode())
            messages.append((channel.id, message.log_time, message.publish_time, message.data))
    return channels, messages, on_disk


def framed(cid, seq, log, pub, data):
    return (struct.pack("<BQHIQQ", 0x05, RECORD_FRAMING - 9 + len(data), cid, seq, log, pub)
            + data)


def compressed_size(messages, level, chunk_messages, chunk_span_ns, message_index):
    cctx = zstandard.ZstdCompressor(level=level)
    total = 0
    seq = {}
    chunk = []
    start = 0
    chunk_overhead = 9 + 8 * 3 + 4 + 4 + 4 + 8  # chunk record header fields, "zstd"

    index_records = 0
    channels = set()

    def close():
        nonlocal total, chunk, index_records
        if chunk:
            total += len(cctx.compress(b"".join(chunk))) + chunk_overhead
            index_records += len(channels)
            chunk = []
            channels.clear()

    for cid, log, pub, data in messages:
        s = seq.get(cid, 0)
        seq[cid] = s + 1
        if not chunk:
            start = log
        chunk.append(framed(cid, s, log, pub, data))
        channels.add(cid)
        if len(chunk) >= chunk_messages or log - start >= chunk_span_ns:
            close()
    close()
    if message_index:
        total += MESSAGE_INDEX_BYTES * len(messages) + MESSAGE_INDEX_RECORD * index_records
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--fields", action="store_true")
    ap.add_argument("--level", type=int, default=3)
    ap.add_argument("--chunk-messages", type=int, default=1000)
    ap.add_argument("--chunk-span", type=float, default=0.1)
    ap.add_argument("--no-message-index", action="store_true")
    a = ap.parse_args()
    channels, messages, on_disk = read(a.file)
    span_ns = round(a.chunk_span * 1e9)
    size = lambda msgs: compressed_size(msgs, a.level, a.chunk_messages, span_ns,
                                        not a.no_message_index)
    whole = size(messages)
    print(f"{a.file}: {os.path.getsize(a.file)} bytes on disk, {len(messages)} messages, "
          f"chunks and message indexes {on_disk} bytes")
    print(f"re-encoded: {whole} bytes (zstd {a.level}, chunks of {a.chunk_messages} messages "
          f"or {a.chunk_span} s, "
          f"message indexes {'no' if a.no_message_index else 'yes'}); schemas, metadata, "
          f"attachments and summary not included")
    emptied = [(c, l, p, b"") for c, l, p, _ in messages]
    empty = size(emptied)
    framing = compressed_size(emptied, a.level, a.chunk_messages, span_ns, False)
    print(f"  of which message indexes {empty - framing}, record framing (every payload "
          f"emptied, compressed) {framing}, payloads {whole - empty}")
    print(f"{'topic':24} {'msgs':>7} {'payload':>6} {'raw':>10} {'alone':>10} {'marginal':>10} "
          f"{'B/msg':>6}")
    for cid, (topic, schema) in sorted(channels.items()):
        mine = [m for m in messages if m[0] == cid]
        if not mine:
            continue
        raw = sum(len(m[3]) for m in mine)
        alone = size(mine)
        marginal = whole - size([m for m in messages if m[0] != cid])
        print(f"{topic:24} {len(mine):7} {raw // len(mine):6} {raw:10} {alone:10} {marginal:10} "
              f"{marginal / len(mine):6.1f}")
    if not a.fields:
        return
    for cid, (topic, schema) in sorted(channels.items()):
        fields = layout(parse_ros2msg(schema))
        mine = sum(1 for m in messages if m[0] == cid)
        if fields is None or mine == 0:
            continue
        print(f"\n{topic}: marginal cost per field (bytes in the file, bytes per message)")
        for path, off, n in fields:
            zeroed = [(c, l, p, d[:off] + bytes(n) + d[off + n:]) if c == cid else (c, l, p, d)
                      for c, l, p, d in messages]
            saved = whole - size(zeroed)
            print(f"  {path:28} {n:3} B  {saved:9}  {saved / mine:6.2f}")


if __name__ == "__main__":
    sys.exit(main())
