#!/usr/bin/python3
"""examples/pytest against the scenario library: every case passes with the project's pta-controller, and against
pta-controller-wrong-sign the cases fail as pytest failures that name the failing check with its value."""
import os
import subprocess
import sys

BUILD, SOURCE = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"]
EXAMPLE = os.path.join(SOURCE, "examples", "pytest")


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


def pytest(controller_build, *selection):
    env = dict(os.environ, PTA_CONTROLLER_BUILD=controller_build)
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", EXAMPLE, *selection],
                         capture_output=True, text=True, env=env, timeout=280)
    print(run.stdout[-3000:])
    return run


good = pytest("")
if good.returncode != 0 or " passed" not in good.stdout or "failed" in good.stdout:
    fail(f"the library against pta-controller: pytest exited {good.returncode}")
wrong = pytest(os.path.join(BUILD, "bin", "pta-controller-wrong-sign"), "-k", "paper_fig7 and not antiwindup")
if wrong.returncode != 1 or "1 failed" not in wrong.stdout:
    fail(f"paper_fig7 against the wrong-sign build: pytest exited {wrong.returncode}, not 1 with one failure")
if "AssertionError: move 1: max_tracking_error: max |e|" not in wrong.stdout:
    fail("the failure does not name the failing check and its value")
print("PASSED")
