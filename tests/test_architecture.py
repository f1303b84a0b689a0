"""The package's layering rules (docs/architecture.md), checked on the import statements of src/rotorlab.

Every ``import`` and ``from ... import`` of every module counts, also those inside functions (a lazy
import is still a dependency). Layers, bottom up: ``spec`` -> ``mbd`` -> ``aero``, ``sim`` ->
``analysis``, ``control``, ``estimation``, ``ident`` -> ``studies`` -> ``plots``, ``cli``; top-level
modules (``errors``, ``cache``, ``provenance``, ``load_types``, ``model``, ...) sit where their
imports put them. Deprecated import paths (``rotorlab._compat``) resolve through importlib at
attribute access and are checked separately, in the last tests.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "rotorlab"


def _module_names() -> dict[str, tuple[Path, bool]]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (path, is_pkg)
    return out


MODULES = _module_names()


def _imports(name: str) -> set[str]:
    """rotorlab modules imported by module ``name`` (``from pkg import mod`` counts as ``pkg.mod``)."""
    path, is_pkg = MODULES[name]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == "rotorlab")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "rotorlab":
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.add(sub if sub in MODULES else target)
    found.discard(name)
    return found


GRAPH = {name: _imports(name) for name in MODULES}


def _external(name: str) -> set[str]:
    """Top-level names of the non-rotorlab modules imported by ``name``."""
    path, _ = MODULES[name]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            out.add(node.module.split(".")[0])
    out.discard("rotorlab")
    return out


def _in(package: str, name: str) -> bool:
    return name == f"rotorlab.{package}" or name.startswith(f"rotorlab.{package}.")


def _violations(package: str, forbidden: tuple[str, ...]) -> list[str]:
    return sorted(f"{m} imports {t}" for m, targets in GRAPH.items() if _in(package, m)
                  for t in targets if any(_in(f, t) for f in forbidden))


# --------------------------------------------------------------------------------------- the rules
@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_module_imports(name):
    if _in("rl", name):
        pytest.importorskip("gymnasium", reason="rotorlab.rl needs the 'rl' extra (gymnasium)")
    importlib.import_module(name)


def test_submodule_import_gives_the_module_not_a_function():
    """``import rotorlab.analysis.linearization`` binds the module: no package attribute shadows a submodule."""
    shadowed = []
    for name in MODULES:
        if "." not in name:
            continue
        parent, _, child = name.rpartition(".")
        module = importlib.import_module(name)
        if getattr(importlib.import_module(parent), child) is not module:
            shadowed.append(name)
    assert shadowed == []


def test_engine_imports_no_layer_above_it():
    assert _violations("mbd", ("aero", "sim", "analysis", "control", "estimation", "ident", "studies", "plots",
                               "cli")) == []


def test_descriptions_import_only_errors_and_the_standard_and_pydantic_libraries():
    """``rotorlab.limits`` (input-size guards: standard library and ``errors`` only) counts as part of ``errors``."""
    inside = sorted(f"{m} imports {t}" for m, targets in GRAPH.items() if _in("spec", m)
                    for t in targets if not (_in("spec", t) or t in ("rotorlab.errors", "rotorlab.limits")))
    assert inside == []
    allowed = set(sys.stdlib_module_names) | {"pydantic", "yaml", "__future__"}
    outside = sorted(f"{m} imports {e}" for m in MODULES if _in("spec", m) for e in _external(m) - allowed)
    assert outside == []


def test_aerodynamics_imports_no_simulation_plots_or_analysis():
    assert _violations("aero", ("sim", "plots", "analysis", "studies", "control", "estimation", "ident",
                                "sweeps")) == []


def test_nothing_below_the_command_line_imports_it():
    below = {m: t for m, t in GRAPH.items() if not _in("cli", m) and m != "rotorlab.__main__"}   # the entry point
    assert sorted(f"{m} imports {x}" for m, t in below.items() for x in t if _in("cli", x)) == []


def test_gymnasium_is_imported_only_by_the_learning_environments_and_nothing_imports_them():
    """rotorlab.rl (the optional 'rl' extra) sits beside control and estimation: it alone imports Gymnasium."""
    assert sorted(m for m in MODULES if not _in("rl", m) and "gymnasium" in _external(m)) == []
    assert sorted(f"{m} imports {x}" for m, t in GRAPH.items() if not _in("rl", m) for x in t if _in("rl", x)) == []
    assert _violations("rl", ("studies", "plots", "cli", "sweeps")) == []


def test_no_import_cycles_among_rotorlab_modules():
    """Tarjan's strongly connected components of the import graph: every component is one module."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH.get(v, ()):
            if w not in GRAPH:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert cycles == []


def _modules_after_loading(preset: str) -> list[str]:
    code = (f"import sys, rotorlab; rotorlab.load({preset!r}); print(' '.join(sorted(n for n, m in sys.modules.items() "
            "if n.startswith('rotorlab.') and getattr(m, '__file__', None))))")   # no alias entries
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    return out.stdout.split()


def test_loading_free_rigid_body_imports_no_aerodynamics():
    """Its only loads are gravity (engine): not even the atmosphere is imported."""
    loaded = _modules_after_loading("free-rigid-body")
    assert [m for m in loaded if _in("aero", m) and m != "rotorlab.aero"] == []
    assert [m for m in loaded if _in("studies", m) or _in("sweeps", m) or _in("analysis", m)] == []


def test_loading_a_disc_rotor_vehicle_imports_only_its_load_modules():
    """single-rotor-helicopter uses rotor_disc and fuselage_drag loads: no coaxial or report load module."""
    loaded = set(_modules_after_loading("single-rotor-helicopter"))
    assert {"rotorlab.aero.rotor_loads", "rotorlab.aero.fuselage", "rotorlab.aero.atmosphere"} <= loaded
    assert not loaded & {"rotorlab.aero.coaxial_loads", "rotorlab.aero.report_helicopter", "rotorlab.aero.coaxial"}


def test_the_load_type_table_covers_every_load_description():
    from rotorlab.load_types import LOAD_TYPES
    from rotorlab.spec import load_spec_types

    assert set(LOAD_TYPES) == set(load_spec_types())
    for name, row in LOAD_TYPES.items():
        assert load_spec_types()[name] is row.spec
        assert callable(row.load_function())


# ------------------------------------------------------------------------------- deprecated paths
def test_every_moved_module_path_still_resolves_with_a_deprecation_warning():
    from rotorlab import _compat

    for old, new in _compat.MOVED_MODULES.items():
        alias = importlib.import_module(old)
        target = importlib.import_module(new)
        public = [n for n in getattr(target, "__all__", []) if not n.startswith("_")]
        assert public, new
        with pytest.warns(DeprecationWarning, match=new.replace(".", r"\.")):
            assert getattr(alias, public[0]) is getattr(target, public[0])


def test_every_moved_name_still_resolves_from_its_old_module():
    from rotorlab import _compat

    for (old, name), new in _compat.MOVED_NAMES.items():
        with pytest.warns(DeprecationWarning, match=f"{new}.{name}".replace(".", r"\.")):
            value = getattr(importlib.import_module(old), name)
        assert value is getattr(importlib.import_module(new), name)


def test_moved_names_left_their_old_module():
    """A moved name is not also defined in its old module (one home): it comes only from the alias."""
    from rotorlab import _compat

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for (old, name), _new in _compat.MOVED_NAMES.items():
            assert name not in vars(importlib.import_module(old)), f"{old}.{name}"
