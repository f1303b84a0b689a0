"""Bad vehicle descriptions are rejected with messages that name the field and the value."""

from __future__ import annotations

import copy

import pytest

import rotorlab
from rotorlab.errors import DimensionError, SpecError
from rotorlab.spec import parse_spec, spec_from_dict

BASE = {
    "name": "two-links",
    "parameters": [{"name": "m1", "value": 1.0, "unit": "kg"}],
    "bodies": [
        {"name": "a", "mass": "m1", "inertia": [0.1, 0.1, 0.05], "points": {"tip": [0, 0, 0.5]}},
        {"name": "b", "mass": 1.0, "inertia": [0.1, 0.1, 0.05]},
    ],
    "joints": [
        {"name": "j1", "type": "revolute", "parent": "world", "child": "a", "axis": "x"},
        {"name": "j2", "type": "revolute", "parent": "a", "child": "b", "parent_point": "tip", "axis": "y"},
    ],
}


def variant(edit):
    data = copy.deepcopy(BASE)
    edit(data)
    return data


def test_base_description_is_valid():
    model = rotorlab.build_model(spec_from_dict(BASE))
    assert model.nv == 2


@pytest.mark.parametrize("edit,pattern", [
    (lambda d: d["bodies"][1].update(mass=-2.0), r"bodies\[1\]\.mass: mass must be > 0 kg, got -2\.0"),
    (lambda d: d["parameters"][0].update(value=-1.0), r"bodies\[0\]\.mass: mass must be > 0 kg, got -1\.0 \(from 'm1'\)"),
    (lambda d: d["bodies"][0].update(inertia=[0.1, -0.1, 0.05]), r"bodies\[0\]\.inertia: not positive definite"),
    (lambda d: d["bodies"][0].update(inertia=[0.1, 0.1, 0.5]), r"bodies\[0\]\.inertia: .*triangle inequality"),
    (lambda d: d["joints"][1].update(parent="ghost"), r"joints\[1\]\.parent: unknown body 'ghost'"),
    (lambda d: d["joints"][0].update(parent="b"), r"cycle through bodies"),
    (lambda d: d["bodies"][1].pop("mass"), r"bodies\[1\]\.mass: required field is missing"),
    (lambda d: d["bodies"][1].update(mas=1.0), r"bodies\[1\]\.mas: unknown field"),
    (lambda d: d["bodies"][1].update(mass="heavy"), r"bodies\[1\]\.mass: 'heavy' is neither a number nor a declared parameter"),
    (lambda d: d["bodies"][1].update(mass=[1, 2]), r"bodies\[1\]\.mass: .*got \[1, 2\]"),
    (lambda d: d["bodies"][1].update(mass=True), r"bodies\[1\]\.mass: .*got True"),
    (lambda d: d["joints"][1].update(axis=[0, 0, 0]), r"joints\[1\]\.axis: .*non-zero"),
    (lambda d: d["joints"][1].update(type="hinge"), r"joints\[1\]: .*'hinge'"),
    (lambda d: d["joints"][1].update(parent_point="elbow"), r"joints\[1\]\.parent_point: 'a' has no point 'elbow'"),
    (lambda d: d["bodies"].append({"name": "c", "mass": 1.0, "inertia": [1, 1, 1]}), r"bodies: 'c' is not attached"),
    (lambda d: d["bodies"].append(copy.deepcopy(d["bodies"][0])), r"bodies\[2\]\.name: duplicate name 'a'"),
    (lambda d: d.update(gravity="g0"), r"gravity: 'g0' is neither a number nor a declared parameter"),
    (lambda d: d["joints"].__setitem__(1, {"name": "j2", "type": "universal", "parent": "a", "child": "b",
                                           "axes": [{"axis": "x", "coordinate": "p"}, {"axis": [1, 1, 0], "coordinate": "q"}]}),
     r"joints\[1\]: universal joint axes must be orthogonal"),
    (lambda d: d["joints"].__setitem__(0, {"name": "j1", "type": "free", "parent": "a", "child": "b"}),
     r"joints\[0\]: a free joint must have parent 'world', got 'a'"),
    (lambda d: d.update(loads=[{"type": "force", "body": "zz", "force": [0, 0, 1]}]), r"loads\[0\]\.body: unknown body 'zz'"),
    (lambda d: d.update(loads=[{"type": "thruster", "body": "a"}]), r"unknown load type 'thruster'"),
    # a field named like its union's tag (the `steps` list of the `steps` wind) stays in the path
    (lambda d: d.update(environment={"wind": {"type": "steps", "ramp_time": 1.0}}),
     r"environment\.wind\.steps: required field is missing"),
])
def test_bad_description_is_rejected_with_field_path(edit, pattern):
    with pytest.raises(SpecError, match=pattern):
        spec_from_dict(variant(edit))


def test_yaml_loader_never_executes_code(tmp_path):
    """A python tag in a vehicle file is a parse error, not an object construction."""
    marker = tmp_path / "pwned"
    text = f"name: x\nbodies: !!python/object/apply:os.system ['touch {marker}']\n"
    with pytest.raises(SpecError, match="cannot parse"):
        parse_spec(text, "yaml", "evil.yaml")
    assert not marker.exists()


def test_toml_and_yaml_descriptions_are_equivalent(tmp_path):
    yaml_text = """
name: pend
bodies:
  - {name: rod, mass: 1.0, inertia: [0.1, 0.1, 0.01], points: {top: [0, 0, -0.5]}}
joints:
  - {name: pivot, type: revolute, parent: world, child: rod, child_point: top, axis: x}
"""
    toml_text = """
name = "pend"
[[bodies]]
name = "rod"
mass = 1.0
inertia = [0.1, 0.1, 0.01]
points = { top = [0, 0, -0.5] }
[[joints]]
name = "pivot"
type = "revolute"
parent = "world"
child = "rod"
child_point = "top"
axis = "x"
"""
    (tmp_path / "p.yaml").write_text(yaml_text)
    (tmp_path / "p.toml").write_text(toml_text)
    a, b = rotorlab.load(tmp_path / "p.yaml"), rotorlab.load(tmp_path / "p.toml")
    assert a.spec_hash == b.spec_hash


def test_parameter_values_are_checked_when_set():
    model = rotorlab.build_model(spec_from_dict(BASE))
    with pytest.raises(SpecError, match=r"bodies\[0\]\.mass: parameter 'm1'"):
        model.state_derivative(0.0, model.default_state(), p={"m1": -1.0})
    with pytest.raises(SpecError, match="unknown parameter 'mass1'"):
        model.state_derivative(0.0, model.default_state(), p={"mass1": 1.0})


def test_wrong_state_length_names_the_dimension():
    model = rotorlab.build_model(spec_from_dict(BASE))
    with pytest.raises(DimensionError, match="x must have length nx = 4, got 3"):
        model.state_derivative(0.0, [0.0, 0.0, 0.0])


def test_unknown_initial_state_name_is_rejected():
    model = rotorlab.build_model(spec_from_dict(BASE))
    with pytest.raises(SpecError, match="unknown state 'j3.angle'"):
        model.make_state({"j3.angle": 0.1})


def test_description_hash_sees_every_load_field():
    """Two descriptions that differ only inside a load must hash (and so cache) differently."""
    a = variant(lambda d: d.update(loads=[{"type": "force", "body": "a", "force": [0, 0, 1.0]}]))
    b = variant(lambda d: d.update(loads=[{"type": "force", "body": "a", "force": [0, 0, 2.0]}]))
    assert spec_from_dict(a).spec_hash() != spec_from_dict(b).spec_hash()
    assert rotorlab.build_model(spec_from_dict(a)) is not rotorlab.build_model(spec_from_dict(b))


def test_description_round_trips_through_a_dict_with_its_loads():
    data = variant(lambda d: d.update(loads=[{"type": "force", "body": "a", "force": [0, 0, 1.5], "frame": "world"}]))
    spec = spec_from_dict(data)
    again = spec_from_dict(spec.model_dump(mode="json", by_alias=True))
    assert again == spec and again.loads[0].force == [0.0, 0.0, 1.5]
