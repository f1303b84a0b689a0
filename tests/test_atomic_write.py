"""Nothing the user had is lost: a save that fails half-way (an error in the writer, a file-size
limit, Ctrl-C) leaves the old file byte for byte and no temporary file; outputs are checked before a
command computes anything and may not be one of its own inputs; an interrupted sweep keeps its points.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

import rotorlab
from rotorlab.atomic_write import atomic_path, write_text
from rotorlab.errors import SaveError
from rotorlab.sim.result import Result

runner = CliRunner()
OLD = b"# the user's precious file\n1,2,3\n" * 50


def small_result(n: int = 200) -> Result:
    t = np.linspace(0.0, 1.0, n)
    return Result(t, {"x": np.sin(t), "input.u": np.cos(t)}, {"x": "m", "input.u": "N"},
                  {"model": "toy", "method": "rk4"}, groups={"state": ["x"], "input": ["input.u"], "output": []})


def only_file(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def half_then(exc):
    """A writer that writes half of something and then fails with ``exc``."""
    def write(self, target, *args, **kwargs):
        with open(target, "wb") if isinstance(target, (str, os.PathLike)) else _nullcontext(target) as fh:
            data = b"partial data " * 1000
            fh.write(data if "b" in getattr(fh, "mode", "b") else data.decode())
        raise exc
    return write


class _nullcontext:
    def __init__(self, fh):
        self.fh = fh

    def __enter__(self):
        return self.fh

    def __exit__(self, *exc):
        return False


def _save_nc(path):
    small_result().save(path)


def _save_csv(path):
    small_result().save(path)


def _save_png(path):
    from rotorlab.plots import plot_result
    plot_result(small_result(), ["x"], out=path)


def _save_stick(path):
    from rotorlab.sim.scenarios import write_stick_record
    write_stick_record(path, {"time": np.arange(5.0), "u": np.ones(5)})


def _save_log(path):
    from rotorlab.ident.flight_log import write_flight_log
    write_flight_log(pd.DataFrame({"x": np.arange(3.0)}, index=pd.Index(np.arange(3.0), name="time")), path)


def _save_json(path):
    write_text(path, json.dumps({"x0": [1, 2, 3]}))


# (what is saved, its file name, the writer to break: (object, attribute))
WRITERS = [
    ("result NetCDF", "run.nc", _save_nc, (xr.Dataset, "to_netcdf")),
    ("result CSV", "run.csv", _save_csv, (pd.DataFrame, "to_csv")),
    ("figure", "plot.png", _save_png, ("matplotlib.figure.Figure", "savefig")),
    ("stick record", "sticks.csv", _save_stick, (pd.DataFrame, "to_csv")),
    ("flight log", "log.csv", _save_log, None),
    ("operating point", "op.json", _save_json, None),
]


def _break(monkeypatch, target, exc):
    if target is None:           # text writers: the file object writes half of the text, then fails
        import builtins
        real = builtins.open

        class Failing:
            def __init__(self, fh):
                self.fh = fh

            def write(self, text):
                self.fh.write(text[:len(text) // 2])
                raise exc

            def __getattr__(self, name):
                return getattr(self.fh, name)

            def __enter__(self):
                return self

            def __exit__(self, *a):
                return self.fh.__exit__(*a)

        def fake_open(file, mode="r", *args, **kwargs):
            fh = real(file, mode, *args, **kwargs)
            return Failing(fh) if "w" in mode and ".tmp" in str(file) else fh
        monkeypatch.setattr(builtins, "open", fake_open)
        return
    owner, name = target
    if isinstance(owner, str):
        import importlib
        module, cls = owner.rsplit(".", 1)
        owner = getattr(importlib.import_module(module), cls)
    monkeypatch.setattr(owner, name, half_then(exc))


@pytest.mark.parametrize("what,name,save,target", WRITERS, ids=[w[0] for w in WRITERS])
@pytest.mark.parametrize("exc", [OSError(28, "No space left on device"), KeyboardInterrupt()],
                         ids=["disk-full", "ctrl-c"])
def test_a_save_that_fails_half_way_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, what, name, save,
                                                                          target, exc):
    path = tmp_path / name
    path.write_bytes(OLD)
    _break(monkeypatch, target, exc)
    expected = KeyboardInterrupt if isinstance(exc, KeyboardInterrupt) else SaveError
    with pytest.raises(expected) as info:
        save(path)
    monkeypatch.undo()
    assert path.read_bytes() == OLD
    assert only_file(tmp_path) == [name]
    if expected is SaveError:
        message = str(info.value)
        assert str(path) in message and "\n" not in message and "No space left" in message


def test_a_successful_save_replaces_the_file_keeps_its_permissions_and_follows_a_link(tmp_path):
    path = tmp_path / "run.csv"
    path.write_bytes(OLD)
    os.chmod(path, 0o640)
    small_result().save(path)
    back = Result.load(path)
    np.testing.assert_array_equal(back["x"], np.sin(np.linspace(0, 1, 200)))
    assert (path.stat().st_mode & 0o777) == 0o640 and only_file(tmp_path) == ["run.csv", "run.csv.meta.json"]
    link = tmp_path / "latest.nc"
    real = tmp_path / "runs" / "r1.nc"
    real.parent.mkdir()
    real.write_bytes(OLD)
    link.symlink_to(real)
    small_result().save(link)
    assert link.is_symlink() and real.read_bytes() != OLD
    np.testing.assert_array_equal(Result.load(link)["x"], back["x"])


def test_a_writer_that_takes_a_path_gets_one_with_the_target_suffix(tmp_path):
    with atomic_path(tmp_path / "fig.svg") as tmp:
        assert tmp.suffix == ".svg" and tmp.parent == tmp_path and tmp.name.startswith(".fig.svg.")
        tmp.write_text("<svg/>")
    assert (tmp_path / "fig.svg").read_text() == "<svg/>" and only_file(tmp_path) == ["fig.svg"]


FSIZE_SCRIPT = """
import resource, signal, sys
import numpy as np
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)       # a write beyond the limit fails with EFBIG
from rotorlab.sim.result import Result
t = np.linspace(0.0, 1.0, 20000)
result = Result(t, {"x": np.sin(t)}, {"x": "m"}, {"model": "toy"}, groups={"state": ["x"]})
resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
for name in ("run.csv", "run.nc"):
    try:
        result.save(sys.argv[1] + "/" + name)
    except Exception as err:
        print(type(err).__name__, "|", str(err).replace(chr(10), " "))
"""


def test_a_file_size_limit_during_the_save_leaves_the_old_files(tmp_path):
    for name in ("run.csv", "run.nc"):
        (tmp_path / name).write_bytes(OLD)
    proc = subprocess.run([sys.executable, "-c", FSIZE_SCRIPT, str(tmp_path)],
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    lines = proc.stdout.strip().splitlines()
    assert proc.returncode == 0 and len(lines) == 2, proc.stderr[-2000:]
    for line, name in zip(lines, ("run.csv", "run.nc")):
        assert line.startswith("SaveError |") and name in line
        assert (tmp_path / name).read_bytes() == OLD
    assert only_file(tmp_path) == ["run.csv", "run.nc"]


# ------------------------------------------------------------------------ outputs checked before the run
def _must_not_load(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the model was loaded before the output path was checked")
    for module in ("simulate", "trim", "sweep", "compare", "joint_study", "linear", "equations"):
        monkeypatch.setattr(f"rotorlab.cli.{module}.load_model", refuse)
    monkeypatch.setattr("rotorlab.spec.rotor_io.load_rotor_file", refuse)


@pytest.fixture
def files(tmp_path):
    sticks = tmp_path / "sticks.csv"
    sticks.write_text("time,theta_0\n0,0.1\n1,0.1\n")
    rotor = tmp_path / "r.yaml"
    rotor.write_text("name: r\nrotor: {blades: 2, radius: 1.0, chord: 0.1}\nrotor_speed_rpm: 500\n")
    log = tmp_path / "log.csv"
    log.write_text("time,x\n0,1\n")
    op = tmp_path / "op.json"
    op.write_text("{}")
    (tmp_path / "a-file").write_text("x")
    return {p.name: p for p in (sticks, rotor, log, op)} | {"a-file": tmp_path / "a-file"}


def _alias(tmp_path, target: Path, name: str) -> Path:
    """Another name for the same file (a hard link), as a user's ./out.csv -> data/sticks.csv might be."""
    link = tmp_path / name
    os.link(target, link)
    return link


CASES = [
    # the examples: an output that is an input
    (lambda f, t: ["simulate", "flapping-rotor-demo", "--inputs", str(f["sticks.csv"]), "--out", str(f["sticks.csv"])],
     ["--out", "--inputs", "sticks.csv"]),
    (lambda f, t: ["rotor-performance", str(f["r.yaml"]), "--out", str(_alias(t, f["r.yaml"], "r.csv"))],
     ["--out", "rotor file", "r.yaml"]),
    (lambda f, t: ["rotor-performance", str(f["r.yaml"]), "--out", str(f["r.yaml"])], ["--out", "use a .csv file"]),
    (lambda f, t: ["compare", "flapping-rotor-demo", str(f["log.csv"]), "--out", str(f["log.csv"])],
     ["--out", "flight log", "log.csv"]),
    (lambda f, t: ["simulate", "free-rigid-body", "--input", f"u={f['sticks.csv']}", "--out", str(f["sticks.csv"])],
     ["--out", "--input", "sticks.csv"]),
    (lambda f, t: ["bode", "flapping-rotor-demo", "--input", "a", "--output", "b", "--at", str(f["op.json"]),
                   "--csv", str(_alias(t, f["op.json"], "op.csv"))], ["--csv", "--at", "op.json"]),
    # formats and folders
    (lambda f, t: ["simulate", "free-rigid-body", "--out", str(t / "run.txt")], ["--out", "use a .nc or .csv file"]),
    (lambda f, t: ["simulate", "free-rigid-body", "--plot", str(t / "p.jpeg")], ["--plot", ".png, .pdf or .svg"]),
    (lambda f, t: ["simulate", "free-rigid-body", "--out", str(t / "a-file" / "run.nc")], ["--out", "is a file"]),
    (lambda f, t: ["simulate", "free-rigid-body", "--out", str(t)], ["--out", "folder"]),
    (lambda f, t: ["trim", "free-rigid-body", "--out", str(t / "op.yaml")], ["--out", "use a .json file"]),
    (lambda f, t: ["sweep", "free-rigid-body", "--grid", "x=1,2", "--metric", "final:x", "--out", str(t / "s.csv")],
     ["--out", "use a .nc file"]),
    (lambda f, t: ["joint-study", "flapping-rotor-demo", "--plot", str(t / "a-file" / "f.png")], ["--plot", "is a file"]),
    (lambda f, t: ["compare", "flapping-rotor-demo", str(f["log.csv"]), "--out", str(t / "same.csv"),
                   "--plot", str(t / "same.csv")], ["--plot", "use a"]),
]


@pytest.mark.parametrize("k", range(len(CASES)))
def test_outputs_are_checked_before_the_run_and_may_not_be_inputs(tmp_path, files, monkeypatch, k):
    make, words = CASES[k]
    before = {p: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    _must_not_load(monkeypatch)
    args = make(files, tmp_path)
    r = runner.invoke(app(), args)
    assert r.exit_code == 2, (args, r.output)
    text = " ".join(r.stderr.split())          # the console wraps long lines at its width
    assert text.count("error:") == 1 and text.startswith("error:") and "Traceback" not in r.output
    for w in words:
        assert w in text, (w, text)
    for p, data in before.items():
        assert p.read_bytes() == data


def app():
    from rotorlab.cli.app import app as typer_app
    return typer_app


# ------------------------------------------------------------------------ a sweep's last save
SPEC = {
    "name": "hinged-rod-sweep",
    "parameters": [{"name": "c", "value": 0.15, "unit": "N m s/rad", "description": "Hinge damping"}],
    "bodies": [{"name": "rod", "mass": 1.0, "inertia": [1 / 12, 1 / 12, 1e-4]}],
    "joints": [{"name": "pivot", "type": "revolute", "parent": "world", "child": "rod", "axis": "y",
                "child_point": [0, 0, -0.25], "initial": 0.3, "spring": {"stiffness": 0.0, "damping": "c"}}],
}


def test_ctrl_c_during_the_final_save_of_a_sweep_keeps_every_finished_point(tmp_path, monkeypatch):
    from rotorlab.sweep import Simulate

    from rotorlab.spec import spec_from_dict
    model = rotorlab.build_model(spec_from_dict(SPEC))
    out = tmp_path / "sweep.nc"
    real = xr.Dataset.to_netcdf
    calls = []
    # Python's own Ctrl-C handler, whatever an earlier test in this worker left installed
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)

    def interrupted(self, path, *args, **kwargs):
        calls.append(path)
        with open(path, "wb") as fh:
            fh.write(b"half a netcdf file")
        os.kill(os.getpid(), signal.SIGINT)          # Ctrl-C half-way through the write
        return real(self, path, *args, **kwargs)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", interrupted)
    grid = {"c": [0.05, 0.1, 0.2]}
    with pytest.raises(KeyboardInterrupt):
        rotorlab.sweep(model, grid, Simulate(duration=0.2, dt=1e-3, compiled=False), "final:pivot.angle", "serial",
                       out=out, progress=False, checkpoint_interval=1e9)
    monkeypatch.undo()
    signal.signal(signal.SIGINT, previous)
    assert len(calls) == 1                            # the final save, the only one (no checkpoint before)
    with xr.open_dataset(out) as ds:
        assert (ds["status"].values == "ok").all() and ds.attrs["points_ok"] == 3
        values = ds["final:pivot.angle"].values
    # more damping, less swing lost... the damped pendulum's angle after 0.2 s: each point is its own run
    direct = [model.simulate(0.2, dt=1e-3, p={"c": c}, compiled=False)["pivot.angle"][-1] for c in grid["c"]]
    np.testing.assert_array_equal(values, direct)
    assert only_file(tmp_path) == ["sweep.nc"]


def test_a_file_that_must_be_new_is_never_replaced_and_no_temporary_is_left(tmp_path):
    """replace=False (fitted vehicle files, exported presets): the old file keeps its bytes."""
    from rotorlab.atomic_write import FileExistsSaveError, write_text
    target = tmp_path / "mine.yaml"
    target.write_text("precious\n")
    with pytest.raises(FileExistsSaveError, match="mine.yaml: the file exists"):
        write_text(target, "new\n", replace=False)
    assert target.read_text() == "precious\n"
    fresh = write_text(tmp_path / "sub" / "new.yaml", "new\n", replace=False)
    assert fresh.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["mine.yaml", "new.yaml", "sub"]
