"""Flight scenarios of seed 000's intermeshing quadrotor (docs/intermeshing-flight.md): the gust and
wind plumbing, stick doublets, the rate-loop design K = (A_ωω − λ_d)/B_ωδ, the gust flown with and
without rate feedback, the Fig. 11-style plot, ``rotorlab simulate --wind`` and the example script.

Conventions as docs/conventions.md: wind in W (NED), body rates (p, q, r) = base.wx, .wy, .wz in
body axes; the gust of ``examples/data/gust-1-cosine.yaml`` blows towards north-east (+x, +y of W).
Simulations here run the blade-resolved preset on the CasADi VM (no compiler wait) at 1 ms RK4
steps and the disc preset on the VM at 10 ms (its rate poles at −20 1/s: h|λ| = 0.2).
"""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rotorlab
from rotorlab.aero.wind import wind_from_spec
from rotorlab.analysis import TrimTarget, floquet, linearize, trim
from rotorlab.cli.app import app
from rotorlab.control import rate_feedback_gains as _rate_feedback_gains
from rotorlab.errors import SpecError
from rotorlab.plots.flight_record import plot_flight_record
from rotorlab.sim import Result
from rotorlab.sim.inputs import inputs_from_csv
from rotorlab.sim.scenarios import (
    doublets,
    load_wind,
    one_minus_cosine_gust,
    peak_deviations,
    with_wind,
    write_stick_record,
)
from rotorlab.studies.intermeshing import INTERMESHING_RATE_LOOPS


def rate_feedback_gains(model, point, poles, **kw):
    """The moved design (rotorlab.control) with seed 000's loops, as the old default."""
    return _rate_feedback_gains(model, point, poles, loops=kw.pop("loops", INTERMESHING_RATE_LOOPS), **kw)


ROOT = Path(__file__).resolve().parents[1]
GUST_FILE = ROOT / "examples" / "data" / "gust-1-cosine.yaml"
STICKS = ROOT / "examples" / "data" / "intermeshing-sticks.csv"
NAME, DISC = "intermeshing-quadrotor", "intermeshing-quadrotor-disc"
CHANNELS = ["aileron", "elevator", "rudder", "pitch"]
POLE = -20.0
runner = CliRunner()


def hover(model):
    return trim(model, TrimTarget(), free_inputs=CHANNELS, x_guess={"base.z": -10.0})


@pytest.fixture(scope="module")
def blade():
    return rotorlab.load(NAME)


@pytest.fixture(scope="module")
def blade_hover(blade):
    return hover(blade)


@pytest.fixture(scope="module")
def disc():
    return rotorlab.load(DISC)


@pytest.fixture(scope="module")
def disc_hover(disc):
    return hover(disc)


@pytest.fixture(scope="module")
def design(disc, disc_hover):
    return rate_feedback_gains(disc, disc_hover.operating_point, POLE, loops=INTERMESHING_RATE_LOOPS)


def load_example():
    spec = importlib.util.spec_from_file_location("intermeshing_example", ROOT / "examples" / "intermeshing_quadrotor.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ------------------------------------------------------------------------------------------- wind
def test_one_minus_cosine_gust_is_exact_in_the_built_model(blade):
    """v_W(t) = v_0 + ½ v_g (1 − cos 2π(t − t₀)/L) on [t₀, t₀ + L], v_0 elsewhere, as the model evaluates it."""
    vg, v0, t0, L = np.array([3.0, -2.0, 1.0]), np.array([0.5, 0.0, 0.0]), 1.0, 2.0
    gusty = with_wind(blade, one_minus_cosine_gust(vg, start=t0, length=L, initial=v0))
    wind = wind_from_spec(gusty.spec.environment.wind)
    t = np.linspace(0.0, 4.0, 4001)
    inside = ((t >= t0) & (t <= t0 + L))[:, None]
    expected = v0 + np.where(inside, 0.5 * vg * (1 - np.cos(2 * np.pi * (t[:, None] - t0) / L)), 0.0)
    v = wind.wind_velocity(t, np.array([10.0, -3.0, -10.0]))        # uniform in space: any point
    np.testing.assert_allclose(v, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(v[np.argmin(abs(t - t0 - L / 2))], v0 + vg, atol=1e-12)   # the peak at t₀ + L/2
    # the shipped gust file is the same description as the function's
    assert load_wind(GUST_FILE) == one_minus_cosine_gust((3.0, 3.0, 0.0), start=1.0, length=2.0)


def test_the_wind_enters_the_rotor_loads_as_minus_the_airspeed(blade, blade_hover):
    """Galilean check of the graph: at zero body rate, hovering in a wind v_W gives the same
    accelerations as moving at −v_W through still air (only the air-relative velocity matters)."""
    gust = one_minus_cosine_gust((3.0, 3.0, 0.0), start=1.0, length=2.0)
    gusty = with_wind(blade, gust)
    t = 2.0                                                         # the gust's peak: v_W = (3, 3, 0)
    x, u, p = blade_hover.x, blade_hover.u, blade.default_parameters()
    moving = x.copy()
    for k, c in enumerate(("vx", "vy", "vz")):                      # attitude level: body axes = W axes
        moving[blade.state_names.index(f"base.{c}")] = -(3.0, 3.0, 0.0)[k]
    nq = blade.nq
    a_wind = np.asarray(gusty.functions["xdot"](t, x, u, p)).ravel()[nq:]
    a_moving = np.asarray(blade.functions["xdot"](t, moving, u, p)).ravel()[nq:]
    a_still = np.asarray(blade.functions["xdot"](t, x, u, p)).ravel()[nq:]
    np.testing.assert_allclose(a_wind, a_moving, rtol=1e-9, atol=1e-9)
    assert np.abs(a_wind - a_still).max() > 1.0                    # and the gust does something (teeter accel.)


def test_with_wind_leaves_the_original_model_unchanged(blade, blade_hover):
    x, u, p = blade_hover.x, blade_hover.u, blade.default_parameters()
    before = np.asarray(blade.functions["xdot"](2.0, x, u, p)).ravel()
    spec_before, hash_before = blade.spec.model_dump(), blade.spec_hash
    gusty = with_wind(blade, GUST_FILE)
    assert gusty is not blade and gusty.spec_hash != hash_before
    assert blade.spec.model_dump() == spec_before and blade.spec_hash == hash_before
    assert blade.spec.environment.wind.type == "none" and gusty.spec.environment.wind.type == "steps"
    assert gusty.spec.environment.atmosphere == blade.spec.environment.atmosphere
    np.testing.assert_array_equal(np.asarray(blade.functions["xdot"](2.0, x, u, p)).ravel(), before)
    again = with_wind(blade, GUST_FILE)                             # built once: the graph is cached by spec hash
    assert again.spec_hash == gusty.spec_hash and again.functions["xdot"] is gusty.functions["xdot"]


@pytest.mark.parametrize("text,fragments", [
    ("wind: {type: steps, ramp_time: 1.0}\n", ["steps: required field is missing"]),
    ("wind: {type: gusty}\n", ["'gusty'", "does not match"]),
    ("wind: {type: steps, steps: [{time: 2.0, velocity: [1, 0, 0]}, {time: 1.0, velocity: [0, 0, 0]}]}\n",
     ["steps[1].time must be greater"]),
    ("wind: {type: steps, ramp_time: -1, steps: [{time: 1.0, velocity: [1, 0, 0]}]}\n", ["ramp_time: Input should be greater than or equal to 0 (got -1)"]),
    ("wind: [1, 2, 3]\n", ["expected a wind description"]),
    ("wind: {type: steps\n", ["cannot parse"]),
])
def test_load_wind_errors_name_the_file_and_the_field(tmp_path, text, fragments):
    path = tmp_path / "bad-wind.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_wind(path)
    message = str(info.value)
    assert str(path) in message and "\n" not in message
    for fragment in fragments:
        assert fragment in message, message


def test_load_wind_reports_a_missing_file(tmp_path):
    with pytest.raises(SpecError, match="nope.yaml: no such file"):
        load_wind(tmp_path / "nope.yaml")


# --------------------------------------------------------------------------------- stick inputs
def test_doublets_have_zero_mean_and_the_stated_timing():
    amp = {"aileron": 0.01, "elevator": -0.02, "rudder": 0.03}
    rec = doublets(amp, duration=8.0, first=1.0, spacing=2.0, width=0.5, dt=0.05)
    t = rec["time"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(8.0) and np.allclose(np.diff(t), 0.05)
    for k, (name, a) in enumerate(amp.items()):
        v, t0 = rec[name], 1.0 + 2.0 * k
        assert v.sum() == pytest.approx(0.0, abs=1e-15)                     # zero mean on the grid
        assert np.trapezoid(v, t) == pytest.approx(0.0, abs=1e-15)           # and as interpolated
        np.testing.assert_array_equal(v[(t >= t0 - 1e-9) & (t < t0 + 0.5 - 1e-9)], a)
        np.testing.assert_array_equal(v[(t >= t0 + 0.5 - 1e-9) & (t < t0 + 1.0 - 1e-9)], -a)
        assert np.all(v[(t < t0 - 1e-9) | (t >= t0 + 1.0 - 1e-9)] == 0.0)


def test_stick_record_round_trips_and_the_shipped_csv_is_the_examples(tmp_path):
    example = load_example()
    rec = example.stick_record()
    path = write_stick_record(tmp_path / "sticks.csv", rec, comment="two\nlines")
    assert path.read_text().startswith("# two\n# lines\ntime,")
    for source in (path, STICKS):
        tab = inputs_from_csv(source, ["aileron", "elevator", "rudder", "pitch", "rotor_speed"])
        for name in CHANNELS:
            np.testing.assert_allclose(tab[name](rec["time"]), rec[name], atol=1e-12)


# ------------------------------------------------------------------------------ rate-loop design
def test_rate_feedback_gains_follow_K_equals_A_minus_lambda_over_B(disc, disc_hover, design):
    op = disc_hover.operating_point
    lin = linearize(disc, op.x0, op.u0, p={k: 0.0 for k in INTERMESHING_RATE_LOOPS}, t=op.t)
    for k, (state, channel) in INTERMESHING_RATE_LOOPS.items():
        a = lin.A[lin.state_index(state), lin.state_index(state)]
        b = lin.B[lin.state_index(state), list(lin.input_names).index(channel)]
        assert design.damping[k] == a and design.control[k] == b
        assert design.gains[k] == pytest.approx((a - POLE) / b, rel=1e-14)
        assert design.gains[k] > 0                       # δ' = δ − K ω opposes the rate: more damping
    # the measured open-loop rate derivatives are pinned in test_regression_guard_rate_derivatives


@pytest.fixture(scope="module")
def open_loop_eigenvalues(disc, disc_hover, design):
    op = disc_hover.operating_point
    return linearize(disc, op.x0, op.u0, p={k: 0.0 for k in design.gains}, t=op.t).eigenvalues()


def test_closed_loop_rate_modes_sit_at_the_designed_pole(disc, disc_hover, design, open_loop_eigenvalues):
    """Single-axis: A_cl[ω, ω] = λ_d exactly (the layout decouples the channels); the full closed
    loop's eigenvalues include three within 0.1 1/s (0.5 %) of λ_d; the open loop has none near it."""
    op = disc_hover.operating_point
    closed = linearize(disc, op.x0, op.u0, p=design.gains, t=op.t)
    for state, _channel in INTERMESHING_RATE_LOOPS.values():
        i = closed.state_index(state)
        assert closed.A[i, i] == pytest.approx(POLE, abs=1e-9)
    ev_closed = closed.eigenvalues()
    ev_open = open_loop_eigenvalues
    near = ev_closed[np.abs(ev_closed - POLE) < 0.1]
    assert len(near) == 3 and np.all(np.abs(near.imag) < 1e-9)
    assert not np.any(np.abs(ev_open - POLE) < 2.0)
    # the open-loop hover oscillation is unstable (measured Re λ = +0.038 1/s, pinned in
    # test_regression_guard_open_loop_hover_oscillation; the reason the paper needs the feedback);
    # the rate feedback makes every non-neutral mode stable
    assert ev_open.real.max() > 0
    assert ev_closed[np.abs(ev_closed) > 1e-9].real.max() < -0.01


def test_the_disc_designed_gains_stabilise_the_blade_resolved_hover(blade, blade_hover, design):
    """Floquet exponents over one revolution (the blade model is periodic in azimuth): open loop a
    pair with Re > 0 (the same hover oscillation as the disc model's), closed loop none."""
    op = blade_hover.operating_point
    period = 2 * math.pi / op.u0[blade.input_names.index("rotor_speed")]
    lam = {label: floquet(blade, op.x0, op.u0, period, p=p, n_steps=200).exponents
           for label, p in (("off", {k: 0.0 for k in design.gains}), ("on", design.gains))}
    live = {k: v[np.abs(v) > 1e-6] for k, v in lam.items()}
    assert live["off"].real.max() == pytest.approx(0.039, abs=0.003)  # the disc model's 0.038: cross-model check
    assert live["on"].real.max() < -0.005
    assert np.min(np.abs(live["on"] - POLE)) < 0.5                          # a yaw mode at ≈ −20.2


def test_rate_feedback_gains_rejects_bad_requests(disc, disc_hover):
    with pytest.raises(SpecError, match="negative"):
        rate_feedback_gains(disc, disc_hover.operating_point, 5.0)
    # the general helper (rotorlab.control) accepts loop names that are not parameters of the model;
    # a channel that is not an input is the error now
    with pytest.raises(SpecError, match="'flap' is not an input"):
        rate_feedback_gains(disc, disc_hover.operating_point, POLE, loops={"K_x": ("base.wx", "flap")})
    with pytest.raises(SpecError, match="no pole given"):
        rate_feedback_gains(disc, disc_hover.operating_point, {"K_pr": -20.0}, loops=INTERMESHING_RATE_LOOPS)


# ------------------------------------------------------------------------------------- flights
@pytest.fixture(scope="module")
def gust_runs(blade, blade_hover, design):
    gusty = with_wind(blade, one_minus_cosine_gust((3.0, 3.0, 0.0), start=1.0, length=2.0))
    return {label: gusty.simulate(3.5, dt=1e-3, x0=blade_hover.x, inputs=blade_hover.u, p=p, output_dt=0.01,
                                  compiled=False)
            for label, p in (("on", design.gains), ("off", {k: 0.0 for k in design.gains}))}


def test_rate_feedback_cuts_the_gust_pitch_rate_by_the_damping_ratio(gust_runs, design):
    """A slow gust (2 s) on a first-order rate mode: q ≈ M_gust/|M_q|, so raising |M_q| from 5.0 to
    20 1/s cuts the peak pitch rate by up to 20/5 = 4 (less: the open loop's 0.2 s lag and the
    attitude coupling). Roll is already damped (L_p = −17.6 1/s): its feedback changes little."""
    on, off = (peak_deviations(gust_runs[k]) for k in ("on", "off"))
    assert all(r.success for r in gust_runs.values())
    ratio_q = off["q"] / on["q"]
    assert 2.5 < ratio_q < POLE / design.damping["K_pp"]           # measured 3.4
    assert off["pitch"] / on["pitch"] > 3.0                          # measured 3.6 (by 3.5 s)
    assert 1.0 < off["p"] / on["p"] < 1.5                            # measured 1.2
    assert on["q"] < 0.045 and off["q"] > 0.11                       # rad/s: 2.0 vs 6.9 deg/s


def test_the_gust_pitches_the_nose_down_and_rolls_right_first(gust_runs):
    """Air moving north-east past a hovering vehicle = the vehicle moving south-west (backwards and
    left): the discs flap forward and right (speed stability), nose down (q < 0) and roll right (p > 0)."""
    res = gust_runs["off"]
    early = (res.time > 1.0) & (res.time < 2.2)
    q, p = np.asarray(res["base.wy"])[early], np.asarray(res["base.wx"])[early]
    assert q.min() < -0.1 and q.max() < 1e-3
    assert p.max() > 0.02 and p.mean() > 0


def test_stick_doublet_gives_the_rate_command_response(disc, disc_hover, design):
    """With the loop closed, an aileron step δ gives a roll rate ≈ B δ/|λ_d| (first-order rate command),
    and the attitude change is ∫ p dt: a doublet leaves roll close to where it started."""
    sticks = inputs_from_csv(STICKS, disc.input_names)
    res = disc.simulate(2.6, dt=0.01, x0=disc_hover.x, inputs=sticks, p=design.gains, output_dt=0.01,
                        compiled=False)
    t, p, roll = res.time, np.asarray(res["base.wx"]), np.asarray(res["base.roll"])
    steady = design.control["K_pr"] * 0.01 / -POLE                   # 0.200 rad/s
    assert p[np.argmin(abs(t - 1.45))] == pytest.approx(steady, rel=0.1)
    assert p[np.argmin(abs(t - 1.95))] == pytest.approx(-steady, rel=0.15)
    assert abs(roll[np.argmin(abs(t - 2.1))]) < 0.15 * np.max(np.abs(roll))


def test_peak_deviations_are_from_the_start_of_the_window_with_yaw_unwrapped():
    class Record:                                     # the two things peak_deviations reads
        time = np.linspace(0.0, 2.0, 201)
        channels = {"base.wx": 0.1 + 0.3 * np.sin(np.pi * time), "base.wy": np.zeros(201), "base.wz": -time,
                    "base.roll": np.zeros(201), "base.pitch": 0.2 * time,
                    "base.yaw": np.angle(np.exp(1j * (3.0 + 0.5 * time)))}     # wraps through ±π

        def __getitem__(self, name):
            return self.channels[name]

    peaks = peak_deviations(Record())
    assert peaks["p"] == pytest.approx(0.3) and peaks["r"] == pytest.approx(2.0)
    assert peaks["yaw"] == pytest.approx(1.0)                 # not 2π − 1: unwrapped
    window = peak_deviations(Record(), start=1.0, end=1.5)
    assert window["pitch"] == pytest.approx(0.1)              # 0.2 rad/s over 0.5 s, from its own start
    assert window["p"] == pytest.approx(0.3)                  # 0.1 at 1 s down to −0.2 at 1.5 s
    with pytest.raises(SpecError, match="no samples"):
        peak_deviations(Record(), start=5.0)


# ---------------------------------------------------------------------------------------- plots
def test_plot_flight_record_draws_rates_and_attitude_in_degrees(tmp_path, gust_runs):
    out = tmp_path / "gust.png"
    fig = plot_flight_record({"on": gust_runs["on"], "off": gust_runs["off"]}, out=out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000
    rates, attitude = fig.axes[:2]
    assert len(rates.lines) == len(attitude.lines) == 6
    np.testing.assert_allclose(rates.lines[1].get_ydata(), np.degrees(gust_runs["on"]["base.wy"]))
    np.testing.assert_allclose(attitude.lines[3].get_ydata(), np.degrees(gust_runs["off"]["base.roll"]))


def test_plot_flight_record_needs_a_free_joint(tmp_path):
    res = rotorlab.load("spherical-double-pendulum").simulate(0.05, dt=0.01, compiled=False)
    with pytest.raises(KeyError, match="no free joint"):
        plot_flight_record(res, out=tmp_path / "x.png")


# ------------------------------------------------------------------------------------------ CLI
def test_cli_simulate_with_a_wind_file(tmp_path):
    """The gust of the YAML file pushes the hovering vehicle north-east and pitches it nose down."""
    args = ["simulate", NAME, "--duration", "2.0", "--dt", "1e-3", "--no-compile", "--output-dt", "0.01"]
    calm, gusty = tmp_path / "calm.nc", tmp_path / "gust.nc"
    for extra, out in (([], calm), (["--wind", str(GUST_FILE)], gusty)):
        r = runner.invoke(app, [*args, *extra, "--out", str(out)])
        assert r.exit_code == 0, r.output
    a, b = Result.load(calm), Result.load(gusty)
    assert b.metadata["compiled"] in (False, 0, "False")
    for c in ("base.x", "base.y"):
        assert b[c][-1] - a[c][-1] > 0.02                              # m: drift with the air (3.6 cm)
    assert np.min(b["base.wy"]) < -0.05 and abs(np.min(a["base.wy"])) < 1e-6


def test_cli_bad_wind_file_is_a_one_line_error(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("gust.yaml").write_text("wind: {type: steps, ramp_time: 1.0}\n")
    r = runner.invoke(app, ["simulate", NAME, "--wind", "gust.yaml", "--duration", "0.01"])
    assert r.exit_code == 2 and "Traceback" not in r.output
    # one message (the console may wrap it at the terminal width)
    assert r.output.count("error:") == 1
    assert " ".join(r.output.split()) == \
        "error: wind file gust.yaml: invalid wind description: steps: required field is missing"
    r = runner.invoke(app, ["simulate", NAME, "--wind", "missing.yaml", "--duration", "0.01"])
    assert r.exit_code == 2 and " ".join(r.output.split()) == "error: wind file missing.yaml: no such file"


# -------------------------------------------------------------------------------------- example
def test_example_script_runs_in_its_short_form(tmp_path, design):
    example = load_example()
    assert example.main(["--out", str(tmp_path), "--modes", "blade", "--duration", "2.5", "--no-compile"]) == 0
    summary = json.loads((tmp_path / "intermeshing-summary.json").read_text())
    assert summary["design"]["gains"] == pytest.approx(design.gains, rel=1e-9)
    # hover collective of an untwisted blade with root cut-out r₀ (BET with uniform inflow and momentum
    # theory, e.g. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., sec. 3.3):
    # θ = 3 (2 C_T/(σa) + λ (1 − r₀²)/2)/(1 − r₀³), λ = √(C_T/2), T = W/(4 cos 12°): 0.12351 rad,
    # the blade model's 0.123413 to −0.08 % (asserted 0.5 %)
    R, r0, sigma, a = 0.41, 0.15, 2 * 0.05 / (math.pi * 0.41), 5.7
    c_t = 6.4 * 9.80665 / (4 * math.cos(math.radians(12.0))) / (1.225 * math.pi * R**2 * (188.49556 * R) ** 2)
    theta_hand = 3 * (2 * c_t / (sigma * a) + math.sqrt(c_t / 2) * (1 - r0**2) / 2) / (1 - r0**3)
    assert summary["trim_blade"]["collective_rad"] == pytest.approx([theta_hand] * 4, rel=5e-3)
    # regression guard: pinned from the model's own output
    assert summary["trim_blade"]["collective_rad"] == pytest.approx([0.123413] * 4, abs=1e-6)
    assert summary["gust_blade_ratio_off_on"]["q"] > 2.0
    # the disc's hover coning is the Lock-number closed form γ(θ/8 − λ/6)/ν² (0.23 % measured):
    # λ = √(C_T/2) from T = W/(4 cos 12°), ν² = 1 + K_β/(I_β Ω²); no cyclic flapping in hover
    theta, omega, R, rho = summary["trim_disc"]["collective_rad"][0], 188.49556, 0.41, 1.225
    thrust = 6.4 * 9.80665 / (4 * math.cos(math.radians(12.0)))
    lam = math.sqrt(thrust / (rho * math.pi * R**2 * (omega * R) ** 2) / 2)
    gamma, nu2 = rho * 5.7 * 0.05 * R**4 / 0.005043, 1 + 10.0 / (0.005043 * omega**2)
    for b0, b1c, b1s in summary["trim_disc"]["disc_flapping_rad"]:
        assert b0 == pytest.approx(gamma * (theta / 8 - lam / 6) / nu2, rel=0.01)
        assert abs(b1c) < 1e-12 and abs(b1s) < 1e-12
    for name in ("intermeshing-sticks-blade.png", "intermeshing-gust-blade.png", "intermeshing-gust-blade-fb-off.nc"):
        assert (tmp_path / name).stat().st_size > 0


# --------------------------------------------------------------------- regression guards
# Numbers measured from the model's own output and pinned (docs/testing.md): a change means "look",
# not necessarily "bug".
@pytest.mark.regression_guard
def test_regression_guard_rate_derivatives(design):
    """Open-loop rate derivatives L_p, M_q, N_r of the disc hover [1/s] (closed-form rotors; with the
    12 × 8 quadrature −17.748, −4.997, −0.529: tests/test_intermeshing_quadrotor.py)."""
    assert design.damping["K_pr"] == pytest.approx(-17.625, abs=0.001)
    assert design.damping["K_pp"] == pytest.approx(-4.9775, abs=0.001)
    assert design.damping["K_py"] == pytest.approx(-0.5291, abs=0.001)


@pytest.mark.regression_guard
def test_regression_guard_open_loop_hover_oscillation(open_loop_eigenvalues):
    """The disc model's unstable open-loop hover oscillation, Re λ = +0.038 1/s (the blade model's
    Floquet exponent 0.039 is checked against it in test_the_disc_designed_gains_stabilise_...)."""
    assert open_loop_eigenvalues.real.max() == pytest.approx(0.038, abs=0.002)
