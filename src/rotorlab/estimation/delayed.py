"""Delayed measurements in a filter's state: a buffer of past estimates, one per filter period.

A sensor with latency d filter periods delivers a reading of the state d periods ago. Each filter
carries its last ``depth`` = max d estimates after its own block of the carried state; a delayed
reading is compared with the buffered estimate of its sample time (Larsen et al.'s approach with
the transition over the delay taken as the identity, see :mod:`rotorlab.estimation.kalman`).
The closed loop sets the delays (in filter periods) before the filter's step function is built.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["DelayedMeasurements"]


class DelayedMeasurements:
    """Mixin of the filters: the sensors' delays, the buffer depth, and the buffer's algebra.

    The filter sets ``self.sensor_names`` and calls ``set_delays`` (all 0 by default)."""

    delays: list[int]

    def set_delays(self, delays: Sequence[int]) -> None:
        """Delays of the filter's sensors in filter periods (the closed loop sets them); rebuilds the step."""
        self.delays = [int(d) for d in delays]
        self._fn = None

    @property
    def depth(self) -> int:
        """Number of past estimates carried (the largest delay)."""
        return max(self.delays, default=0)

    def past_blocks(self, z, start: int, width: int) -> list:
        """The buffered estimates in the carried state z from index ``start``: [1 period ago, 2, ...]."""
        return [z[start + width * k: start + width * (k + 1)] for k in range(self.depth)]

    def at_sample(self, j: int, current, past: list):
        """The estimate at the sample time of sensor j's reading: the current one, or the buffered one."""
        d = self.delays[j]
        return current if d == 0 else past[d - 1]

    def rolled(self, current, past: list) -> list:
        """The buffer after this period: the newest estimate first, the oldest dropped."""
        return [current] + past[:-1] if self.depth else []
