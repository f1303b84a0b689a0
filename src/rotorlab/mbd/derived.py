"""Derived signals in the graph: y = offset + Σ (Π gains) x, optional lag and limits.

Descriptions and the equation: :mod:`rotorlab.spec.derived`. Evaluated in declaration order
before the loads, so a load's scalar field may name any derived signal.
"""

from __future__ import annotations

import casadi as ca

from ..errors import BuildError
from .loads import LoadContext
from .tree import KinematicTree

__all__ = ["derived_signals"]


def derived_signals(tree: KinematicTree, ctx: LoadContext) -> dict[str, ca.SX]:
    """Values of the vehicle's derived signals (lag states are declared on ``ctx``)."""
    states = {c.name: tree.q[i] for i, c in enumerate(tree.q_coords)}
    states.update({c.name: tree.v[i] for i, c in enumerate(tree.v_coords)})
    states.update(getattr(tree, "joint_states", {}))     # joint coordinates of the Lagrange formulation
    values: dict[str, ca.SX] = {}
    for i, d in enumerate(tree.spec.derived):
        y = tree.scalar(d.offset)
        for k, term in enumerate(d.terms):
            if term.of in values:
                x = values[term.of]
            elif term.of in tree.symbol_values:
                x = tree.symbol_values[term.of]
            elif term.of in states:
                x = states[term.of]
            else:
                raise BuildError(f"derived[{i}].terms[{k}].of: {term.of!r} is not a state of this vehicle "
                                 f"(states: {sorted(states)})")
            gain = ca.SX(1.0)
            for factor in term.gain:
                gain = gain * tree.scalar(factor)
            y = y + gain * x
        if d.lag is not None:
            # τ ẏ_lag = y − y_lag: a first-order servo or filter
            st = ctx.add_state(f"{d.name}.lag", d.unit, d.initial, f"first-order lag of derived signal {d.name}")
            st.rate = (y - st.symbol) / tree.scalar(d.lag)
            y = st.symbol
        if d.limits is not None:
            y = ca.fmin(ca.fmax(y, tree.scalar(d.limits[0])), tree.scalar(d.limits[1]))
        values[d.name] = y
        tree.symbol_values[d.name] = y
    return values
