"""The scenario library against a controller build, as pytest cases: one test per scenario, each check an assertion
that names it with its value and limit.

    PYTHONPATH=PREFIX/lib/python3.11/dist-packages \
    PTA_CONTROLLER_BUILD=path/to/my-controller pytest examples/pytest

PTA_CONTROLLER_BUILD: the executable under test (default: each scenario's own, the project's pta-controller);
PTA_SCENARIOS: the folder of scenario files (default: the repository's scenarios/). Each run's files (junit.xml,
summary.json, report.html, signals.csv, frames.log) stay in pytest's tmp_path for the failing cases' evidence.
"""
import os
import pathlib

import pytest

import pta

SCENARIOS = pathlib.Path(os.environ.get("PTA_SCENARIOS", pathlib.Path(__file__).parents[2] / "scenarios"))
CONTROLLER_BUILD = os.environ.get("PTA_CONTROLLER_BUILD", "")


@pytest.mark.parametrize("scenario", sorted(SCENARIOS.glob("*.yaml")), ids=lambda path: path.stem)
def test_scenario(scenario, tmp_path):
    described = pta.load_scenario(str(scenario))
    expected_failure = described["expect_failure"]
    result = pta.run(str(scenario), out=str(tmp_path / scenario.stem), controller_build=CONTROLLER_BUILD)
    failing = {case["name"]: case["message"] for case in result["testcases"] if case["status"] in ("failed", "error")}
    if expected_failure:  # the scenario shows a failure (a controller killed mid-move): exactly that one fails
        assert list(failing) == [expected_failure], f"expected only {expected_failure} to fail: {failing}"
        if described["expect_failure_cause"] == "controller_killed":  # by the scenario's kill, not on its own
            assert any(p["by_scenario"] for p in result["processes"]), f"not killed by the scenario: {result['processes']}"
        return
    for check in result["checks"]:
        if check["probe"] or check["skipped"]:
            continue  # a sweep's probes are judged by its verdict; a skipped check by the failure that cut the run
        assert check["passed"], f"{check['name']}: {check['message']} (value {check['value']} {check['unit']}, " \
                                f"limit {check['limit']}; report {result['out']}/report.html)"
    assert not failing, f"{result['verdict']}: {failing}"
