"""Energies and momenta of a set of bodies, the output channels both formulations share."""

from __future__ import annotations

import casadi as ca

__all__ = ["energy_and_momentum_outputs"]


def energy_and_momentum_outputs(tree, H: ca.SX, m_H: ca.SX, g) -> list[tuple[str, str, ca.SX]]:
    """(name, unit, expression) of the energies and the world-frame momenta of the bodies of ``tree``:
    T = ½ Hᵀ m^H H, V = gravity + strain + joint springs, linear and angular momentum (about the origin)."""
    kinetic = 0.5 * ca.dot(H, m_H @ H)
    potential = tree.spring_energy
    lin_mom = ca.SX.zeros(3)
    ang_mom = ca.SX.zeros(3)
    for name in tree.body_order:
        b = tree.bodies[name]
        potential = potential + b.potential_energy(g)        # gravity (+ strain energy of a flexible body)
        lin_b, ang_b = b.momentum_W()
        lin_mom = lin_mom + lin_b
        ang_mom = ang_mom + ang_b
    out = [("energy.kinetic", "J", kinetic), ("energy.potential", "J", potential),
           ("energy.total", "J", kinetic + potential)]
    out += [(f"momentum.linear_{ax}", "kg m/s", lin_mom[k]) for k, ax in enumerate("xyz")]
    out += [(f"momentum.angular_{ax}", "kg m^2/s", ang_mom[k]) for k, ax in enumerate("xyz")]
    return out
