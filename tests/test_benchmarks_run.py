"""The benchmark scripts run (smoke test of --quick; the figures themselves are not asserted)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_quick(script: str) -> str:
    """Run ``benchmarks/<script> --quick`` against the source tree; returns its stdout."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), "--quick"],
                          capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def test_engine_benchmark_quick_run_prints_its_table():
    out = run_quick("engine.py")
    assert "model build" in out and "real-time factor" in out


def test_aero_benchmark_quick_run_prints_its_table():
    out = run_quick("aero.py")
    assert "rotor_disc, inflow uniform" in out and "BEMT hover" in out


def test_intermeshing_benchmark_quick_run_prints_its_table():
    out = run_quick("intermeshing.py")
    assert "REAL-TIME FACTOR blade" in out and "REAL-TIME FACTOR disc" in out
