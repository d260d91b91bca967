#!/usr/bin/env python3
"""The repository's layout holds: no folder has more than 15 source files of its own (its subfolders apart), and every
include points down the layers: a top-level library uses only those before it in LAYERS, and a room of harness/ only
the rooms listed before it in harness/CMakeLists.txt (PTA_HARNESS_ROOMS).

usage: layout.py SOURCE_DIR"""
import collections
import os
import re
import subprocess
import sys

MAX_FILES = 15
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".py", ".js")
# The libraries from the bottom up (the controller file reads the effects a diagnosis found in the emulator's
# vocabulary); tests/, bench/, python/ and examples/ stand on all of them.
LAYERS = ["common", "model", "protocol", "emulator", "controller", "diagnose", "harness"]


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def main():
    source = sys.argv[1]
    tracked = subprocess.run(["git", "-C", source, "ls-files"], capture_output=True, text=True, check=True).stdout
    files = [f for f in tracked.splitlines() if f.endswith(SOURCE_SUFFIXES) and not f.startswith("third_party/")]
    if not files:
        fail(f"{source} tracks no source files")

    problems = []
    per_folder = collections.Counter(os.path.dirname(f) for f in files)
    for folder, count in sorted(per_folder.items()):
        if count > MAX_FILES:
            problems.append(f"{folder or '.'}/ holds {count} source files of its own, more than {MAX_FILES}")

    cmake = open(os.path.join(source, "harness", "CMakeLists.txt"), encoding="utf-8").read()
    rooms_line = re.search(r"set\(PTA_HARNESS_ROOMS ([^)]*)\)", cmake)
    if rooms_line is None:
        fail("harness/CMakeLists.txt: no set(PTA_HARNESS_ROOMS ...)")
    rooms = rooms_line.group(1).split()
    for room in rooms:
        if not os.path.isdir(os.path.join(source, "harness", room)):
            problems.append(f"harness/CMakeLists.txt names the room {room}, which is no folder")
    for entry in os.listdir(os.path.join(source, "harness")):
        if os.path.isdir(os.path.join(source, "harness", entry)) and entry not in rooms:
            problems.append(f"harness/{entry}/ is in no place of PTA_HARNESS_ROOMS")

    def rank(path):
        """(layer, room) of a file or an included header; None outside the layered libraries."""
        parts = path.split("/")
        if parts[0] not in LAYERS:
            return None
        room = rooms.index(parts[1]) if parts[0] == "harness" and len(parts) > 2 and parts[1] in rooms else -1
        return LAYERS.index(parts[0]), room

    include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
    for f in files:
        here = rank(f)
        if here is None or not f.endswith((".cpp", ".hpp")):
            continue
        text = open(os.path.join(source, f), encoding="utf-8").read()
        for header in include.findall(text):
            there = rank(header)
            if there is None or there[0] < here[0]:
                continue
            if there[0] > here[0]:
                problems.append(f"{f} includes {header}: {LAYERS[here[0]]}/ is below {LAYERS[there[0]]}/")
            elif there[1] > here[1]:
                problems.append(f"{f} includes {header}: harness/{rooms[here[1]]}/ is listed before "
                                f"harness/{rooms[there[1]]}/ in PTA_HARNESS_ROOMS")
    if problems:
        fail("the layout is broken:\n  " + "\n  ".join(problems))
    print(f"{len(files)} source files in {len(per_folder)} folders, none above {MAX_FILES}; "
          f"includes point down {len(LAYERS)} layers and {len(rooms)} rooms of harness/")


main()
