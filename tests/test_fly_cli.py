"""``rotorlab fly`` and scenario files (issue 14): the run, its files and summary, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rotorlab.cli.app import app
from rotorlab.control.scenario import load_scenario, run_scenario
from rotorlab.errors import SpecError
from rotorlab.sim import Result

DATA = Path(__file__).parent / "data"
SCENARIO = DATA / "hover-body-scenario.yaml"
VEHICLE = str(DATA / "hover-body.yaml")
runner = CliRunner()


def test_fly_writes_netcdf_and_plot_and_prints_the_summary(tmp_path):
    out, png = tmp_path / "run.nc", tmp_path / "run.png"
    res = runner.invoke(app, ["fly", VEHICLE, str(SCENARIO), "--no-compile", "--out", str(out), "--plot", str(png),
                              "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.output[res.output.index("{"):])
    saved = Result.load(out)
    # truth, commands, measurements, estimates, innovation tests and references all in the file
    for name in ("base.x", "input.fx", "meas.gps.n", "est.base.x", "std.base.x", "nis.gps", "nees", "ref.base.x"):
        assert name in saved, name
    assert saved.groups["measurement"][0] == "meas.gps.n"
    # the summary's tracking error is the file's ref - truth
    e = saved["ref.base.x"] - saved["base.x"]
    assert summary["tracking"]["base.x"]["rms"] == pytest.approx(float(np.sqrt(np.mean(e**2))), rel=1e-12)
    assert summary["consistency"]["nis.gps"]["dof"] == 6
    assert png.stat().st_size > 10_000
    # the step is flown: 1 m north by the end of 2 s... at least most of the way, and z held
    assert saved["base.x"][-1] > 0.5 and abs(saved["base.z"][-1] + 10.0) < 0.3


def test_scenario_run_is_reproducible_by_seed():
    a = run_scenario(SCENARIO, VEHICLE, compiled=False, duration=1.0)
    b = run_scenario(SCENARIO, VEHICLE, compiled=False, duration=1.0)
    c = run_scenario(SCENARIO, VEHICLE, compiled=False, duration=1.0, seed=9)
    assert np.array_equal(a["meas.gps.n"], b["meas.gps.n"], equal_nan=True) and np.array_equal(a.states, b.states)
    assert not np.allclose(a["meas.gps.n"][:-1], c["meas.gps.n"][:-1])     # (no reading at the end: NaN)


def test_bad_scenarios_are_one_line_errors_with_exit_code_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENARIO.read_text().replace("rate_hz: 20\n  discrete", "rate_hz: 15\n  discrete"))
    res = runner.invoke(app, ["fly", VEHICLE, str(bad), "--no-compile"])
    assert res.exit_code == 2 and "controller period 0.0666667 s is not a whole multiple of the plant step 0.05 s" \
        in " ".join(res.output.split()) and "Traceback" not in res.output
    bad.write_text(SCENARIO.read_text().replace("name: gyro", "name: gyro, body: rotor"))
    res = runner.invoke(app, ["fly", VEHICLE, str(bad), "--no-compile"])
    assert res.exit_code == 2 and "sensor 'gyro': unknown body 'rotor'" in " ".join(res.output.split())
    bad.write_text(SCENARIO.read_text().replace("  base.z: -10.0", "  base.h: -10.0"))
    res = runner.invoke(app, ["fly", VEHICLE, str(bad), "--no-compile"])
    assert res.exit_code == 2 and "LQR reference 'base.h' is not a state" in " ".join(res.output.split())
    bad.write_text(SCENARIO.read_text().replace("duration: 2.0", "duraton: 2.0"))
    with pytest.raises(SpecError, match=r"duraton: unknown field"):
        load_scenario(bad)
    res = runner.invoke(app, ["fly", VEHICLE, str(tmp_path / "missing.yaml")])
    assert res.exit_code == 2 and "does not exist" in " ".join(res.output.split())
    out = tmp_path / "keep.nc"
    out.write_text("user data")
    res = runner.invoke(app, ["fly", VEHICLE, str(bad), "--out", str(out)])
    assert res.exit_code == 2 and out.read_text() == "user data"        # a failed run leaves the file alone
