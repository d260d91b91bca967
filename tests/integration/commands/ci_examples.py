#!/usr/bin/python3
"""The CI files of examples/ci (GitLab CI, GitHub Actions, Jenkins) as a CI server would run them, with two shards on
this machine: each file is parsed, its shard jobs' commands run for shard 0 and 1 (the server's variables set, the
artifacts carried from the shard jobs to the merge job as the server carries them), then its merge job's commands.
The merged junit.xml must hold what one unsharded nightly of the same scenarios holds, testcase by testcase (valid
against tests/junit/junit.xsd), and the history one night with every scenario's summary. Then what a merge refuses: a
missing shard, a shard given twice, a folder that is no nightly's. The scenarios are tests/nightly's (one passing,
one failing, one failing as it expects, one that does not load, one that cannot start); ci/nightly runs the built
pta-harness (PTA_HARNESS) on them (PTA_SCENARIOS).

usage: ci_examples.py WORK_DIR"""
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import yaml

from rig_processes import junit_problem

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
HARNESS = os.path.join(BUILD, "bin", "pta-harness")
EXAMPLES = os.path.join(SOURCE, "examples", "ci")
SHARDS = 2
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def workspace(name):
    """A checkout as a CI job sees it: ci/nightly in it, nothing else of the source tree needed."""
    folder = os.path.join(WORK, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(os.path.join(folder, "ci"))
    shutil.copy(os.path.join(SOURCE, "ci", "nightly"), os.path.join(folder, "ci", "nightly"))
    return folder


def shell(commands, cwd, variables):
    """The commands as a job's shell runs them (stopping at the first that fails); its exit code."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("GTEST_")}
    env.update(PTA_HARNESS=HARNESS, PTA_SCENARIOS=os.path.join(SOURCE, "tests", "nightly"), **variables)
    run = subprocess.run(["bash", "-euc", "\n".join(commands)], cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=300)
    if run.returncode not in (0, 1):
        print(run.stdout[-2000:], run.stderr[-2000:])
    return run.returncode


def testcases(junit):
    return sorted((suite.get("name"), case.get("name"),
                   next((c.tag for c in case if c.tag in ("failure", "error", "skipped")), "passed"))
                  for suite in ElementTree.parse(junit).getroot() for case in suite.findall("testcase"))


reference_dir = workspace("reference")
check(shell(["ci/nightly --out out/all"], reference_dir, {}) == 1, "one unsharded nightly fails as quick_fail fails")
reference = testcases(os.path.join(reference_dir, "out", "all", "junit.xml"))
summaries = sorted(n for n in os.listdir(os.path.join(reference_dir, "out", "all"))
                   if os.path.exists(os.path.join(reference_dir, "out", "all", n, "summary.json")))


def merged_as_one_night(name, folder, merged):
    junit = os.path.join(folder, merged, "junit.xml")
    check(os.path.exists(junit) and not junit_problem(junit), f"{name}: the merged junit.xml is valid JUnit")
    got = testcases(junit) if os.path.exists(junit) else []
    check(got == reference, f"{name}: the merge holds the unsharded night's {len(reference)} testcases"
          + ("" if got == reference else f": {sorted(set(got) ^ set(reference))}"))
    history = os.path.join(folder, "history")
    nights = sorted(os.listdir(history)) if os.path.isdir(history) else []
    kept = sorted(n.removesuffix(".json") for n in os.listdir(os.path.join(history, nights[0]))) if nights else []
    check(len(nights) == 1 and kept == summaries, f"{name}: the history keeps one night of {kept}, {summaries} ran")
    index = open(os.path.join(folder, merged, "index.html")).read() if os.path.exists(
        os.path.join(folder, merged, "index.html")) else ""
    links = re.findall(r'<a href="([^"]*/report.html)">', index)
    check(links and all(os.path.exists(os.path.join(folder, merged, link)) for link in links),
          f"{name}: the merged index links each report in its shard's folder: {links}")


# GitLab CI: `parallel` jobs with CI_NODE_TOTAL and CI_NODE_INDEX (1-based); their artifacts (out/) all reach the
# merge job's checkout.
gitlab = yaml.safe_load(open(os.path.join(EXAMPLES, "gitlab-ci.yml")))
check(gitlab["nightly"]["parallel"] >= 2 and gitlab["merge"]["needs"] == ["nightly"] and
      gitlab["merge"]["artifacts"]["reports"]["junit"] == "out/nightly/junit.xml",
      "gitlab-ci.yml: parallel shards, a merge job after them publishing its JUnit")
folder = workspace("gitlab")
codes = [shell(gitlab["nightly"]["script"], folder, {"CI_NODE_TOTAL": str(SHARDS), "CI_NODE_INDEX": str(k + 1)})
         for k in range(SHARDS)]
check(all(c in (0, 1) for c in codes) and 1 in codes, f"gitlab-ci.yml: the shards ran, one failing at least: {codes}")
check(shell(gitlab["merge"]["script"], folder, {}) == 1, "gitlab-ci.yml: the merge job fails as the night does")
merged_as_one_night("gitlab-ci.yml", folder, "out/nightly")

# GitHub Actions: a matrix; each shard's artifact is downloaded into out/ARTIFACT-NAME/ of the merge job.
github = yaml.safe_load(open(os.path.join(EXAMPLES, "github-nightly.yml")))
jobs = github["jobs"]
check(len(jobs["nightly"]["strategy"]["matrix"]["shard"]) >= 2 and jobs["merge"]["needs"] == "nightly",
      "github-nightly.yml: a matrix of shards, a merge job after them")
folder = workspace("github")
for shard in range(SHARDS):
    def expand(text):
        return re.sub(r"\$\{\{ *matrix\.shard *\}\}", str(shard), str(text))
    env = {k: expand(v) for k, v in jobs["nightly"]["env"].items()}
    env["GTEST_TOTAL_SHARDS"] = str(SHARDS)
    steps = jobs["nightly"]["steps"]
    shell([expand(s["run"]) for s in steps if "run" in s], folder, env)
    upload = next(s for s in steps if s.get("uses", "").startswith("actions/upload-artifact"))
    shutil.copytree(os.path.join(folder, expand(upload["with"]["path"])),
                    os.path.join(folder, "out", expand(upload["with"]["name"])))
code = shell([s["run"] for s in jobs["merge"]["steps"] if "run" in s], folder, {})
check(code == 1, f"github-nightly.yml: the merge job fails as the night does: exit {code}")
merged_as_one_night("github-nightly.yml", folder, "out/nightly")

# Jenkins: a matrix on SHARD with GTEST_TOTAL_SHARDS in the environment, the shards' out/shard-N stashed and
# unstashed into the merge stage's workspace.
jenkinsfile = open(os.path.join(EXAMPLES, "Jenkinsfile")).read()
values = re.search(r"axis \{ name 'SHARD'; values ([^}]*)\}", jenkinsfile)
commands = re.findall(r"^\s*sh '([^']*)'", jenkinsfile, re.M)
check(values is not None and len(commands) == 2 and "GTEST_TOTAL_SHARDS = '" in jenkinsfile,
      f"Jenkinsfile: a SHARD matrix, a shard and a merge command: {commands}")
folder = workspace("jenkins")
for shard in range(SHARDS):
    shell([commands[0]], folder, {"SHARD": str(shard), "GTEST_TOTAL_SHARDS": str(SHARDS)})
check(shell([commands[1]], folder, {}) == 1, "Jenkinsfile: the merge stage fails as the night does")
merged_as_one_night("Jenkinsfile", folder, "out/nightly")

# What a merge refuses, each naming what is wrong (exit 2): nothing of the night may go missing unseen.
shards = [os.path.join(folder, "out", f"shard-{k}") for k in range(SHARDS)]
for label, given, expected in (
        ("a missing shard", shards[:1], f"shard 1 of {SHARDS} is missing"),
        ("a shard given twice", [shards[0], shards[0]], f"shard 0 of {SHARDS} is given twice"),
        ("a folder that is no nightly's", [shards[0], os.path.join(folder, "ci")], "ci/nightly.json: cannot be read")):
    run = subprocess.run([HARNESS, "nightly", "--merge", *given, "--out", os.path.join(WORK, "refused")],
                         capture_output=True, text=True, timeout=60)
    check(run.returncode == 2 and expected in run.stderr, f"{label}: exit {run.returncode}, {run.stderr.strip()[-200:]}")
print("PASSED" if ok else "FAILED")
sys.exit(0 if ok else 1)
