#!/usr/bin/python3
"""Decodes the frames our codec wrote with Debian's python3-canmatrix and compares every signal.

usage: canmatrix_agrees.py DBC LOG CSV
"""
import csv
import sys

import canmatrix.formats


def main(dbc_path, log_path, csv_path):
    db = canmatrix.formats.loadp_flat(dbc_path)
    frames = []
    with open(log_path) as log:
        for text in log:
            stamp, interface, frame = text.split()
            can_id, data = frame.split("#")
            frames.append((int(can_id, 16), bytearray.fromhex(data)))
    expected = {}
    with open(csv_path) as table:
        for row in csv.DictReader(table):
            expected.setdefault(int(row["line"]), {})[row["signal"]] = (row["message"], float(row["value"]))
    checked = 0
    for line, (can_id, data) in enumerate(frames):
        frame = db.frame_by_id(canmatrix.ArbitrationId(can_id))
        if frame is None:
            sys.exit(f"line {line}: canmatrix knows no frame 0x{can_id:X}")
        decoded = frame.decode(data)
        for signal, (message, value) in expected[line].items():
            if frame.name != message:
                sys.exit(f"line {line}: canmatrix calls 0x{can_id:X} {frame.name}, we call it {message}")
            theirs = float(decoded[signal].phys_value)
            if abs(theirs - value) > 1e-9 * max(1.0, abs(value)):
                sys.exit(f"line {line}: {message}.{signal}: canmatrix {theirs}, codec {value}")
            checked += 1
    print(f"canmatrix agrees on {checked} signals in {len(frames)} frames")
    if checked == 0:
        sys.exit("nothing compared")


if __name__ == "__main__":
    main(*sys.argv[1:])
