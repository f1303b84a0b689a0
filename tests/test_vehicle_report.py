"""The figures people expect (Bode with margins, the s-plane map, trim against airspeed) and the vehicle
report page (``rotorlab report``): margins against a hand derivation, damping lines at ζ = cos θ, units
on every axis, a self-contained page that lists every parameter and whose trim satisfies ẋ ≈ 0 when
re-evaluated, and the report's bad input (one line, exit 2, no file left)."""

from __future__ import annotations

import json
import math
import re
from html import unescape
from html.parser import HTMLParser

import numpy as np
import pytest

from rotorlab.analysis.frequency import BodeData, stability_margins
from rotorlab.cli.app import run
from rotorlab.plots.bode import plot_bode
from rotorlab.plots.eigenvalue_map import plot_eigenvalue_map
from rotorlab.studies.vehicle_report import build_report

UNIT = re.compile(r"\[[^\]]+\]\s*$")         # "quantity [unit]" (or "name\n[unit]")


def axis_labels(fig) -> list[str]:
    return [t for ax in fig.get_axes() for t in (ax.get_xlabel(), ax.get_ylabel()) if t]


# ------------------------------------------------------------------------------------ margins
def test_bode_margins_of_k_over_s_s1_s2_match_the_hand_derivation():
    r"""L(s) = K/(s(s+1)(s+2)), K = 2. Phase crossover: −90° − atan ω − atan(ω/2) = −180° gives
    ω·ω/2 = 1 (tangent of a sum), ω_pc = √2, where |L| = K/(√2·√3·√6) = K/6: GM = 6/K = 3 (9.54 dB).
    Gain crossover: ω²(ω² + 1)(ω² + 4) = K², a cubic in x = ω² (solved here with numpy.roots), and
    PM = 90° − atan ω_gc − atan(ω_gc/2). python-control's numbers (exact on the transfer function,
    interpolated on BodeData samples) equal these, and the bars drawn on the plot sit at them."""
    import control
    K = 2.0
    w_pc, gm = math.sqrt(2.0), 6.0 / K
    x = max(r.real for r in np.roots([1.0, 5.0, 4.0, -K * K]) if abs(r.imag) < 1e-12 and r.real > 0)
    w_gc = math.sqrt(x)
    pm = 90.0 - math.degrees(math.atan(w_gc) + math.atan(w_gc / 2))
    exact = stability_margins(control.tf([K], [1.0, 3.0, 2.0, 0.0]))
    assert (exact.gain_margin, exact.phase_crossover) == pytest.approx((gm, w_pc), rel=1e-9)
    assert (exact.phase_margin, exact.gain_crossover) == pytest.approx((pm, w_gc), rel=1e-9)
    w = np.logspace(-2, 2, 400)
    data = BodeData(w, K / (1j * w * (1j * w + 1) * (1j * w + 2)), "u", "y", "N", "m")
    sampled = data.margins()
    assert (sampled.gain_margin, sampled.phase_margin) == pytest.approx((gm, pm), rel=1e-3)
    fig = plot_bode(data, margins=exact)
    lines = {ln.get_gid(): ln for ax in fig.get_axes() for ln in ax.get_lines() if ln.get_gid()}
    gx, gy = lines["gain-margin"].get_data()
    assert np.allclose(gx, w_pc) and sorted(gy) == pytest.approx([-20 * math.log10(gm), 0.0])
    px, py = lines["phase-margin"].get_data()
    assert np.allclose(px, w_gc) and sorted(py) == pytest.approx([-180.0, -180.0 + pm])
    assert all(UNIT.search(t) for t in axis_labels(fig))


def test_damping_lines_lie_at_cos_theta_equal_zeta_and_circles_at_the_natural_frequency():
    """Each constant-ζ ray makes the angle θ = acos ζ with the negative real axis; each constant-ω_n
    curve has radius ω_n; λ = −ζω_n ± iω_n√(1 − ζ²) (ζ = 0.5, ω_n = 2) lies on the ζ = 0.5 ray."""
    zeta, wn = 0.5, 2.0
    lam = np.array([complex(-zeta * wn, wn * math.sqrt(1 - zeta**2)), complex(-zeta * wn, -wn * math.sqrt(1 - zeta**2)),
                    -0.3])
    fig = plot_eigenvalue_map(lam, zoom=False)
    ax = fig.get_axes()[0]
    rays = [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("damping=")]
    circles = [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("wn=")]
    assert len(rays) == 12 and circles
    for ln in rays:
        z = float(ln.get_gid().split("=")[1])
        xs, ys = ln.get_data()
        theta = math.atan2(abs(ys[-1]), -xs[-1])
        assert math.cos(theta) == pytest.approx(z, abs=1e-12)
    for ln in circles:
        xs, ys = ln.get_data()
        assert np.hypot(xs, ys) == pytest.approx(float(ln.get_gid().split("=")[1]), rel=1e-12)
    ray = next(ln for ln in rays if ln.get_gid() == "damping=0.5")
    xs, ys = ray.get_data()
    assert xs[-1] * lam[0].imag - abs(ys[-1]) * lam[0].real == pytest.approx(0.0, abs=1e-9)
    assert all(UNIT.search(t) for t in axis_labels(fig))


# ------------------------------------------------------------------------------------ report page
class _Page(HTMLParser):
    """Tables by id (rows of cell text), figures' axis labels, SVG text, every src/href value, and the
    JSON of the operating point; an iframe's srcdoc page is parsed as part of the page."""

    def __init__(self):
        super().__init__()
        self.tables, self.figures, self.links, self.scripts, self.svg_text = {}, [], [], {}, []
        self._table = self._row = self._cell = self._script = None
        self._in_svg = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href"):
            if key in a:
                self.links.append(a[key])
        if tag == "iframe" and "srcdoc" in a:
            inner = _Page()
            inner.feed(a["srcdoc"])
            self.links += inner.links
            self.scripts.update(inner.scripts)
        if tag == "link":
            self.links.append(a.get("href", "<link>"))
        if tag == "table":
            self._table = self.tables.setdefault(a.get("id", f"t{len(self.tables)}"), [])
        elif tag == "tr" and self._table is not None:
            self._row = []
            self._table.append(self._row)
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
        elif tag == "figure" and "data-axis-labels" in a:
            self.figures.append(json.loads(a["data-axis-labels"]))
        elif tag == "script":
            self._script = [a.get("id", ""), []]
        elif tag == "svg":
            self._in_svg += 1

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "table":
            self._table = None
        elif tag == "script" and self._script is not None:
            self.scripts[self._script[0]] = "".join(self._script[1])
            self._script = None
        elif tag == "svg":
            self._in_svg -= 1

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._script is not None:
            self._script[1].append(data)
        if self._in_svg:
            self.svg_text.append(data)


@pytest.fixture(scope="module")
def report(rotor_demo, tmp_path_factory):
    rep = build_report(rotor_demo, duration=0.3, compiled=False, pairs=2)
    path = rep.write_html(tmp_path_factory.mktemp("report") / "report.html")
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return rep, page


def test_report_lists_every_parameter_with_its_value_unit_and_source(report, rotor_demo):
    _rep, page = report
    header, *rows = page.tables["parameter-table"]
    assert header[:3] == ["parameter", "value", "unit"]
    assert [r[0] for r in rows] == list(rotor_demo.parameter_names)
    for row, spec in zip(rows, rotor_demo.spec.parameters):
        assert float(row[1]) == pytest.approx(spec.value, rel=1e-5) and row[2] == spec.unit
        assert "flapping-rotor-demo" in row[4]                      # origin: the preset
    documented = {r[0]: r[5] for r in rows}                         # docs/presets.md's source column
    assert documented["g"] == "standard gravity" and documented["k_flap"].startswith("estimate")


def test_report_figures_label_every_axis_with_a_unit(report):
    _rep, page = report
    assert len(page.figures) >= 5                                  # picture, eigenvalues, Bode, simulation
    text = unescape(" ".join(page.svg_text))
    for labels in page.figures:
        assert labels
        for lab in labels:
            assert UNIT.search(lab), lab
            assert all(part in text for part in lab.split("\n")), lab      # drawn as text in the SVG


def test_report_trim_is_an_equilibrium_when_re_evaluated(report, rotor_demo):
    """ẋ at the page's operating point, evaluated afresh: zero for every state except the hub's
    azimuth, which turns at the rotor-speed input (a prescribed motion); in hover the base is at rest."""
    _rep, page = report
    point = json.loads(page.scripts["operating-point"])
    m = rotor_demo
    x = np.array([point["x0"][n] for n in m.state_names])
    u = np.array([point["u0"][n] for n in m.input_names])
    xdot = dict(zip(m.state_names, m.state_derivative(0.0, x, u, np.array(point["p"]))))
    prescribed = [n for n in m.state_names if n.startswith("shaft.")]
    assert prescribed == ["shaft.azimuth"]
    assert xdot["shaft.azimuth"] == pytest.approx(point["u0"]["rotor_speed"], rel=1e-12)
    g = m.spec.parameter("g").value
    assert max(abs(v) for n, v in xdot.items() if n not in prescribed) < 1e-8 * g
    trimmed = {r[0]: float(r[1]) for r in page.tables["trim-unknowns"][1:]}
    assert trimmed["theta_0"] == pytest.approx(point["u0"]["theta_0"], rel=1e-5)


def test_report_page_is_self_contained(report):
    _rep, page = report
    assert {"scene-data", "renderer"} <= set(page.scripts)                # the animation, inline
    outside = [v for v in page.links if re.match(r"\s*(https?:)?//", v or "")]
    assert not outside
    assert all(v.startswith("#") for v in page.links), page.links          # only links within the page


# ------------------------------------------------------------------------------------ bad input
def _cli(args, capsys) -> tuple[int, str]:
    code = run(args)
    err = capsys.readouterr().err.strip()
    return code, err


def test_report_bad_input_is_one_line_exit_2_and_leaves_no_file(tmp_path, capsys, rotor_demo):
    out = tmp_path / "r.html"
    code, err = _cli(["report", "no-such-vehicle", "--out", str(out)], capsys)
    assert code == 2 and len(err.splitlines()) == 1 and "no-such-vehicle" in err and not out.exists()
    bad = tmp_path / "bad.json"
    bad.write_text('{"x0": {"base.x": ', encoding="utf-8")
    code, err = _cli(["report", "flapping-rotor-demo", "--at", str(bad), "--out", str(out)], capsys)
    assert code == 2 and len(err.splitlines()) == 1 and "bad.json" in err and not out.exists()
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text("vehicle: free-rigid-body\nduration: 1.0\ncontroller: {type: lqr, Q: 1.0, R: 1.0}\n",
                        encoding="utf-8")
    out.write_text("an older report", encoding="utf-8")
    code, err = _cli(["report", "flapping-rotor-demo", "--scenario", str(scenario), "--out", str(out)], capsys)
    assert code == 2 and len(err.splitlines()) == 1 and "free-rigid-body" in err
    assert out.read_text(encoding="utf-8") == "an older report"          # untouched
    assert set(tmp_path.iterdir()) == {bad, scenario, out}                 # no temporary file left behind


# ------------------------------------------------------------------------------------ trim sweep
@pytest.fixture(scope="module")
def quadrotor_disc():
    import rotorlab
    return rotorlab.load("intermeshing-quadrotor-disc")


def test_trim_against_airspeed_is_level_flight_with_a_power_bucket_and_labelled_axes(quadrotor_disc):
    """intermeshing-quadrotor-disc at 0, 10 and 20 m/s: ẋ re-evaluated at each trim is steady level
    flight (ẋ_north = V, the other position, attitude and velocity rates 0); the nose pitches down
    further as speed grows (the rotor thrust tilts forward to balance the drag); the total rotor power
    at 10 m/s is below hover (translational lift: the induced velocity, and so the induced power,
    falls with speed, Glauert's momentum theory) — the bucket of the power curve."""
    from rotorlab.analysis.trim_sweep import trim_sweep
    m = quadrotor_disc
    speeds = [0.0, 10.0, 20.0]
    sweep = trim_sweep(m, speeds)
    assert sweep.success.all()
    for V, r in zip(speeds, sweep.results):
        xdot = dict(zip(m.state_names, m.state_derivative(0.0, r.x, r.u)))
        assert xdot["base.x"] == pytest.approx(V, abs=1e-8)
        steady = [n for n in m.state_names if n != "base.x"]
        assert max(abs(xdot[n]) for n in steady) < 1e-7
    pitch = sweep.values["base.pitch"]
    assert pitch[0] == pytest.approx(0.0, abs=1e-9) and pitch[2] < pitch[1] < 0.0
    total = sum(sweep.power.values())
    assert len(sweep.power) == 4 and total[1] < total[0]
    fig = sweep.plot()
    assert all(UNIT.search(t) for t in axis_labels(fig))
    assert "airspeed [m/s]" in axis_labels(fig) and "power [kW]" in axis_labels(fig)


def test_trim_sweep_command_writes_its_table_and_refuses_a_plot_without_a_sweep(quadrotor_disc, tmp_path, capsys):
    import pandas as pd
    table = tmp_path / "sweep.csv"
    assert run(["trim", "intermeshing-quadrotor-disc", "--sweep-airspeed", "0,10", "--csv", str(table), "-q"]) == 0
    df = pd.read_csv(table)
    assert list(df["airspeed [m/s]"]) == [0.0, 10.0] and df["success"].all()
    assert df["base.pitch [rad]"][1] < 0.0                       # nose down against the drag
    power = df[[c for c in df.columns if c.endswith(".power [W]")]].sum(axis=1)
    assert power[1] < power[0]
    code, err = _cli(["trim", "intermeshing-quadrotor-disc", "--plot", str(tmp_path / "p.png")], capsys)
    assert code == 2 and "--sweep-airspeed" in err and not (tmp_path / "p.png").exists()
