"""Identify rotor parameters of seed 000's intermeshing quadrotor from a synthetic doublet record.

Seed 000 leaves its rotor parameters "to be identified using the flight data" and publishes none.
This example makes the flight data synthetically: the "flown" vehicle has perturbed parameters,
a doublet on each pilot channel, the paper's rate feedback on (eqs. 28-30, K = 0.02 rad s/rad; the
hover without it diverges within seconds), and the default sensor noise (body rates 0.003 rad/s,
attitude 0.002 rad, velocity 0.05 m/s). Then ``rotorlab.ident.identify`` recovers the parameters
from the preset's values with multiple shooting (2 s segments).

    .venv/bin/python examples/identify_intermeshing.py disc      # K_beta, servo_scale, Iyy of the disc preset, 60 s
    .venv/bin/python examples/identify_intermeshing.py blade     # k_r, c_r, lift_slope of the blade-resolved preset, 4 s

Measured results: docs/identification.md.
"""

from __future__ import annotations

import sys
import time
import warnings

import rotorlab
from rotorlab.ident import identify, synthetic_log

FEEDBACK = {"K_pr": 0.02, "K_pp": 0.02, "K_py": 0.02}
CASES = {
    # preset, true parameters, record [s], sample interval, RK step of the record, RK step of the fit
    "disc": ("intermeshing-quadrotor-disc", {"K_beta": 12.0, "servo_scale": 1.1, "Iyy": 0.65}, 60.0, 0.01, 0.002,
             0.01),
    "blade": ("intermeshing-quadrotor", {"k_r": 26.0, "c_r": 0.08, "lift_slope": 5.4}, 4.0, 0.01, 0.0005, 0.0005),
}


def doublets(period: float = 10.0):
    """Doublets: aileron at 1 s, elevator 4 s, rudder 6 s, pitch 8 s (rad), repeated every ``period``."""
    spec = {"aileron": (1.0, 0.3, 0.01), "elevator": (4.0, 0.3, 0.01), "rudder": (6.0, 0.5, 0.02),
            "pitch": (8.0, 0.5, 0.01)}
    if period < 10.0:                                  # short record: the four doublets one after the other
        spec = {"aileron": (0.3, 0.2, 0.01), "elevator": (1.2, 0.2, 0.01), "rudder": (2.1, 0.3, 0.02),
                "pitch": (3.0, 0.3, 0.01)}

    def make(t0, width, amplitude):
        def u(t):
            s = (t % period) - t0
            return amplitude if 0 <= s < width else (-amplitude if width <= s < 2 * width else 0.0)
        return u
    return {name: make(*v) for name, v in spec.items()}


def record(case: str = "disc", duration: float | None = None, seed: int = 1):
    """(model, true parameters, the synthetic doublet record) of a case; ``duration`` shortens it.
    Shared with ``benchmarks/identify.py``."""
    preset, true, full, sample_dt, dt_record, _dt_fit = CASES[case]
    duration = full if duration is None else duration
    model = rotorlab.load(preset)
    log = synthetic_log(model, doublets(10.0 if full >= 10 else full), duration,
                        parameters={**true, **FEEDBACK}, seed=seed, sample_dt=sample_dt, dt=dt_record)
    return model, true, log


def fit(model, true: dict, log, case: str = "disc", *, compiled=None, progress=None):
    """Identify the case's parameters from ``log``, starting from the preset's values."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return identify(model, log, list(true), fixed=FEEDBACK, segment=2.0, dt=CASES[case][5], compiled=compiled,
                        progress=progress)


def run(case: str = "disc"):
    model, true, log = record(case)
    t0 = time.perf_counter()
    result = fit(model, true, log, case,
                 progress=lambda s: print(f"  iteration {s['iteration']}: cost {s['cost']:.6g}", flush=True))
    wall = time.perf_counter() - t0
    return model, true, result, wall


if __name__ == "__main__":
    case = sys.argv[1] if len(sys.argv) > 1 else "disc"
    model, true, result, wall = run(case)
    print(f"{model.name}: {result.message}, {wall:.1f} s")
    table = result.to_dataframe()[["estimate", "std_error", "guess"]]
    table["true"] = [true[n] for n in table.index]
    table["error/σ"] = (table["estimate"] - table["true"]) / table["std_error"]
    print(table.to_string(float_format=lambda v: f"{v:.5g}"))
    print(result.correlation.round(3).to_string())
