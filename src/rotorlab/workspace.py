"""Per-use data of a model (Pinocchio's Model/Data split): parameter values, results to reuse, warm starts.

A :class:`~rotorlab.model.Model` is immutable: its CasADi graph and everything derived from the
graph alone (compiled native code, the symbolic linearization) never change once made, and are
shared by every Model object of the same description. What one *use* of a model changes lives in a
:class:`Workspace`: the numeric parameter values the model's methods default to, and what an
analysis computed at those values and may reuse (e.g. the hover trim and linear model of the
joint-position study). ``model.workspace`` is the model's own workspace; ``model.create_workspace``
makes an independent one (one per thread or per run), which ``simulate``, ``trim``, ``linearize`` and
``fly`` take as ``workspace=``: its parameter values are the defaults of the call, and ``trim``
warm-starts from the last trim of the same unknowns that converged in that workspace (a
continuation in airspeed converges in fewer iterations). ``rotorlab.load`` returns a new Model
object per call, so two callers never share a workspace.

Examples
--------
>>> import rotorlab
>>> a, b = rotorlab.load("free-rigid-body"), rotorlab.load("free-rigid-body")
>>> a.workspace.set_parameters({"mass": 3.0})
>>> float(a.parameters()[a.parameter_names.index("mass")]), float(b.parameters()[b.parameter_names.index("mass")])
(3.0, 2.0)
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Hashable, Mapping
from typing import Any

import numpy as np

from .errors import RotorlabError

__all__ = ["Workspace", "parameter_vector"]


def parameter_vector(model, p=None, workspace: Workspace | None = None) -> np.ndarray:
    """The parameters of a call taking ``p=`` and ``workspace=``: over ``workspace``'s values if
    given (checked to belong to ``model``), else over the model's own workspace."""
    return model.parameters(p) if workspace is None else workspace.parameter_vector(model, p)


class Workspace:
    """Mutable numeric state of one use of a model.

    Attributes
    ----------
    model : rotorlab.Model
        The model this workspace belongs to (checked by :meth:`check`).
    p : numpy.ndarray
        Parameter values [SI] the model's methods use when called without ``p``.
    """

    MAX_ENTRIES = 256        # reusable results kept (oldest dropped first)

    def __init__(self, model, params: Mapping[str, float] | np.ndarray | None = None):
        self.model = model
        self.p = np.array([p.value for p in model.spec.parameters], dtype=float)
        self._store: OrderedDict = OrderedDict()
        if params is not None:
            self.set_parameters(params)

    def __repr__(self) -> str:
        return f"Workspace({self.model.name!r}, {len(self._store)} stored results)"

    def set_parameters(self, params: Mapping[str, float] | np.ndarray) -> None:
        """Change parameter values (a mapping by name, or a full vector); checks the mass properties.

        Stored results computed at other parameter values stay keyed by those values."""
        self.p = self.model.parameters(params, defaults=self.p)

    def parameters(self) -> dict[str, float]:
        """The current parameter values by name."""
        return dict(zip(self.model.parameter_names, self.p.tolist()))

    def check(self, model) -> None:
        """Raise unless this workspace belongs to ``model`` (Pinocchio ``model.check(data)``)."""
        if model is not self.model:
            raise RotorlabError(f"this workspace belongs to another model object ({self.model.name!r}); "
                                f"make one with model.create_workspace()")

    def reuse(self, key: Hashable, make: Callable[[], Any]) -> Any:
        """The stored result under ``key``, computed by ``make()`` the first time (bounded, LRU)."""
        if key not in self._store:
            self.store(key, make())
        return self.stored(key)

    def parameter_vector(self, model, p=None) -> np.ndarray:
        """Parameter vector for a call on ``model`` with this workspace: ``p`` (None, a mapping by
        name over this workspace's values, or a full vector); checks the workspace belongs to it."""
        self.check(model)
        return model.parameters(p, defaults=self.p)

    def stored(self, key: Hashable, default: Any = None) -> Any:
        """The result stored under ``key`` (``default`` if none)."""
        if key in self._store:
            self._store.move_to_end(key)
            return self._store[key]
        return default

    def store(self, key: Hashable, value: Any) -> None:
        """Store ``value`` under ``key`` (replacing it; bounded, LRU)."""
        self._store[key] = value
        self._store.move_to_end(key)
        while len(self._store) > self.MAX_ENTRIES:
            self._store.popitem(last=False)

    def clear(self) -> None:
        """Forget the stored results (parameter values are kept)."""
        self._store.clear()
