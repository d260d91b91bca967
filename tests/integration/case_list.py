"""A test of many cases: each printed `ok` or `FAIL` as it is checked, the test failing at its end if any did.

WORK is the test's own folder under the one ctest gives (argv[1]), new for each run."""
import os
import shutil
import sys

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.environ["PTA_SOURCE"]
HARNESS = f"{BUILD}/bin/pta-harness"
failures = []


def work_folder(name):
    path = os.path.join(sys.argv[1], name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def finish():
    if failures:
        print(f"FAILED: {len(failures)} cases")
        sys.exit(1)
    print("PASSED")
