"""Result objects (issue 13, item 6): operating points save and load through one class; rotor performance
is a result with ``to_dataframe()`` and ``.plot()`` drawn by ``rotorlab.plots``."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis.trim_solver import OperatingPoint, TrimTarget
from rotorlab.errors import RotorlabWarning, SpecError


def _point(model):
    x0 = model.make_state({"base.roll": 0.1, "base.z": -3.0, "base.vx": 2.5})
    return OperatingPoint(x0=x0, u0=model.inputs(), target=TrimTarget(airspeed=2.5), residual=np.array([1e-9]),
                          equation_names=("base.vx_dot",), t=0.5, p=model.parameters(),
                          state_names=tuple(model.state_names), input_names=tuple(model.input_names),
                          spec_hash=model.spec_hash)


def test_operating_point_round_trips_through_its_file_with_provenance(tmp_path):
    model = rotorlab.load("free-rigid-body")
    op = _point(model)
    path = op.save(tmp_path / "op.json", model, success=True)
    saved = json.loads(path.read_text())
    assert saved["spec_hash"] == model.spec_hash and saved["model"] == model.name and saved["success"] is True
    assert "rotorlab_version" in saved and "created" in saved
    back = OperatingPoint.load(path, model)
    np.testing.assert_array_equal(back.x0, op.x0)
    np.testing.assert_array_equal(back.u0, op.u0)
    np.testing.assert_array_equal(back.p, op.p)
    assert back.target == op.target and back.t == 0.5 and back.equation_names == op.equation_names
    # the roll angle survives as the quaternion of a 0.1 rad rotation about x: (cos 0.05, sin 0.05, 0, 0)
    qi = model.state_names.index("base.qw")
    np.testing.assert_allclose(back.x0[qi:qi + 4], [math.cos(0.05), math.sin(0.05), 0.0, 0.0], atol=1e-15)


def test_operating_point_of_another_description_warns_and_a_bad_file_is_one_clear_error(tmp_path):
    model = rotorlab.load("free-rigid-body")
    path = _point(model).save(tmp_path / "op.json", model)
    data = json.loads(path.read_text())
    data["spec_hash"] = "0123456789ab"
    path.write_text(json.dumps(data))
    with pytest.warns(RotorlabWarning, match="another version of the free-rigid-body description"):
        OperatingPoint.load(path, model)
    del data["x0"]["base.vx"]
    path.write_text(json.dumps(data))
    with pytest.warns(RotorlabWarning), pytest.raises(SpecError, match=r"op\.json: x0 lacks states base\.vx"):
        OperatingPoint.load(path, model)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(SpecError, match="cannot parse operating point .*bad.json"):
        OperatingPoint.load(tmp_path / "bad.json", model)


def test_rotor_performance_is_a_result_with_a_dataframe_and_a_plot(tmp_path):
    """The ideal-rotor identity FM = C_T^{3/2} / (√2 C_P) holds row by row in the DataFrame."""
    from rotorlab.analysis.hover_performance import RotorPerformance, rotor_performance
    from rotorlab.spec.rotor_io import load_rotor_file

    res = rotor_performance(load_rotor_file("harrington-rotor-2"), np.radians([6.0, 10.0]), coaxial=False,
                            n_annuli=20)
    assert isinstance(res, RotorPerformance) and not res.coaxial
    df = res.to_dataframe()
    np.testing.assert_allclose(df["FM"], df["CT"] ** 1.5 / (math.sqrt(2) * df["CP"]), rtol=1e-12)
    assert df.attrs["units"]["power"] == "W" and df.attrs["rotor"] == "harrington-rotor-2"
    out = res.plot(tmp_path / "h2.png")
    assert (tmp_path / "h2.png").stat().st_size > 0 and out is not None
    # the same table as an xarray Dataset, written to NetCDF and read back: the identity still holds
    import xarray as xr
    ds = res.to_xarray()
    assert ds["power"].attrs["units"] == "W" and ds.attrs["rotor"] == "harrington-rotor-2"
    ds.to_netcdf(tmp_path / "h2.nc")
    back = xr.load_dataset(tmp_path / "h2.nc")
    np.testing.assert_allclose(back["FM"], back["CT"] ** 1.5 / (math.sqrt(2) * back["CP"]), rtol=1e-12)
