"""Euler-Bernoulli beam modes by Rayleigh-Ritz against the classical frequency equations.

Reference data (tests/validation/data/, provenance in their first lines): the roots β_n L of the
clamped-free frequency equation 1 + cos βL cosh βL = 0, of the cantilever with a tip point mass,
and the Southwell coefficients of a uniform rotating cantilever (flapwise).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.polynomial import legendre
from scipy.optimize import brentq

from rotorlab.errors import BuildError
from rotorlab.mbd.beam_modes import BeamProperties, beam_modes

DATA = Path(__file__).parent / "data"


def _csv(name: str) -> pd.DataFrame:
    return pd.read_csv(DATA / name, comment="#")


def test_clamped_free_roots_match_the_frequency_equation():
    """Six modes from 20 Ritz functions: β_n L to 1e-6 relative (measured <= 1e-10)."""
    ref = _csv("cantilever_betaL.csv")
    beam = BeamProperties(length=0.7, bending_stiffness=3.2, mass_per_length=0.25)
    modes = beam_modes(beam, len(ref), 20)
    np.testing.assert_allclose(modes.beta_l, ref["betaL"].to_numpy(), rtol=1e-6)
    # ω = (βL)² sqrt(EI/(μL⁴)) in rad/s
    np.testing.assert_allclose(modes.frequencies, ref["betaL_squared"].to_numpy() * np.sqrt(3.2 / (0.25 * 0.7 ** 4)),
                               rtol=2e-6)


@pytest.mark.parametrize("row", range(10))
def test_tip_mass_roots_match_the_frequency_equation(row):
    """First three roots for tip-mass ratios μ = M/(mL) from 0 to 100 (16 Ritz functions)."""
    ref = _csv("cantilever_tipmass_betaL.csv").iloc[row]
    L, mu_l = 0.34, 0.09
    beam = BeamProperties(L, 1.7, mu_l, tip_mass=ref["mu_tip_mass_ratio"] * mu_l * L)
    modes = beam_modes(beam, 3, 16)
    np.testing.assert_allclose(modes.beta_l, ref[["beta1L", "beta2L", "beta3L"]].to_numpy(float), rtol=1e-6)


def test_tip_rotary_inertia_matches_its_frequency_equation():
    """A tip body with mass M and rotary inertia J: roots of the determinant of the clamped-free
    boundary conditions (from the variation of the Rayleigh quotient), solved here
    independently by bisection (Blevins 1979, Table 8-1's derivation with both tip terms). The beam
    is not of unit length (M/(μL) = 0.5, J/(μL³) = 0.05), so that the powers of L in the tip terms count."""
    L, EI, mu = 0.6, 1.3, 0.8
    M, J = 0.5 * mu * L, 0.05 * mu * L ** 3

    def det(b):
        # w = A(cosh − cos) + B(sinh − sin); natural conditions at x = L: EI w'' = J ω² w', EI w''' = −M ω² w
        ch, sh, c, s = np.cosh(b), np.sinh(b), np.cos(b), np.sin(b)
        beta = b / L                                 # w(x) in β x
        w2 = b ** 4 * EI / (mu * L ** 4)             # ω²
        W = np.array([ch - c, sh - s])               # w(L)
        W1 = beta * np.array([sh + s, ch - c])       # w'(L)
        W2 = beta ** 2 * np.array([ch + c, sh + s])  # w''(L)
        W3 = beta ** 3 * np.array([sh - s, ch + c])  # w'''(L)
        a = EI * W2 - J * w2 * W1
        d = EI * W3 + M * w2 * W
        return a[0] * d[1] - a[1] * d[0]

    grid = np.linspace(0.3, 8.5, 4000)
    vals = [det(b) for b in grid]
    roots = [brentq(det, grid[i], grid[i + 1], xtol=1e-14) for i in range(len(grid) - 1)
             if np.sign(vals[i]) != np.sign(vals[i + 1])][:3]
    modes = beam_modes(BeamProperties(L, EI, mu, tip_mass=M, tip_inertia=J), 3, 20)
    np.testing.assert_allclose(modes.beta_l, roots, rtol=1e-6)


def test_frequencies_converge_from_above_with_the_number_of_functions():
    """Rayleigh-Ritz is an upper bound that decreases monotonically; mode 3 converges spectrally
    (error below 1e-3, 1e-6, 1e-9 with 6, 8, 10 functions; measured 1.5e-4, 5.5e-7, 7.8e-10)."""
    exact = _csv("cantilever_betaL.csv")["betaL"].to_numpy()[:3]
    beam = BeamProperties(1.0, 1.0, 1.0)
    errors = []
    previous = np.full(3, np.inf)
    for n in (4, 6, 8, 10):
        b = beam_modes(beam, 3, n).beta_l
        assert np.all(b >= exact * (1 - 1e-12)) and np.all(b <= previous)
        previous = b
        errors.append(b[2] / exact[2] - 1)
    assert errors[1] < 1e-3 and errors[2] < 1e-6 and errors[3] < 1e-9


@pytest.mark.parametrize("hub", [0.0, 0.15])
def test_rotating_beam_matches_southwell_coefficients_at_low_speed(hub):
    """ω² ≈ ω0² + (K0 + δ K1) Ω² as Ω → 0 (flapwise); Ω = 0.1 sqrt(EI/(μL⁴)), 16 functions:
    the slope (ω² − ω0²)/Ω² matches the four coefficients to 1e-3 relative (the file's tolerance)."""
    ref = _csv("southwell_coefficients_uniform_cantilever.csv")
    L, EI, mu = 0.12, 0.4, 0.05
    scale = np.sqrt(EI / (mu * L ** 4))
    omega = 0.1 * scale
    w0 = beam_modes(BeamProperties(L, EI, mu), 4, 16).frequencies
    w = beam_modes(BeamProperties(L, EI, mu, spin_rate=omega, hub_radius=hub * L), 4, 16).frequencies
    slope = (w ** 2 - w0 ** 2) / omega ** 2
    np.testing.assert_allclose(slope, ref["K0_zero_hub"] + hub * ref["K1_per_delta"], rtol=1e-3)


def test_in_plane_bending_softens_by_omega_squared():
    """Lagwise, the centrifugal term −Ω² ∫μw² lowers ω² by Ω² exactly: ω_lag² = ω_flap² − Ω²."""
    beam = dict(length=1.0, bending_stiffness=1.0, mass_per_length=1.0, spin_rate=2.0, hub_radius=0.1)
    flap = beam_modes(BeamProperties(**beam), 3).frequencies
    lag = beam_modes(BeamProperties(**beam, in_plane=True), 3).frequencies
    np.testing.assert_allclose(lag ** 2, flap ** 2 - 4.0, rtol=1e-10)


def test_shapes_are_clamped_and_tip_normalized():
    """φ(0) = φ'(0) = 0, φ(L) = 1, and the modes are orthogonal in the beam's mass (Gauss rule)."""
    L, mu, M = 0.5, 0.2, 0.03
    modes = beam_modes(BeamProperties(L, 2.0, mu, tip_mass=M), 3)
    np.testing.assert_allclose(modes.shape(0.0), 0.0, atol=1e-14)
    np.testing.assert_allclose(modes.slope(0.0), 0.0, atol=1e-12)
    np.testing.assert_allclose(modes.shape(L), 1.0, rtol=1e-12)
    s, w = legendre.leggauss(30)
    x, wx = 0.5 * L * (s + 1), 0.5 * L * w
    phi = modes.shape(x)
    mass = (phi.T * (mu * wx)) @ phi + M * np.outer(modes.shape(L), modes.shape(L))
    off = mass - np.diag(np.diag(mass))
    assert np.max(np.abs(off)) < 1e-10 * np.max(np.diag(mass))
    # and the stiffness Rayleigh quotient of each mode is its ω²
    c = modes.curvature(x)
    np.testing.assert_allclose(np.diag((c.T * (2.0 * wx)) @ c) / np.diag(mass), modes.frequencies ** 2, rtol=1e-10)


@pytest.mark.parametrize("field,value", [("length", 0.0), ("bending_stiffness", -1.0), ("mass_per_length", 0.0),
                                          ("tip_mass", -0.1)])
def test_bad_beam_data_is_an_error_naming_the_field(field, value):
    kwargs = dict(length=1.0, bending_stiffness=1.0, mass_per_length=1.0)
    kwargs[field] = value
    with pytest.raises(BuildError, match=field):
        BeamProperties(**kwargs)


def test_zero_modes_and_too_few_functions_are_errors():
    with pytest.raises(BuildError, match="number of modes must be an integer >= 1, got 0"):
        beam_modes(BeamProperties(1.0, 1.0, 1.0), 0)
    with pytest.raises(BuildError, match="4 Ritz functions cannot give 5 modes"):
        beam_modes(BeamProperties(1.0, 1.0, 1.0), 5, 4)
