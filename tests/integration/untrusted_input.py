#!/usr/bin/python3
"""What a scenario file, a path, a log and a second run can do (docs/security.md), each case as an attacker or a
careless user would try it:

- names and paths from data run no command: output folders and a replayed log's folder named with $(touch PWNED),
  a qualify file's name and geometry names with quotes, '..' and commas;
- an output folder belongs to one process: a second run or diagnosis into a held folder exits 2 naming the holder and
  touches none of its files; a lock left by a killed process is taken over with a warning; a nightly with two
  scenarios of one name exits 2 naming both files;
- every file is written inside its folder through no link, and a folder holds one command's files: links planted for
  each file of a run (processes), a diagnosis, a replay, a qualification and a nightly redirect nothing; a folder
  reached through a link, one holding someone else's files, one holding the command's input are refused; names that
  would climb out ("...yaml") or displace a nightly's own file (junit.xml) are refused;
- nothing passes on nothing: replay of a log without valve commands, replay into a folder that cannot be made, and
  diagnose into one, exit 2 before the work;
- replay from another folder finds the scenario the run was given, relative to the folder the run started in;
- a CSV with a byte-order mark and quoted names is read, one with a column named twice refused; a YAML file with a
  second document refused.

usage: untrusted_input.py WORK_DIR"""
import glob
import os
import shutil
import signal
import subprocess
import time

from case_list import HARNESS, SOURCE, check, finish, work_folder

WORK = work_folder("untrusted_input")

def harness(*args, cwd=WORK, timeout=300):
    return subprocess.run([HARNESS, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd)


def pwned():
    return glob.glob(os.path.join(WORK, "**", "PWNED*"), recursive=True) + glob.glob("/tmp/PWNED*")


FIG7 = f"{SOURCE}/scenarios/paper_fig7.yaml"
PLANT = f"{SOURCE}/scenarios/plants/pta200.yaml"
injection = "x'$(touch PWNED)'y"

# --- names and paths from data run nothing -----------------------------------------------------------------------
run = harness("run", FIG7, "--inproc", "--out", f"out/{injection}")
check(run.returncode == 0 and os.path.exists(os.path.join(WORK, "out", injection, "report.html")) and not pwned(),
      f"run --out with a command in its name: exit {run.returncode}, the folder named as given, no PWNED {pwned()}")
quasi_static = harness("run", f"{SOURCE}/scenarios/diagnosis/quasi_static.yaml", "--inproc", "--out",
                       f"rec/{injection}")
recording = os.path.join(WORK, "rec", injection, "signals.csv")
diagnosis = harness("diagnose", recording, "--plant", PLANT, "--out", f"diag/{injection}", "--candidates",
                    "coulomb_friction")
check(quasi_static.returncode == 0 and diagnosis.returncode == 0 and not pwned(),
      f"diagnose of a recording in such a folder into another: exit {diagnosis.returncode}, no PWNED")
replay = harness("replay", os.path.join(WORK, "out", injection, "frames.log"), "--inproc")
check(replay.returncode == 0 and os.path.exists(os.path.join(WORK, "out", injection, "replay", "report.html"))
      and not pwned(), f"replay of a log in such a folder: exit {replay.returncode}, no PWNED {replay.stderr[-300:]}")

qualify_base = open(f"{SOURCE}/scenarios/qualify/geometries.yaml").read().replace(
    "plant: ", f"plant: {SOURCE}/scenarios/qualify/")
for what, text in [
        ("a quote and a gnuplot command in the qualify name",
         qualify_base.replace("name: geometries", "name: \"a'; system \\\"touch PWNED\\\"; print '\"")),
        ("a qualify name that climbs out of --out", qualify_base.replace("name: geometries", "name: ../../../elsewhere")),
        ("a comma in a geometry name", qualify_base.replace("{name: 200x200,", "{name: \"200,200\",")),
        ("a newline and a quote in a geometry name", qualify_base.replace("{name: 200x200,", "{name: \"a\\n'b\",")),
]:
    path = os.path.join(WORK, "qualify.yaml")
    open(path, "w").write(text)
    result = harness("qualify", path)
    check(result.returncode == 2 and "must be letters, digits" in result.stderr and not pwned()
          and not os.path.exists(os.path.join(WORK, "out", "qualify")) and not glob.glob("/elsewhere*"),
          f"{what}: exit {result.returncode}, refused by the name rule, nothing written")

# --- one process per output folder --------------------------------------------------------------------------------
held = os.path.join(WORK, "held")
first = subprocess.Popen([HARNESS, "run", FIG7, "--out", held], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, cwd=WORK)
deadline = time.time() + 30
while not os.path.exists(os.path.join(held, "frames.log.partial")) and time.time() < deadline:
    time.sleep(0.02)
second = harness("run", FIG7, "--inproc", "--out", held)
third = harness("diagnose", recording, "--plant", PLANT, "--out", held)
still_running = first.poll() is None
first_out, first_err = first.communicate(timeout=300)
check(still_running and second.returncode == 2 and f"in use by pid {first.pid}:" in second.stderr,
      f"a second run into a held folder exits 2 naming the holder: exit {second.returncode} {second.stderr[-300:]}")
check(third.returncode == 2 and f"in use by pid {first.pid}:" in third.stderr,
      f"a diagnosis into a held folder exits 2 naming the holder: exit {third.returncode}")
check(first.returncode == 0 and "paper_fig7: PASS" in first_out and not os.path.exists(os.path.join(held, "diagnosis.json")),
      f"the holder's run passes, its folder holds only its own files: exit {first.returncode}")
check(not os.path.exists(os.path.join(held, ".lock")), "the holder removes its lock when it ends")

killed = os.path.join(WORK, "killed")
victim = subprocess.Popen([HARNESS, "run", FIG7, "--out", killed], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL, cwd=WORK)
deadline = time.time() + 30
while not os.path.exists(os.path.join(killed, "frames.log.partial")) and time.time() < deadline:
    time.sleep(0.02)
victim.send_signal(signal.SIGKILL)
victim.wait()
time.sleep(1)  # its children follow it (parent-death signal)
after = harness("run", FIG7, "--inproc", "--out", killed)
check(after.returncode == 0 and f"taking over the output folder from pid {victim.pid}:" in after.stderr,
      f"a lock left by a killed run is taken over with a warning: exit {after.returncode} {after.stderr[-300:]}")

twins = os.path.join(WORK, "twins")
os.makedirs(twins)
for name in ["a.yaml", "b.yaml"]:
    shutil.copy(f"{SOURCE}/tests/nightly/quick_pass.yaml", os.path.join(twins, name))
    text = open(os.path.join(twins, name)).read().replace("plant: ", f"plant: {SOURCE}/tests/nightly/").replace(
        "controller: ", f"controller: {SOURCE}/tests/nightly/")
    open(os.path.join(twins, name), "w").write(text)
nightly = harness("nightly", "--scenarios", twins, "--out", os.path.join(WORK, "twins-out"))
check(nightly.returncode == 2 and "a.yaml and" in nightly.stderr and "b.yaml are both named 'quick_pass'" in nightly.stderr,
      f"a nightly with two scenarios of one name exits 2 naming both: exit {nightly.returncode} {nightly.stderr[-300:]}")

# --- every file inside its folder, through no link; a folder holds one command's files -----------------------------
victim = os.path.join(WORK, "victim")


def plant_links(folder):
    """Every file an earlier command left in `folder`, and the lock and partial names, become links to the victim."""
    names = [n for n in os.listdir(folder) if os.path.isfile(os.path.join(folder, n)) and n != ".pta-output"]
    for name in names + [".lock", "frames.log.partial", "summary.json.partial", "controller.log.partial"]:
        path = os.path.join(folder, name)
        if os.path.lexists(path):
            os.remove(path)
        os.symlink(victim, path)
    return names


quick = os.path.join(WORK, "quick")
os.makedirs(quick)
shutil.copy(twins + "/a.yaml", quick)
for what, args, folder in [
        ("run on processes", ["run", FIG7, "--out", "linked/run"], "linked/run"),
        ("diagnose", ["diagnose", recording, "--plant", PLANT, "--out", "linked/diag", "--candidates", "coulomb_friction"],
         "linked/diag"),
        ("replay", ["replay", os.path.join(WORK, "out", injection, "frames.log"), "--inproc", "--out", "linked/replay"],
         "linked/replay"),
        ("qualify", ["qualify", f"{SOURCE}/scenarios/qualify/geometries.yaml", "--out", "linked/qualify"], "linked/qualify"),
        ("nightly", ["nightly", "--scenarios", quick, "--out", "linked/nightly", "--history", "linked/history"],
         "linked/nightly"),
]:
    open(victim, "w").write("precious\n")
    first = harness(*args)
    planted = plant_links(os.path.join(WORK, folder))
    second = harness(*args)
    links = [n for n in os.listdir(os.path.join(WORK, folder)) if os.path.islink(os.path.join(WORK, folder, n))]
    check(first.returncode == 0 and second.returncode == 0 and open(victim).read() == "precious\n" and not links
          and len(planted) >= 2, f"{what} into a folder whose {len(planted)} files are links to another file: exit "
          f"{second.returncode}, the other file untouched, no link left {links} {second.stderr[-300:]}")

linked_out = os.path.join(WORK, "linked", "elsewhere")
os.makedirs(os.path.join(WORK, "linked", "target"))
os.symlink(os.path.join(WORK, "linked", "target"), linked_out)
through = harness("run", FIG7, "--inproc", "--out", linked_out)
check(through.returncode == 2 and "is a symbolic link" in through.stderr
      and not os.listdir(os.path.join(WORK, "linked", "target")),
      f"a run into a folder reached through a link exits 2 and writes nothing there: exit {through.returncode} "
      f"{through.stderr[-200:]}")
stale = harness("run", FIG7, "--inproc", "--out", "linked/run")
check(stale.returncode == 0 and not os.path.exists(os.path.join(WORK, "linked", "run", "controller.log"))
      and not glob.glob(os.path.join(WORK, "linked", "run", "*.partial")),
      "an in-process run after one on processes leaves none of its files (controller.log, *.partial)")
foreign = os.path.join(WORK, "foreign")
os.makedirs(foreign)
open(os.path.join(foreign, "notes.txt"), "w").write("mine\n")
refused = harness("run", FIG7, "--inproc", "--out", foreign)
check(refused.returncode == 2 and "which no pta-harness command wrote" in refused.stderr
      and os.listdir(foreign) == ["notes.txt"],
      f"a run into a folder of someone else's files exits 2 and keeps them: exit {refused.returncode} {os.listdir(foreign)}")
inside = harness("diagnose", recording, "--plant", PLANT, "--out", os.path.dirname(recording))
check(inside.returncode == 2 and "which this command reads" in inside.stderr and os.path.exists(recording),
      f"diagnose into the folder of its recording exits 2 and keeps it: exit {inside.returncode}")
reserved = os.path.join(WORK, "reserved")
os.makedirs(reserved)
for name, text in [("dots", "...yaml"), ("junit", "junit.xml.yaml")]:
    folder = os.path.join(reserved, name)
    os.makedirs(folder)
    body = open(twins + "/a.yaml").read()
    body = body.replace("name: quick_pass", "name: junit.xml") if name == "junit" else body.replace("name: quick_pass\n", "")
    open(os.path.join(folder, text), "w").write(body)
dots = harness("run", os.path.join(reserved, "dots", "...yaml"), "--inproc", cwd=os.path.join(reserved, "dots"))
check(dots.returncode == 2 and not os.path.exists(os.path.join(reserved, "dots", "junit.xml"))
      and not os.path.exists(os.path.join(reserved, "dots", "summary.json")),
      f"a scenario file '...yaml' writes nothing into out/..: exit {dots.returncode} {dots.stderr[-200:]}")
junit_named = harness("nightly", "--scenarios", os.path.join(reserved, "junit"), "--out", "reserved-night")
check(junit_named.returncode == 2 and "the nightly's own file" in junit_named.stderr,
      f"a nightly scenario named junit.xml is refused: exit {junit_named.returncode} {junit_named.stderr[-200:]}")

dashes = os.path.join(WORK, "dashes")
os.makedirs(dashes)
shutil.copy(PLANT, os.path.join(dashes, "--help"))
open(os.path.join(dashes, "--version"), "w").write(open(f"{SOURCE}/scenarios/controllers/paper.yaml").read().replace(
    "model: ../plants/pta200.yaml", f"model: {PLANT}"))
text = open(FIG7).read().replace("plant: plants/pta200.yaml", "plant: --help").replace(
    "controller: controllers/paper.yaml", "controller: --version")
open(os.path.join(dashes, "dashes.yaml"), "w").write(text)
flagged = harness("run", "dashes.yaml", "--out", "run", cwd=dashes)
check(flagged.returncode == 0 and "PASS" in flagged.stdout,
      f"plant and controller files named --help and --version reach the children as paths: exit {flagged.returncode} "
      f"{flagged.stdout.strip()} {flagged.stderr[-300:]}")

# --- nothing passes on nothing --------------------------------------------------------------------------------------
source_run = os.path.join(WORK, "out", injection)
silent = os.path.join(WORK, "no-valve")
os.makedirs(silent)
with open(os.path.join(source_run, "frames.log")) as log, open(os.path.join(silent, "frames.log"), "w") as out:
    out.writelines(line for line in log if " 110#" not in line)
shutil.copy(os.path.join(source_run, "summary.json"), silent)
empty = harness("replay", os.path.join(silent, "frames.log"), "--inproc")
check(empty.returncode == 2 and "no ValveCommand frame" in empty.stderr and not os.path.exists(os.path.join(silent, "replay")),
      f"replay of a log without valve commands exits 2 before the work: exit {empty.returncode} {empty.stderr[-200:]}")
blocker = os.path.join(WORK, "a-file")
open(blocker, "w").write("not a folder\n")
unwritable = harness("replay", os.path.join(source_run, "frames.log"), "--inproc", "--out", os.path.join(blocker, "r"))
check(unwritable.returncode == 2 and "cannot be made" in unwritable.stderr and "report" not in unwritable.stdout,
      f"replay into a folder that cannot be made exits 2 and names no report: exit {unwritable.returncode} "
      f"{unwritable.stdout.strip()}")
started = time.time()
diag_blocked = harness("diagnose", recording, "--plant", PLANT, "--out", os.path.join(blocker, "d"))
check(diag_blocked.returncode == 2 and "cannot be made" in diag_blocked.stderr and "fitting" not in diag_blocked.stderr,
      f"diagnose into a folder that cannot be made exits 2 before the fit: exit {diag_blocked.returncode}")

# --- replay from another folder finds the run's own scenario --------------------------------------------------------
relative = os.path.join(WORK, "relative")
os.makedirs(os.path.join(relative, "scenarios"))
for name in ["paper_fig7.yaml"]:
    text = open(f"{SOURCE}/scenarios/{name}").read().replace("plant: ", f"plant: {SOURCE}/scenarios/").replace(
        "controller: ", f"controller: {SOURCE}/scenarios/")
    open(os.path.join(relative, "scenarios", name), "w").write(text)
made = harness("run", "scenarios/paper_fig7.yaml", "--inproc", "--out", "run", cwd=relative)
decoy = os.path.join(WORK, "decoy", "scenarios")
os.makedirs(decoy)
open(os.path.join(decoy, "paper_fig7.yaml"), "w").write("name: decoy\n")  # what the old resolution loaded
elsewhere = harness("replay", os.path.join(relative, "run", "frames.log"), "--inproc", cwd=os.path.dirname(decoy))
check(made.returncode == 0 and elsewhere.returncode == 0 and "no difference in" in elsewhere.stdout,
      f"replay from another folder resolves the run's relative scenario path: exit {elsewhere.returncode} "
      f"{elsewhere.stdout.strip()} {elsewhere.stderr[-200:]}")

# --- small things: CSV headers, YAML documents ---------------------------------------------------------------------
profile = os.path.join(WORK, "profile-bom.csv")
open(profile, "wb").write(b'\xef\xbb\xbf"t","v"\n0.0,0\n0.1,0.3\n0.6,0\n1.0,-0.5\n1.5,0\n2.0,0\n')
bom = harness("simulate", PLANT, "--valve", profile, "--out", os.path.join(WORK, "bom.csv"))
check(bom.returncode == 0, f"a valve profile with a byte-order mark and quoted names is read: exit {bom.returncode} "
      f"{bom.stderr[-200:]}")
twice = os.path.join(WORK, "profile-twice.csv")
open(twice, "w").write("t,v,v\n0,0,0\n1,0.1,0.2\n")
dup = harness("simulate", PLANT, "--valve", twice, "--out", os.path.join(WORK, "twice.csv"))
check(dup.returncode == 2 and "names column 'v' twice (columns 2 and 3)" in dup.stderr,
      f"a header naming v twice is refused: exit {dup.returncode} {dup.stderr[-200:]}")
two_docs = os.path.join(WORK, "two-docs.yaml")
open(two_docs, "w").write(open(FIG7).read().replace("plant: ", f"plant: {SOURCE}/scenarios/").replace(
    "controller: ", f"controller: {SOURCE}/scenarios/") + "---\nname: other\n")
docs = harness("run", two_docs, "--inproc", "--out", "two-docs")
check(docs.returncode == 2 and "a second document (---)" in docs.stderr,
      f"a scenario file with a second YAML document is refused: exit {docs.returncode} {docs.stderr[-200:]}")

check(not pwned(), f"no PWNED file anywhere: {pwned()}")
finish()
