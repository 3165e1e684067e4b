#!/usr/bin/env python3
"""What a rig recording lacks of what was published on the loop topics.

    build/venv/bin/python bench/recording/recorder_drops.py RUN.mcap

Reads the file with the official readers. Per loop topic: messages and
distinct sample seqs recorded, against what the services' own final timing
reports (ehs/timing_stats, recorded in the same file) say was published:
sensor samples = seqs 0..max minus the plant's overruns (skipped periods);
filtered states = samples the filter received, less duplicates and rejected
(it answers each usable one); valve requests likewise from the controller;
valve commands: at least what the plant received, less duplicates. A
positive `missing` is what the recorder did not get.
"""

import collections
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

LOOP = ["ehs/sensor_sample", "ehs/filtered_state", "ehs/valve_request", "ehs/valve_command"]


def main():
    seqs = collections.defaultdict(set)
    count = collections.Counter()
    stats = {}
    with open(sys.argv[1], "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, channel, _, m in reader.iter_decoded_messages(topics=LOOP + ["ehs/timing_stats"]):
            if channel.topic == "ehs/timing_stats":
                stats[(m.service, m.topic)] = m  # the newest report of each
            else:
                seqs[channel.topic].add(m.stamp.seq)
                count[channel.topic] += 1

    def answered(service, topic):
        s = stats.get((service, topic))
        return None if s is None else s.received - s.duplicate - s.rejected

    plant = stats.get(("ehs-plant", "ehs/valve_command"))
    sensor = seqs["ehs/sensor_sample"]
    published = {
        "ehs/sensor_sample": None if plant is None or not sensor else max(sensor) + 1 - plant.overruns,
        "ehs/filtered_state": answered("ehs-filter", "ehs/sensor_sample"),
        "ehs/valve_request": answered("ehs-controller", "ehs/filtered_state"),
        "ehs/valve_command": None if plant is None else plant.received - plant.duplicate,
    }
    for t in LOOP:
        p = published[t]
        got = len(seqs[t])
        tail = "no timing report" if p is None else f"published {p}{' at least' if t == 'ehs/valve_command' else ''}, missing {p - got}"
        print(f"{t:20} {count[t]:8} messages, {got:8} distinct samples; {tail}")
    finals = [s.final_report for s in stats.values()]
    print(f"timing reports: {len(stats)}, final: {sum(finals)}")


if __name__ == "__main__":
    main()
