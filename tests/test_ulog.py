"""PX4 ULog in: a file written here byte by byte from the ULog format specification
(https://docs.px4.io/main/en/dev_log/ulog_file_format.html, independent of pyulog's writer) loads
with the right values, frames and times."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rotorlab.errors import SpecError
from rotorlab.ident.ulog import read_ulog

_PACK = {"uint64_t": "Q", "float": "f", "double": "d", "int32_t": "i", "uint8_t": "B"}
START_US = 5_000_000


def _message(kind: str, payload: bytes) -> bytes:
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def write_ulog(path, topics: dict) -> None:
    """topics: name -> (fields [(type, name, count)], rows [tuple of values, arrays flattened][, write
    times]): the data messages are written in the order of the write times (default: the rows' first
    field, the timestamp), as a logger writes them."""
    out = bytearray(b"ULog\x01\x12\x35" + bytes([1]) + struct.pack("<Q", START_US))
    out += _message("B", bytes(16) + struct.pack("<3Q", 0, 0, 0))          # flag bits: nothing special
    key, value = b"char[3] ver", b"1.0"
    out += _message("I", bytes([len(key)]) + key + value)
    for name, (fields, *_rows) in topics.items():
        spec = "".join(f"{t}[{n}] {f};" if n > 1 else f"{t} {f};" for t, f, n in fields)
        out += _message("F", f"{name}:{spec}".encode())
    for msg_id, name in enumerate(topics):
        out += _message("A", struct.pack("<BH", 0, msg_id) + name.encode())
    events = []
    for msg_id, (_name, (fields, rows, *order)) in enumerate(topics.items()):
        fmt = "<" + "".join(_PACK[t] * n for t, _f, n in fields)
        for k, row in enumerate(rows):
            events.append((order[0][k] if order else row[0], msg_id, struct.pack(fmt, *row)))
    for _t, msg_id, data in sorted(events, key=lambda e: (e[0], e[1])):
        out += _message("D", struct.pack("<H", msg_id) + data)
    path.write_bytes(bytes(out))


def attitude(t):
    """Roll, pitch, yaw [rad] of the test flight (smooth, yaw through +-pi)."""
    return 0.3 * np.sin(0.7 * t), 0.2 * np.cos(0.5 * t), 3.0 + 0.4 * t


def flight(tmp_path, *, nan_at=None, backwards=False):
    """A 6 s log: rates at 200 Hz (timestamp_sample 1 ms before timestamp), attitude at 50 Hz, local
    position at 20 Hz from 0.3 s on, torque setpoint at 100 Hz."""
    topics = {}
    t = np.arange(0.0, 6.0, 0.005)
    rows = [(int(START_US + 1e6 * ti + 1000), int(START_US + 1e6 * ti), float(np.sin(ti)), 0.1 * ti, -0.2)
            for ti in t]
    topics["vehicle_angular_velocity"] = ([("uint64_t", "timestamp", 1), ("uint64_t", "timestamp_sample", 1),
                                           ("float", "xyz", 3)], rows)
    t = np.arange(0.0, 6.0, 0.02)
    q = Rotation.from_euler("ZYX", np.column_stack(attitude(t)[::-1])).as_quat()          # (x, y, z, w)
    q = np.column_stack([q[:, 3], q[:, :3]])
    q[::7] *= -1                                                                              # same attitude
    topics["vehicle_attitude"] = ([("uint64_t", "timestamp", 1), ("float", "q", 4)],
                                  [(int(START_US + 1e6 * ti), *qi) for ti, qi in zip(t, q)])
    t = np.arange(0.3, 6.0, 0.05)
    vel = np.column_stack([1.0 + 0.1 * t, -0.5 * np.ones_like(t), 0.2 * t])
    if nan_at is not None:
        vel[nan_at, 0] = np.nan
    ts = START_US + 1e6 * t
    written = ts.copy()
    if backwards:
        ts[10] = ts[8]
    topics["vehicle_local_position"] = ([("uint64_t", "timestamp", 1), ("float", "x", 1), ("float", "y", 1),
                                         ("float", "z", 1), ("float", "vx", 1), ("float", "vy", 1),
                                         ("float", "vz", 1)],
                                        [(int(a), 2 * ti, 0.0, -10.0, *v) for a, ti, v in zip(ts, t, vel)], written)
    t = np.arange(0.0, 6.0, 0.01)
    topics["vehicle_torque_setpoint"] = ([("uint64_t", "timestamp", 1), ("float", "xyz", 3)],
                                         [(int(START_US + 1e6 * ti), 0.5, -0.25, 0.1 * ti) for ti in t])
    path = tmp_path / "flight.ulg"
    write_ulog(path, topics)
    return path


MAPPING = {"name": "test", "joint": "base", "rate": 50,
           "states": {"rates": {"topic": "vehicle_angular_velocity", "fields": ["xyz[0]", "xyz[1]", "xyz[2]"]},
                      "attitude": {"topic": "vehicle_attitude", "fields": ["q[0]", "q[1]", "q[2]", "q[3]"]},
                      "velocity": {"topic": "vehicle_local_position", "fields": ["vx", "vy", "vz"], "frame": "ned"},
                      "position": {"topic": "vehicle_local_position", "fields": ["x", "y", "z"]}},
           "inputs": {"aileron": {"topic": "vehicle_torque_setpoint", "field": "xyz[0]", "scale": 0.1, "offset": 0.01}}}


def test_ulog_values_frames_and_times(tmp_path):
    log = read_ulog(flight(tmp_path), MAPPING)
    t = log.index.to_numpy()
    # the grid: 50 Hz over the span every topic covers (local position starts at 0.3 s), seconds from the log start
    assert t[0] == pytest.approx(0.3) and np.allclose(np.diff(t), 0.02) and t[-1] <= 5.95 + 1e-9
    # body rates: timestamp_sample (1 ms before timestamp) is the time used
    assert np.allclose(log["base.wx"], np.sin(t), atol=2e-5)
    assert np.allclose(log["base.wy"], 0.1 * t, atol=1e-6) and np.allclose(log["base.wz"], -0.2)
    roll, pitch, yaw = attitude(t)
    assert np.allclose(log["base.roll"], roll, atol=3e-4) and np.allclose(log["base.pitch"], pitch, atol=3e-4)
    assert np.allclose(np.angle(np.exp(1j * (log["base.yaw"] - yaw))), 0, atol=3e-4)
    # NED velocity rotated into body axes: v_B = R_WB^T v_W, R_WB from scipy's own Euler convention
    v_ned = np.column_stack([1.0 + 0.1 * t, -0.5 * np.ones_like(t), 0.2 * t])
    R = Rotation.from_euler("ZYX", np.column_stack([yaw, pitch, roll]))
    v_body = R.inv().apply(v_ned)
    for j, c in enumerate(("base.vx", "base.vy", "base.vz")):
        assert np.allclose(log[c], v_body[:, j], atol=2e-3)
    assert np.allclose(log["base.x"], 2 * t, atol=1e-5) and np.allclose(log["base.z"], -10.0)
    assert np.allclose(log["aileron"], 0.01 + 0.1 * 0.5)


def test_ulog_window_and_model_check(tmp_path):
    import rotorlab
    model = rotorlab.load("free-rigid-body")
    mapping = {k: v for k, v in MAPPING.items() if k != "inputs"}
    log = read_ulog(flight(tmp_path), mapping, model, window=(1.0, 2.0), rate=10)
    assert np.allclose(log.index, np.linspace(1.0, 2.0, 11))
    with pytest.raises(SpecError, match="unknown channel 'aileron'"):
        read_ulog(flight(tmp_path), MAPPING, model)
    with pytest.raises(SpecError, match=r"window 0:2 s is outside .*0\.3"):
        read_ulog(flight(tmp_path), mapping, window=(0.0, 2.0))


def test_ulog_bad_input_names_topic_and_field(tmp_path):
    with pytest.raises(SpecError, match=r"topic 'vehicle_local_position', field 'vx': non-finite value at t = 1\.3"):
        read_ulog(flight(tmp_path, nan_at=20), MAPPING)
    with pytest.raises(SpecError, match=r"topic 'vehicle_local_position': time timestamp goes backwards"):
        read_ulog(flight(tmp_path, backwards=True), MAPPING)
    bad = {**MAPPING, "inputs": {"aileron": {"topic": "vehicle_torque_setpoint", "field": "xyz[7]"}}}
    with pytest.raises(SpecError, match=r"has no field 'xyz\[7\]'"):
        read_ulog(flight(tmp_path), bad)
    bad = {**MAPPING, "inputs": {"aileron": {"topic": "actuator_outputs", "field": "output[0]"}}}
    with pytest.raises(SpecError, match="topic 'actuator_outputs' is not in the log"):
        read_ulog(flight(tmp_path), bad)
    (tmp_path / "junk.ulg").write_bytes(b"not a ulog")
    with pytest.raises(SpecError, match="not a readable ULog file"):
        read_ulog(tmp_path / "junk.ulg", MAPPING)


def test_shipped_multicopter_mapping_loads():
    from rotorlab.ident.ulog import load_mapping
    m = load_mapping("px4-multicopter")
    assert m["states"]["attitude"]["topic"] == "vehicle_attitude" and m["rate"] == 100


SPIN = {"name": "spinning-body", "gravity": 0.0,
        "parameters": [{"name": n, "value": v} for n, v in (("Ixx", 0.1), ("Iyy", 0.2), ("Izz", 0.25))],
        "bodies": [{"name": "body", "mass": 2.0, "inertia": {"ixx": "Ixx", "iyy": "Iyy", "izz": "Izz"}}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "body"}],
        "simulation": {"dt": 0.005, "initial_state": {"base.wx": 1.0, "base.wy": 0.5, "base.wz": 2.0}}}
SPIN_MAPPING = {"rate": 50, "states": {k: MAPPING["states"][k] for k in ("rates", "attitude")}}


@pytest.fixture(scope="module")
def spin_ulog(tmp_path_factory):
    """(model, path): rates and attitude of a torque-free body flown with Ixx = 0.12 kg m², written as
    PX4 topics at different rates (200 and 50 Hz) with gyro noise (σ = 0.01 rad/s)."""
    import rotorlab
    from rotorlab.ident import synthetic_log
    body = rotorlab.load(rotorlab.spec.io.spec_from_dict(SPIN))
    truth = synthetic_log(body, None, 2.0, parameters={"Ixx": 0.12}, noise=0, sample_dt=0.005,
                          channels=["base.wx", "base.wy", "base.wz", "base.roll", "base.pitch", "base.yaw"])
    t = truth.index.to_numpy()
    rng = np.random.default_rng(8)
    w = truth[["base.wx", "base.wy", "base.wz"]].to_numpy() + rng.normal(0, 0.01, (t.size, 3))
    q = Rotation.from_euler("ZYX", truth[["base.yaw", "base.pitch", "base.roll"]].to_numpy()).as_quat()
    q = np.column_stack([q[:, 3], q[:, :3]])
    topics = {"vehicle_angular_velocity": ([("uint64_t", "timestamp", 1), ("float", "xyz", 3)],
                                           [(int(START_US + 1e6 * ti), *wi) for ti, wi in zip(t, w)]),
              "vehicle_attitude": ([("uint64_t", "timestamp", 1), ("float", "q", 4)],
                                   [(int(START_US + 1e6 * ti), *qi) for ti, qi in zip(t[::4], q[::4])])}
    path = tmp_path_factory.mktemp("spin") / "spin.ulg"
    write_ulog(path, topics)
    return body, path


def test_identification_from_a_ulog(spin_ulog):
    """The ULog read back through the mapping and identified: Ixx within 3σ of the truth."""
    import warnings

    from rotorlab.ident import identify
    body, path = spin_ulog
    log = read_ulog(path, SPIN_MAPPING, body)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = identify(body, log, ["Ixx"], channels=["base.wx", "base.wy", "base.wz"], compiled=False)
    assert r.success and abs(r.estimates["Ixx"] - 0.12) < 3 * r.std_errors["Ixx"]


def test_cli_identify_from_a_ulog_and_a_bad_ulog(spin_ulog, tmp_path):
    """``rotorlab identify VEHICLE file.ulg --mapping FILE`` end to end: exit 0 and the estimate
    within 3σ of the Ixx the log was flown with; a file that is not a ULog: exit 2, one line naming it."""
    import pandas as pd
    import yaml
    from typer.testing import CliRunner

    from rotorlab.cli.app import app
    _body, path = spin_ulog
    vehicle = tmp_path / "spinning-body.yaml"
    vehicle.write_text(yaml.safe_dump(SPIN))
    mapping = tmp_path / "mapping.yaml"
    mapping.write_text(yaml.safe_dump(SPIN_MAPPING))
    out = tmp_path / "report"
    runner = CliRunner()
    args = ["identify", str(vehicle), str(path), "--mapping", str(mapping), "--param", "Ixx=0.1:0.05:0.2",
            "--channels", "base.wx,base.wy,base.wz", "--vm", "--no-plots", "--out", str(out)]
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    table = pd.read_csv(out / "estimates.csv", index_col=0)
    assert abs(table.loc["Ixx", "estimate"] - 0.12) < 3 * table.loc["Ixx", "std_error"]
    assert table.loc["Ixx", "std_error"] < 0.01            # the data determine it (not the bounds)
    junk = tmp_path / "junk.ulg"
    junk.write_bytes(b"ULog\x01 truncated")
    r = runner.invoke(app, ["identify", str(vehicle), str(junk), "--mapping", str(mapping), "--param", "Ixx", "--vm"])
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.exit_code == 2 and "Traceback" not in r.output
    assert len(lines) == 1 and str(junk) in " ".join(r.stderr.split()) and "not a readable ULog file" in lines[0], \
        r.stderr
