"""Floquet analysis of a flexible body on a spinning hub (the method used for the XSF's coupled
modes in docs/xsf-flexible-quadrotor.md).

A blade clamped on a hub driven at constant Ω has time-invariant equations in its own (rotating)
coordinates, so over one revolution T = 2π/Ω its Floquet multipliers must be exp(λ T) with λ the
roots of the blade's own m λ² + c λ + k = 0: m, c, k are read off the engine's reduced force
function by finite differences (independent of the monodromy integration), and k/m is the
rotating-beam (centrifugally stiffened) flap frequency of the basis mode."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis.periodic import floquet
from rotorlab.errors import OperatingPointError, SpecError
from rotorlab.mbd.beam_modes import BeamProperties, beam_modes

OMEGA, HUB_RADIUS, ZETA = 1500.0, 0.02, 0.05
BLADE = {"length": 0.12, "mass_per_length": 0.05, "bending_stiffness_z": 0.4, "modes_z": 1,
         "mode_spin_rate": OMEGA, "mode_hub_radius": HUB_RADIUS, "damping": {"type": "modal", "ratio": ZETA}}


@pytest.fixture(scope="module")
def spinning_blade():
    from test_flexible_body import _spinning_blade_spec  # the same rig, with the rotating modes and damping
    return rotorlab.build_model(_spinning_blade_spec(OMEGA, HUB_RADIUS, **BLADE))


def _modal_coefficients(model) -> tuple[float, float, float]:
    """m, c, k of the flap mode: m from the reduced mass matrix, k = -∂f/∂q and c = -∂f/∂q̇ by
    central differences of the reduced generalized force at the undeflected blade."""
    iq, iv = model.state_names.index("blade.z1"), model.state_names.index("blade.z1_rate")

    def force(i, d):
        x = model.default_state()
        x[i] = d
        m_s, f_s = model.functions["reduced"](0, x, model.inputs(), model.parameters())
        return float(m_s[0, 0]), float(f_s[0])
    h = 1e-7
    m = force(iq, 0.0)[0]
    k = -(force(iq, h)[1] - force(iq, -h)[1]) / (2 * h)
    c = -(force(iv, h)[1] - force(iv, -h)[1]) / (2 * h)
    return m, c, k


def test_floquet_multipliers_of_a_spinning_blade_are_its_rotating_frame_eigenvalues(spinning_blade):
    """μ = exp(λ T) over one revolution, with RK4's fourth-order convergence (200 steps: ω h = 0.037,
    phase error per step (ω h)⁵/120 = 6e-10, 1.2e-7 over the period; 16 times less at 400 steps);
    |μ| = exp(-ζ ω T) gives the damping, and the principal exponent plus one 1/rev unfolds to the
    rotating-beam frequency (which lies above Ω here, so the principal value alone aliases)."""
    model = spinning_blade
    period = 2 * math.pi / OMEGA
    m, c, k = _modal_coefficients(model)
    lam = np.roots([m, c, k])
    omega_n = math.sqrt(k / m)
    rotating = beam_modes(BeamProperties(length=0.12, bending_stiffness=0.4, mass_per_length=0.05,
                                         hub_radius=HUB_RADIUS, spin_rate=OMEGA), 1, 16).frequencies[0]
    assert omega_n == pytest.approx(rotating, rel=1e-6)          # the centrifugally stiffened frequency
    assert c / (2 * m * omega_n) == pytest.approx(ZETA, rel=1e-6)  # modal damping ratio
    expected = np.sort_complex(np.exp(lam * period))
    errors = []
    for n in (200, 400):
        r = floquet(model, model.default_state(), None, period, n_steps=n, keep_transitions=True)
        assert r.periodicity_defect < 1e-12 and r.state_names == ("blade.z1", "blade.z1_rate")
        errors.append(np.max(np.abs(np.sort_complex(r.multipliers) - expected)))
    assert errors[0] < 3e-7 and errors[1] < 2e-8
    assert 12 < errors[0] / errors[1] < 20                          # order 4
    assert np.all(np.abs(r.exponents.real + ZETA * omega_n) < 1e-5 * omega_n)
    w = np.max(r.exponents.imag)
    assert abs(w) < OMEGA / 2 and w + OMEGA == pytest.approx(omega_n * math.sqrt(1 - ZETA ** 2), rel=1e-6)
    # the dominant harmonic of the periodic part in the blade's own coordinate is 1/rev: unfolded,
    # the frequency is the damped rotating-frame one
    _lam, _vecs, freq = r.unfolded_frequencies(["blade.z1"])
    np.testing.assert_allclose(np.sort(np.abs(freq)), omega_n * math.sqrt(1 - ZETA ** 2), rtol=1e-6)


def test_unfolding_needs_the_transitions_and_known_states(spinning_blade):
    model = spinning_blade
    period = 2 * math.pi / OMEGA
    plain = floquet(model, model.default_state(), None, period, n_steps=20)
    with pytest.raises(OperatingPointError, match="keep_transitions=True"):
        plain.unfolded_frequencies(["blade.z1"])
    kept = floquet(model, model.default_state(), None, period, n_steps=20, keep_transitions=True)
    with pytest.raises(SpecError, match="blade.z9"):
        kept.unfolded_frequencies(["blade.z9"])
