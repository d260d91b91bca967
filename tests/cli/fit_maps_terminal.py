#!/usr/bin/python3
"""fit-maps shows its quality block once (issue 36): on a terminal, where stdout and stderr both appear, the YAML on
stdout carries it as comments and stderr does not repeat it; with stdout in a file or with --out, stderr shows it."""
import os
import pty
import subprocess
import sys
import tempfile

harness, grid = sys.argv[1], sys.argv[2]
command = [harness, "fit-maps", grid, "--force-degrees", "4,2", "--volume-degrees", "2,1"]
marker = "# force: residual RMS"


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


# stdout and stderr on one terminal, as a user sees them.
leader, follower = pty.openpty()
process = subprocess.Popen(command, stdout=follower, stderr=follower)
os.close(follower)
seen = b""
while True:
    try:
        chunk = os.read(leader, 65536)
    except OSError:  # EIO: the program closed the terminal
        break
    if not chunk:
        break
    seen += chunk
if process.wait() != 0:
    fail(f"fit-maps on a terminal exited with {process.returncode}")
if seen.decode().count(marker) != 1:
    fail(f"the terminal shows the quality block {seen.decode().count(marker)} times")
# stdout in a file, and --out: the terminal (stderr) shows it once.
with tempfile.TemporaryDirectory() as folder:
    for extra, stdout in (([], open(os.path.join(folder, "maps.yaml"), "w")),
                          (["--out", os.path.join(folder, "out.yaml")], subprocess.DEVNULL)):
        done = subprocess.run(command + extra, stdout=stdout, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0 or done.stderr.count(marker) != 1:
            fail(f"fit-maps {' '.join(extra) or '> FILE'}: exit {done.returncode}, stderr shows the block "
                 f"{done.stderr.count(marker)} times")
print("fit-maps shows its quality block once on a terminal, a piped stdout and --out")
