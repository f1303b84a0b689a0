"""Campbell diagram: natural frequencies of a vehicle's flexible bodies against rotor speed.

Each beam body is analysed as clamped at its root. A beam that turns with a rotor (a prescribed
``input_rate`` rotation about its hub's z axis lies between it and the vehicle's free body) is the
rotating beam of :mod:`rotorlab.mbd.beam_modes` at every speed Ω (flap: stiffening by the
centrifugal force N(x); lag: the same minus Ω²), with its hub radius ``mode_hub_radius``; the other
beams (arms) do not depend on Ω. Frequencies in the rotating frame [Hz]; the n/rev lines are
n Ω/2π. The coupled vehicle's modes are the job of ``rotorlab modes``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import SpecError
from ..mbd.beam_modes import BeamProperties, beam_modes
from ..spec.flexible import FlexibleBodySpec
from ..spec.vehicle import VehicleSpec
from ..tables import TableResult

__all__ = ["CampbellDiagram", "campbell_diagram", "spinning_bodies"]


@dataclass(frozen=True)
class CampbellDiagram(TableResult):
    """Modal frequencies [Hz] (one array per ``body.mode``) over ``rotor_speeds`` [rad/s]."""

    vehicle: str
    rotor_speeds: np.ndarray
    frequencies: dict = field(default_factory=dict)
    rotating: dict = field(default_factory=dict)       # mode name -> True for a rotating blade

    def to_dataframe(self):
        import pandas as pd
        data = {"rotor_speed [rad/s]": self.rotor_speeds, "rotor_speed [rpm]": self.rotor_speeds * 30 / np.pi}
        data.update({f"{k} [Hz]": v for k, v in self.frequencies.items()})
        return pd.DataFrame(data)

    def crossings(self, per_rev: int = 1) -> dict[str, float]:
        """Rotor speeds [rad/s] where a mode's frequency crosses the ``per_rev`` line (first crossing)."""
        out = {}
        line = per_rev * self.rotor_speeds / (2 * np.pi)
        for name, f in self.frequencies.items():
            d = f - line
            idx = np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]
            if idx.size:
                i = idx[0]
                out[name] = float(self.rotor_speeds[i] - d[i] * (self.rotor_speeds[i + 1] - self.rotor_speeds[i])
                                  / (d[i + 1] - d[i]))
        return out

    def plot(self, out=None, per_rev=(1, 2, 3, 4)):
        from ..plots.campbell import plot_campbell
        return plot_campbell(self, out=out, per_rev=per_rev)


def spinning_bodies(spec: VehicleSpec) -> set[str]:
    """Bodies that turn with a rotor: a prescribed input_rate rotation about a z axis (a shaft)
    lies on their joint path towards the free body (or the world)."""
    parent_joint = {j.child: j for j in spec.joints}

    def is_shaft(j) -> bool:
        return j.type == "prescribed" and any(
            m.kind == "rotation" and m.signal.type == "input_rate" and abs(abs(m.axis[2]) - 1.0) < 1e-12
            for m in j.motions_)

    out = set()
    for b in spec.bodies:
        node = b.name
        while node in parent_joint and parent_joint[node].type != "free":
            if is_shaft(parent_joint[node]):
                out.add(b.name)
                break
            node = parent_joint[node].parent
    return out


def campbell_diagram(spec: VehicleSpec, rotor_speeds) -> CampbellDiagram:
    """Frequencies of every flexible body of ``spec`` at each rotor speed [rad/s] (see module)."""
    speeds = np.asarray(rotor_speeds, dtype=float).reshape(-1)
    if speeds.size < 2 or np.any(speeds < 0) or not np.all(np.isfinite(speeds)):
        raise SpecError(f"rotor speeds: need at least two finite values >= 0 rad/s, got {speeds.tolist()}")
    beams = [b for b in spec.bodies if isinstance(b, FlexibleBodySpec) and b.beam.flexible]
    if not beams:
        raise SpecError(f"vehicle {spec.name!r} has no flexible body: a Campbell diagram needs one")
    spinning = spinning_bodies(spec)
    freqs, rotating = {}, {}
    for b in beams:
        beam = b.beam
        for plane, j_tip in (("z", beam.tip_inertia[1]), ("y", beam.tip_inertia[2])):
            n = getattr(beam, f"modes_{plane}")
            if n == 0:
                continue
            EI = getattr(beam, f"bending_stiffness_{plane}")
            rows = []
            for omega in speeds:
                spin = omega if b.name in spinning else 0.0
                props = BeamProperties(beam.length, EI, beam.mass_per_length, beam.tip_mass, j_tip, spin,
                                       beam.mode_hub_radius, in_plane=(plane == "y"))
                rows.append(beam_modes(props, n, beam.ritz_functions).frequencies / (2 * np.pi))
            rows = np.array(rows)
            for k in range(n):
                freqs[f"{b.name}.{plane}{k + 1}"] = rows[:, k]
                rotating[f"{b.name}.{plane}{k + 1}"] = b.name in spinning
    return CampbellDiagram(spec.name, speeds, freqs, rotating)
