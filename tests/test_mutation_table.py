"""The mutation table of benchmarks/mutations.py applies to the current source (issue 20).

Each row is an exact source edit: its ``old`` text must occur exactly once in its file, and the tests
it names must exist, or ``make mutations`` would refuse to run (or, worse, a renamed file would leave a
mutation that tests nothing). Checking the table costs milliseconds; running it is by hand."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _mutations():
    """``benchmarks/mutations.py``, loaded by path (benchmarks/ is no package)."""
    name = "rotorlab_benchmark_mutations"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / "mutations.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module          # before exec: its dataclass looks its module up
        spec.loader.exec_module(module)
    return sys.modules[name]


def test_every_mutation_applies_exactly_once_and_names_existing_tests():
    mutations = _mutations()
    assert mutations.table_problems() == []


def test_the_table_covers_every_area_of_the_physics():
    """At least 30 mutations (the issue's floor), and each area of the physics has its own."""
    mutations = _mutations().MUTATIONS
    assert len(mutations) >= 30
    areas = {mu.area for mu in mutations}
    assert {"engine", "integrators", "aero", "inflow", "atmosphere", "wind", "trim", "linearization",
            "control", "estimation", "flexible"} <= areas
    for area in ("control", "estimation", "flexible"):
        assert sum(mu.area == area for mu in mutations) >= 3, area


def test_the_table_check_reports_a_rotted_row(tmp_path):
    """A copy of the source where one mutation's text is gone, and one where it occurs twice: both are
    reported by id (so the check can fail)."""
    mutations = _mutations()
    mu = mutations.MUTATIONS[0]
    for text in ("", mu.old + "\n" + mu.old):
        target = tmp_path / mu.file
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8")
        problems = mutations.table_problems(tmp_path)
        assert any(p.startswith(f"{mu.id}: its old text occurs {text.count(mu.old)} times") for p in problems)
