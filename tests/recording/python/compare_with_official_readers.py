#!/usr/bin/env python3
"""Reads a recording with the official readers (PyPI mcap + mcap-ros2-support)
and compares every message, field for field, with what the C++ side wrote
(`ehs-report json`'s dump of the same file). Also checks the CRCs (chunks and
data section, by the official stream reader), the summary's statistics
against the messages, the run metadata and the attachments.

usage: compare_with_official_readers.py RECORDING.mcap DUMP.jsonl [--expect-topic T ...]
Exit 0 when everything agrees; 1 with the first differences otherwise.
"""
import argparse
import json
import math
import sys

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap.records import Chunk, DataEnd, Footer
from mcap_ros2.decoder import DecoderFactory


def flatten(obj, prefix, out):
    """Fields as ehs-report names them: nested a.b, fixed arrays name_i."""
    for name in obj.__slots__:
        value = getattr(obj, name)
        key = prefix + name
        if hasattr(value, "__slots__"):
            flatten(value, key + ".", out)
        elif isinstance(value, (list, tuple)):
            for i, v in enumerate(value):
                if hasattr(v, "__slots__"):
                    flatten(v, f"{key}_{i}.", out)
                else:
                    out[f"{key}_{i}"] = v
        else:
            out[key] = value
    return out


def same(a, b):
    """Equal values of the same type; floats bit for bit (NaN = NaN, -0.0 != 0.0)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)
    return a == b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("recording")
    ap.add_argument("dump")
    ap.add_argument("--expect-topic", action="append", default=[])
    args = ap.parse_args()
    errors = []

    def error(what):
        errors.append(what)
        if len(errors) <= 20:
            print("DIFF:", what)

    expected = [json.loads(line) for line in open(args.dump, encoding="utf-8")]

    # The official stream reader with CRC validation: every chunk's CRC and
    # the data section's CRC (raises on a mismatch).
    chunks = 0
    with open(args.recording, "rb") as f:
        saw_data_end = saw_footer = False
        for record in StreamReader(f, validate_crcs=True, emit_chunks=True).records:
            chunks += isinstance(record, Chunk)
            saw_data_end |= isinstance(record, DataEnd)
            saw_footer |= isinstance(record, Footer)
    if not (saw_data_end and saw_footer):
        error("no data end or footer record")

    with open(args.recording, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        got = []
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            if schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
                error(f"{channel.topic}: schema {schema.encoding}, messages {channel.message_encoding}")
            got.append((channel, message, flatten(decoded, "", {})))
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        attachments = {a.name: a.data for a in reader.iter_attachments()}

    if len(got) != len(expected):
        error(f"{len(got)} messages decoded by mcap-ros2-support, {len(expected)} in the C++ dump")
    # The seeking reader returns chunks in file order, so both are in file order.
    fields_compared = 0
    for i, ((channel, message, fields), want) in enumerate(zip(got, expected)):
        where = f"message {i} ({channel.topic})"
        for key, value in (("topic", channel.topic), ("sequence", message.sequence),
                           ("log_time", message.log_time), ("publish_time", message.publish_time)):
            if value != want[key]:
                error(f"{where}: {key} {value!r} (Python) != {want[key]!r} (C++)")
        if list(fields) != list(want["fields"]):
            error(f"{where}: fields {list(fields)} (Python) != {list(want['fields'])} (C++)")
            continue
        for name, value in fields.items():
            fields_compared += 1
            if not same(value, want["fields"][name]):
                error(f"{where}: {name} = {value!r} (Python) != {want['fields'][name]!r} (C++)")

    # The summary agrees with the data.
    stats = summary.statistics
    counts = {}
    for channel, message, _ in got:
        counts[channel.id] = counts.get(channel.id, 0) + 1
    if stats.message_count != len(got):
        error(f"statistics: {stats.message_count} messages, {len(got)} read")
    for cid, n in stats.channel_message_counts.items():
        if counts.get(cid, 0) != n:
            error(f"statistics: channel {cid} {n} messages, {counts.get(cid, 0)} read")
    if got:
        times = [m.log_time for _, m, _ in got]
        if (stats.message_start_time, stats.message_end_time) != (min(times), max(times)):
            error(f"statistics: time range {stats.message_start_time}..{stats.message_end_time}, "
                  f"messages {min(times)}..{max(times)}")
    if stats.chunk_count != chunks or len(summary.chunk_indexes) != chunks:
        error(f"{chunks} chunks, statistics say {stats.chunk_count}, "
              f"{len(summary.chunk_indexes)} chunk indexes")
    topics = {c.topic for c in summary.channels.values()}
    for t in args.expect_topic:
        if t not in topics:
            error(f"no channel {t}")
        elif not any(c.topic == t for c, _, _ in got):
            error(f"no message on {t}")

    run = metadata.get("ehs_run", {})
    for key in ("software_version", "source", "clock", "controller", "gains_preset", "label",
                "start_time_unix_ns"):
        if key not in run:
            error(f"run metadata has no {key}")
    if "scenario.pbtxt" not in attachments or b"duration_s" not in attachments["scenario.pbtxt"]:
        error("no scenario.pbtxt attachment")

    print(f"{len(got)} messages on {len(counts)} topics, {fields_compared} fields compared, "
          f"{chunks} chunks (CRCs checked), source {run.get('source')}, "
          f"{len(errors)} differences")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
