"""Events of a simulation: a state crossing a threshold (ground contact, a flap stop), or any g(t, x) = 0.

An event fires where g changes sign between two accepted steps in the chosen ``direction``; its
time is the root of g along the step's continuous extension (Brent's method to a few ulps of t),
so it is located to the accuracy of the interpolant, not of the output grid. A ``terminal`` event
ends the run there; the state at the event is the last sample of the result.

Continuous extensions: DOP853's own 7th-order one (``method='dop853'``); for the fixed-step
schemes (``rk4``, ``rk8``, single runs and batches alike) the cubic Hermite interpolant of each
step through x_n, x_{n+1} and the slopes ẋ(t_n, x_n, u(t_n)), ẋ(t_{n+1}, x_{n+1}, u(t_{n+1}))
(E. Hairer, S. P. Nørsett, G. Wanner, *Solving ODEs I*, II.6: local error O(h⁴), as RK4's own;
exact for motions cubic in t, e.g. free fall).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError

__all__ = ["Event", "resolve_events", "locate_events", "crossing_steps", "step_events"]


@dataclass(frozen=True)
class Event:
    """g(t, x) = 0 with g = x[state] - value, or ``function(t, x)`` (x the full state vector).

    direction: +1 only rising crossings (g from < 0 to >= 0), -1 only falling, 0 both.
    terminal: stop the simulation at the first such crossing.

    Ground contact of a free body in NED axes (z down, ground at z = 0) is
    ``Event(state="base.z", value=0.0, direction=+1)``.
    """

    state: str | None = None
    value: float = 0.0
    function: Callable[[float, np.ndarray], float] | None = None
    direction: int = 0
    terminal: bool = True
    name: str | None = None

    def label(self) -> str:
        if self.name:
            return self.name
        if self.state is not None:
            return f"{self.state} = {self.value:g}"
        return getattr(self.function, "__name__", "event")


def resolve_events(model, events) -> list[tuple[str, Callable, int, bool]]:
    """(name, g(t, X) on arrays (n,), (n, nx) -> (n,), direction, terminal) of each event."""
    if events is None:
        return []
    if isinstance(events, Event):
        events = [events]
    out = []
    index = {n: k for k, n in enumerate(model.state_names)}
    for k, ev in enumerate(events):
        if not isinstance(ev, Event):
            raise SpecError(f"events[{k}]: expected a rotorlab.sim.Event, got {type(ev).__name__}")
        if ev.direction not in (-1, 0, 1):
            raise SpecError(f"events[{k}].direction must be -1, 0 or +1, got {ev.direction!r}")
        if (ev.state is None) == (ev.function is None):
            raise SpecError(f"events[{k}]: give exactly one of state= or function=")
        if ev.state is not None:
            if ev.state not in index:
                raise SpecError(f"events[{k}].state: unknown state {ev.state!r} (states: {', '.join(model.state_names)})")
            i, v = index[ev.state], float(ev.value)

            def g(t, X, i=i, v=v):
                return X[:, i] - v
        else:
            fn = ev.function

            def g(t, X, fn=fn):
                return np.array([float(fn(float(tk), xk)) for tk, xk in zip(np.atleast_1d(t), X)])
        out.append((ev.label(), g, int(ev.direction), bool(ev.terminal)))
    return out


def _crossed(ga: np.ndarray, gb: np.ndarray, direction: int) -> np.ndarray:
    up = (ga < 0) & (gb >= 0)
    down = (ga > 0) & (gb <= 0)
    return up if direction > 0 else down if direction < 0 else up | down


def crossing_steps(resolved, t_old, t_new, y_old, y_new) -> np.ndarray:
    """(n_steps,) True where some event's g changes sign in the chosen direction over the step."""
    hit = np.zeros(len(t_old), dtype=bool)
    for _name, g, direction, _terminal in resolved:
        hit |= _crossed(g(t_old, y_old), g(t_new, y_new), direction)
    return hit


def step_events(model, resolved, t_old, t_new, y_old, y_new, schedule, pvec):
    """Crossings in fixed steps (arrays over steps), located on each step's cubic Hermite interpolant:
    (the :func:`locate_events` records, interpolate(k, t)). The slopes are evaluated only for steps
    with a crossing (the CasADi VM: the same numbers for a single run and a vehicle of a batch)."""
    xdot = model.functions["xdot"]
    slopes: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def interpolate(k, t):
        if k not in slopes:
            u = schedule(np.array([t_old[k], t_new[k]]))
            slopes[k] = tuple(np.asarray(xdot(tk, yk, uk, pvec)).reshape(-1)
                              for tk, yk, uk in ((t_old[k], y_old[k], u[0]), (t_new[k], y_new[k], u[1])))
        fa, fb = slopes[k]
        h = t_new[k] - t_old[k]
        s = (float(t) - t_old[k]) / h
        s2, s3 = s * s, s * s * s
        return ((2 * s3 - 3 * s2 + 1) * y_old[k] + (s3 - 2 * s2 + s) * h * fa
                + (3 * s2 - 2 * s3) * y_new[k] + (s3 - s2) * h * fb)

    return locate_events(resolved, t_old, t_new, y_old, y_new, interpolate), interpolate


def locate_events(resolved, t_old, t_new, y_old, y_new, interpolate) -> list[tuple[float, int, str, bool]]:
    """Every crossing in the accepted steps (arrays over steps), as (time, step index, name, terminal),
    sorted by time. ``interpolate(k, t)`` is the state at time t inside step k."""
    from scipy.optimize import brentq
    found = []
    for name, g, direction, terminal in resolved:
        ga, gb = g(t_old, y_old), g(t_new, y_new)
        for k in np.flatnonzero(_crossed(ga, gb, direction)):
            def gk(t, k=k, g=g):
                return float(g(np.array([t]), interpolate(k, t)[None, :])[0])
            a, b = float(t_old[k]), float(t_new[k])
            if gb[k] == 0:
                te = b
            else:
                te = brentq(gk, a, b, xtol=4 * np.finfo(float).eps * max(1.0, abs(b)), rtol=4 * np.finfo(float).eps)
            found.append((te, int(k), name, terminal))
    found.sort()
    return found
