"""Floquet analysis of the XSF at hover (seed 002): the coupled modes of the flexible vehicle and
of its rigid twin; the numbers of docs/xsf-flexible-quadrotor.md ("The vehicle's modes").

Run: ``python examples/xsf_floquet.py [N_STEPS]`` (about 2 min with the CasADi VM on a loaded
2-core machine). All four rotors turn at 1566 rad/s (1-2 one way, 3-4 the other, azimuths 0), so
every rotor azimuth returns after T = 2π/Ω = 4.01 ms: that is the period of the blade-coordinate
equations (after π/Ω each rotor's blades have only swapped places). The elastic coordinates start
on their periodic (loaded) orbit, found by Newton steps with the monodromy; the rigid body is
not trimmed (no controller; thrust at 1566 rad/s is the preset's hover value), so its positions are
left out of the periodicity check.
"""

from __future__ import annotations

import math
import sys

import numpy as np

import rotorlab
from rotorlab.analysis.periodic import floquet

OMEGA = 1566.0
PERIOD = 2 * math.pi / OMEGA


def categories(names) -> dict[str, list[int]]:
    """Reduced states grouped by what they describe."""
    groups = {"rigid body": [], "arm bending z": [], "arm bending y": [], "blade flap 1": [], "blade flap 2": []}
    for i, s in enumerate(names):
        if s.startswith("base."):
            groups["rigid body"].append(i)
        elif s.startswith("arm"):
            groups["arm bending z" if ".z1" in s else "arm bending y"].append(i)
        else:
            groups["blade flap 1" if ".z1" in s else "blade flap 2"].append(i)
    return {k: v for k, v in groups.items() if v}


def periodic_start(model, n_steps: int):
    """Floquet at the default hover state with the elastic states moved onto their periodic orbit."""
    x = model.default_state()
    u = model.inputs()
    r = floquet(model, x, u, PERIOD, n_steps=n_steps, allow_non_periodic=True)
    names = list(r.state_names)
    elastic = [i for i, s in enumerate(names) if not s.startswith("base.")]
    full = [model.state_names.index(names[i]) for i in elastic]
    for _ in range(2 if elastic else 0):
        d = np.linalg.solve(r.monodromy[np.ix_(elastic, elastic)] - np.eye(len(elastic)),
                            -(r.x_final[full] - r.x0[full]))
        x = r.x0.copy()
        x[full] += d
        r = floquet(model, x, u, PERIOD, n_steps=n_steps, allow_non_periodic=True)
    return floquet(model, r.x0, u, PERIOD, n_steps=n_steps, allow_non_periodic=True, keep_transitions=True)


def modes(model, n_steps: int) -> list[dict]:
    r = periodic_start(model, n_steps)
    names = list(r.state_names)
    groups = categories(names)
    non_rotating = [s for s in r.full_state_names if s.startswith(("base.w", "base.v", "arm"))]
    rotating = [s for s in r.full_state_names if s.startswith("rotor")]
    lam, vecs, f_fixed = r.unfolded_frequencies(non_rotating)
    f_rot = r.unfolded_frequencies(rotating)[2] if rotating else f_fixed
    m_s = np.asarray(model.functions["reduced"](0.0, r.x0, model.inputs(), model.parameters())[0])
    v_names = model.state_names[model.nq:]
    weight = np.zeros(len(names))            # kinetic-energy share: |v_j|^2 M_jj on the velocity coordinates
    for j, s in enumerate(v_names):
        weight[names.index(s)] = m_s[j, j]
    rows = []
    for k in range(len(lam)):
        a = weight * np.abs(vecs[:, k]) ** 2
        if not a.sum() > 0:                  # a pure displacement (a neutral position or heading mode)
            a = np.abs(vecs[:, k]) ** 2
        share = {g: float(np.sum(a[idx])) / float(np.sum(a)) for g, idx in groups.items()}
        kind = max(share, key=share.get)
        w = f_rot[k] if kind.startswith("blade") else f_fixed[k]
        if w < 0 or (w == 0 and lam[k].imag < 0):
            continue                                        # one of each conjugate pair
        rows.append({"kind": kind, "share": share[kind], "sigma": lam[k].real, "principal_hz": lam[k].imag / (2 * math.pi),
                     "hz": w / (2 * math.pi), "zeta": -lam[k].real / float(np.hypot(lam[k].real, w)) if w else float("nan"),
                     "mu": abs(np.exp(lam[k] * PERIOD))})
    print(f"{model.name}: {r.message}; elastic periodicity defect "
          f"{max((abs(r.x_final[i] - r.x0[i]) for i, s in enumerate(r.full_state_names) if s.startswith(('arm', 'rotor'))), default=0.0):.1e}")
    return sorted(rows, key=lambda row: (row["kind"], -row["hz"], row["sigma"]))


def main(n_steps: int = 200) -> None:
    for name in sys.argv[2:] or ("xsf-rigid-quadrotor", "xsf-flexible-quadrotor"):
        model = rotorlab.load(name)
        print(f"{'mode':16s} {'KE share':>5s} {'Re λ [1/s]':>11s} {'principal [Hz]':>14s} {'unfolded [Hz]':>13s} {'ζ':>7s}")
        for row in modes(model, n_steps):
            print(f"{row['kind']:16s} {row['share']:5.2f} {row['sigma']:11.3f} {row['principal_hz']:14.3f} "
                  f"{row['hz']:13.3f} {row['zeta']:7.4f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
