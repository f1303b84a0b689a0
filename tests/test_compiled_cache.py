"""The compiled-model cache: one compile per model and scheme whatever the duration, step or output
interval; a damaged library is rebuilt; an unusable cache folder falls back to the CasADi VM with
one warning; least-recently-used eviction keeps the cache under its bound.

Every test uses its own cache folder (``ROTORLAB_CACHE`` under tmp_path). The model is a rod on a
hinge (the sweep tests' shaken pendulum, 2 states), whose RK4 chunk compiles in about a second.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rotorlab
from rotorlab.errors import RotorlabWarning
from rotorlab.sim import compiled
from rotorlab.spec import spec_from_dict

pytestmark = pytest.mark.skipif(compiled.compiler_available() is None, reason="needs a C compiler")

SPEC = {
    "name": "hinged-rod",
    "parameters": [{"name": "c", "value": 0.15, "unit": "N m s/rad", "description": "Hinge damping"}],
    "bodies": [{"name": "rod", "mass": 1.0, "inertia": [1 / 12, 1 / 12, 1e-4]}],
    "joints": [{"name": "pivot", "type": "revolute", "parent": "world", "child": "rod", "axis": "y",
                "child_point": [0, 0, -0.25], "initial": 0.3, "spring": {"stiffness": 0.0, "damping": "c"}}],
}


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("ROTORLAB_CACHE", str(folder))
    monkeypatch.delenv("ROTORLAB_CACHE_MAX_MB", raising=False)
    return folder


@pytest.fixture
def gcc_calls(monkeypatch):
    """Every compiler run, counted (the real gcc still runs)."""
    calls = []
    real = compiled.subprocess.run

    def counting(cmd, *args, **kwargs):
        calls.append(cmd)
        return real(cmd, *args, **kwargs)
    monkeypatch.setattr(compiled.subprocess, "run", counting)
    return calls


def fresh_model():
    """The model without its in-memory functions (build_model keeps one model per description), so
    that every run goes through the on-disk cache as a new process would."""
    model = rotorlab.build_model(spec_from_dict(SPEC))
    model._graph._compiled.clear()
    return model


def damage(lib: Path, data: bytes) -> None:
    """Put ``data`` in place of ``lib`` as a new file (as a crash or another process would leave it):
    truncating the file in place would pull the pages from under this process' own mapping of it."""
    tmp = lib.with_name("damaged.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, lib)


def libraries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.so"))


def test_a_second_duration_step_or_output_interval_compiles_nothing(cache, gcc_calls, monkeypatch):
    cache.mkdir()
    stale = cache / "stale_0000.so"                   # a library unused for years, beyond the bound
    stale.write_bytes(b"\0" * 2_000_000)
    os.utime(stale, (1_600_000_000, 1_600_000_000))
    monkeypatch.setenv("ROTORLAB_CACHE_MAX_MB", "1")
    first = fresh_model().simulate(0.3, dt=1e-3)
    assert first.metadata["compiled"] and len(gcc_calls) == 1
    assert not stale.exists()                         # evicted by the build
    first_angle = first["pivot.angle"]                       # a state: no output function needed
    built = libraries(cache)
    assert len(built) == 1
    runs = [fresh_model().simulate(d, dt=h, output_dt=o) for d, h, o in
            ((0.7, 1e-3, None), (0.45, 7e-4, None), (2.3, 1e-3, 0.01), (0.004, 1e-3, None))]
    assert len(gcc_calls) == 1 and libraries(cache) == built
    assert all(r.metadata["compiled"] for r in runs)
    # chunking does not change the arithmetic: the first 0.3 s of the 0.7 s run are the same numbers
    np.testing.assert_array_equal(runs[0]["pivot.angle"][:first.time.size], first_angle)
    assert runs[2].time.size == 231 and runs[3].time.size == 5       # 2.3 s every 0.01 s; 4 steps
    # the compiled chunk agrees with the CasADi VM (same graph) to rounding
    vm = fresh_model().simulate(2.3, dt=1e-3, output_dt=0.01, compiled=False)
    np.testing.assert_allclose(runs[2].states, vm.states, rtol=0, atol=1e-13)


def test_the_command_line_says_when_it_compiles_and_is_silent_when_it_reuses(cache, tmp_path):
    from rotorlab.cli.app import app
    vehicle = tmp_path / "rod.yaml"
    import yaml
    vehicle.write_text(yaml.safe_dump(SPEC))
    runner = CliRunner()
    first = runner.invoke(app, ["simulate", str(vehicle), "--duration", "0.2", "--dt", "0.001"])
    assert first.exit_code == 0, first.output
    lines = [ln for ln in first.stderr.splitlines() if ln.startswith("compiling ")]
    assert lines and all("hinged-rod" in ln and "first run" in ln for ln in lines)
    built = libraries(cache)
    second = runner.invoke(app, ["simulate", str(vehicle), "--duration", "0.37", "--dt", "0.0005"])
    assert second.exit_code == 0, second.output
    assert "compiling" not in second.stderr and libraries(cache) == built


def test_a_damaged_library_is_detected_and_rebuilt(cache, gcc_calls):
    reference = fresh_model().simulate(0.5, dt=1e-3)
    (lib,) = cache.glob("*.so")
    good = lib.read_bytes()
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0xFF                      # same size, one byte changed: the checksum differs
    damage(lib, bytes(flipped))
    rerun = fresh_model().simulate(0.5, dt=1e-3)
    assert len(gcc_calls) == 2 and lib.read_bytes() == good and rerun.metadata["compiled"]
    np.testing.assert_array_equal(rerun.states, reference.states)
    # a truncated library from before the checksums: its ELF headers show the missing bytes (loading
    # it would be a SIGBUS, not an error)
    damage(lib, good[:len(good) // 2])
    lib.with_suffix(".sha256").unlink()
    rerun = fresh_model().simulate(0.5, dt=1e-3)
    assert len(gcc_calls) == 3 and lib.read_bytes() == good and rerun.metadata["compiled"]
    assert compiled._sha256(lib) == lib.with_suffix(".sha256").read_text().strip()
    np.testing.assert_array_equal(rerun.states, reference.states)


@pytest.mark.parametrize("kind", ["file", "unwritable"])
def test_an_unusable_cache_folder_falls_back_to_the_vm_with_one_warning(tmp_path, monkeypatch, kind):
    if kind == "file":
        bad = tmp_path / "not-a-folder"
        bad.write_text("x")
    else:
        if os.geteuid() == 0:
            pytest.skip("root can write into any folder")
        bad = tmp_path / "locked"
        bad.mkdir(mode=0o500)
    monkeypatch.setenv("ROTORLAB_CACHE", str(bad))
    monkeypatch.setattr(compiled, "_warned", set())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        results = [fresh_model().simulate(0.2, dt=1e-3) for _ in range(2)]
    messages = [str(w.message) for w in caught if issubclass(w.category, RotorlabWarning)]
    assert len(messages) == 1 and str(bad) in messages[0] and "virtual machine" in messages[0]
    assert not any(r.metadata["compiled"] for r in results)
    # the VM run is the same RK4: damped pendulum energy decays, the angle stays finite
    assert np.all(np.isfinite(results[0].states)) and abs(results[0]["pivot.angle"][-1]) < 0.3


def test_least_recently_used_libraries_are_evicted_down_to_the_bound(tmp_path):
    folder = tmp_path / "c"
    folder.mkdir()
    now = 1_700_000_000
    for k, (name, size) in enumerate([("old_a", 400), ("old_b", 300), ("mid", 200), ("new", 100)]):
        lib = folder / f"{name}.so"
        lib.write_bytes(b"\0" * size)
        lib.with_suffix(".sha256").write_text("0")
        os.utime(lib, (now + k, now + k))         # modification time = last use
    (folder / "x.123.tmp.so").write_bytes(b"\0" * 5000)   # another process' build in progress: not counted
    removed = compiled.evict_cache(folder, 550, keep=folder / "old_a.so")
    # 1000 B: the least recently used that may go (old_a is kept) leave until <= 550 B: old_b, then mid
    assert [p.name for p in removed] == ["old_b.so", "mid.so"]
    assert sorted(p.name for p in folder.glob("*.so")) == ["new.so", "old_a.so", "x.123.tmp.so"]
    assert not (folder / "old_b.sha256").exists() and (folder / "old_a.sha256").exists()


def test_the_cache_bound_is_read_from_the_environment(monkeypatch):
    monkeypatch.setenv("ROTORLAB_CACHE_MAX_MB", "12.5")
    assert compiled.cache_limit_bytes() == 12_500_000
    monkeypatch.delenv("ROTORLAB_CACHE_MAX_MB")
    assert compiled.cache_limit_bytes() == compiled.DEFAULT_CACHE_MAX_MB * 1e6


def test_the_compile_time_policy_and_the_compile_log(cache, gcc_calls, monkeypatch, tmp_path):
    """``$ROTORLAB_OPTIMIZE=compile-time`` (the test suite's setting) compiles at -O1/-O0, keyed apart
    from the speed build; ``$ROTORLAB_COMPILE_LOG`` gets one line per compile; a bad value warns."""
    log = tmp_path / "compiles.tsv"
    monkeypatch.setenv("ROTORLAB_COMPILE_LOG", str(log))
    monkeypatch.setenv("ROTORLAB_OPTIMIZE", "speed")
    assert compiled.optimisation_flags(300_000)[0] == "-O3" and compiled.optimisation_flags(3_000_000) == ("-O0",)
    monkeypatch.setenv("ROTORLAB_OPTIMIZE", "compile-time")
    assert compiled.optimisation_flags(50_000) == ("-O1",) and compiled.optimisation_flags(300_000) == ("-O0",)
    fast = fresh_model().simulate(0.3, dt=1e-3)
    monkeypatch.setenv("ROTORLAB_OPTIMIZE", "speed")
    quick = fresh_model().simulate(0.3, dt=1e-3)
    assert len(gcc_calls) == 2 and len(libraries(cache)) == 2          # two builds, two cache entries
    np.testing.assert_allclose(fast.states, quick.states, rtol=0, atol=1e-12)
    lines = [ln.split("\t") for ln in log.read_text().splitlines()]
    assert [ln[2].split()[0] for ln in lines] == ["-O1", "-O3"] and all(float(ln[3]) > 0 for ln in lines)
    monkeypatch.setenv("ROTORLAB_OPTIMIZE", "fastest")
    compiled._warned.clear()
    with pytest.warns(RotorlabWarning, match="ROTORLAB_OPTIMIZE='fastest'"):
        assert compiled.optimisation_flags(300_000)[0] == "-O3"


def test_the_c_source_is_generated_once_per_process_for_the_same_function(cache, gcc_calls, monkeypatch):
    """compile_function and source_size generate the C of a Function's content once: a second, equal
    Function (built anew) loads the library without generating C again; a damaged library is still
    detected and rebuilt from newly generated C."""
    import casadi as ca
    generated = []
    real = compiled._generate
    monkeypatch.setattr(compiled, "_generate", lambda fn, name: generated.append(name) or real(fn, name))

    def build():
        x = ca.SX.sym("x", 3)
        return ca.Function("memo_probe", [x], [ca.sin(x) * ca.dot(x, x) + 0.25])
    size = compiled.source_size(build())
    first = compiled.compile_function(build())
    assert size > 0 and len(generated) == 2 and len(gcc_calls) == 1          # the size, then the library
    again = compiled.compile_function(build())
    assert compiled.source_size(build()) == size and len(generated) == 2 and len(gcc_calls) == 1
    x = np.array([0.3, -1.2, 2.0])
    expected = np.sin(x) * (x @ x) + 0.25
    for fn in (first, again):
        np.testing.assert_allclose(np.asarray(fn(x)).ravel(), expected, rtol=1e-14)
    (lib,) = cache.glob("memo_probe_*.so")
    damage(lib, lib.read_bytes()[: lib.stat().st_size // 2])
    rebuilt = compiled.compile_function(build())
    assert len(generated) == 3 and len(gcc_calls) == 2
    np.testing.assert_allclose(np.asarray(rebuilt(x)).ravel(), expected, rtol=1e-14)
