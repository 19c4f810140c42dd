"""Guidance in the loop: re-solved every 1/f_gui seconds, looked up at every tick.

The simulator calls the guidance at t = 0 and then every ``period_s`` (paper:
f_gui = 0.1 Hz, every 10 s) from the current state, as the "D&L Guidance"
block of the paper's Figure 5 does; between calls the reference is the last
returned solution. As in the paper, that solution is an on-line look-up
table of T_ref, theta_ref and psi_ref (and here the reference position and
velocity) at its nodes, linearly interpolated at the control rate and held
beyond its ends (:class:`ReferenceTrack`). Simulated time stands still during
a call (the solve is taken as instantaneous, as in the paper's simulator);
its wall time is recorded.

The guidance never raises in flight: a failed call returns the previous valid
reference marked ``stale`` with the reason (:meth:`rlvdesign.guidance.guidance.Guidance.update`).
The schedule flies that reference and counts the call as a failure; so is a
first call with nothing valid to fall back on, which the simulator must then
fly as returned.
"""

from __future__ import annotations

import math
import time
from bisect import bisect_right
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..dynamics.layout import POSITION, VELOCITY


class GuidanceSolution(Protocol):
    """What the schedule reads from a guidance result."""

    stale: bool
    feasible: bool
    failure: str
    wall_time_s: float

    @property
    def final_time_s(self) -> float: ...

    @property
    def final_mass_kg(self) -> float: ...

    @property
    def iterations(self) -> int: ...

    @property
    def times_s(self) -> np.ndarray: ...

    def reference(self, t): ...


class ReferenceTrack:
    """Look-up table of a guidance solution, interpolated linearly in time.

    Built once per solution from its nodes (``times_s``) with the solution's
    own :meth:`reference` there: columns T_ref = ||T_ref,B|| [N], theta_ref,
    psi_ref [rad], reference position [m] and velocity [m/s] (inertial).

    Parameters
    ----------
    solution : GuidanceSolution
        Must also expose ``times_s``, the node times [s].
    """

    #: Column layout of :meth:`at`.
    THRUST, THETA, PSI = 0, 1, 2
    POSITION, VELOCITY = slice(3, 6), slice(6, 9)

    def __init__(self, solution: GuidanceSolution):
        times = np.asarray(solution.times_s, dtype=float)
        nodes = solution.reference(times)
        self._times = times.tolist()
        self._table = np.column_stack(
            [nodes.thrust_n, nodes.theta_rad, nodes.psi_rad, nodes.state[:, POSITION], nodes.state[:, VELOCITY]]
        )

    def at(self, time_s: float) -> np.ndarray:
        """Row [T_ref, theta_ref, psi_ref, r_ref (3), v_ref (3)] at ``time_s`` (held beyond the ends)."""
        times = self._times
        if time_s <= times[0]:
            return self._table[0].copy()
        if time_s >= times[-1]:
            return self._table[-1].copy()
        i = bisect_right(times, time_s) - 1
        weight = (time_s - times[i]) / (times[i + 1] - times[i])
        return (1.0 - weight) * self._table[i] + weight * self._table[i + 1]


class ClosedLoopGuidance(Protocol):
    """A guidance that can be called from any state in flight and never raises."""

    def update(self, time_s: float, state: np.ndarray) -> GuidanceSolution: ...


@dataclass(frozen=True)
class GuidanceCall:
    """Record of one guidance call.

    Attributes
    ----------
    time_s : float
        Flight time of the call [s].
    failed : bool
        The call did not produce a new valid reference.
    reason : str
        Why it failed (empty when it did not).
    iterations : int
        SCvx iterations of the returned solution.
    final_time_s : float
        Touchdown time of the reference flown after the call [s].
    final_mass_kg : float
        Final mass of that reference [kg].
    wall_time_s : float
        Wall time of the call [s].
    """

    time_s: float
    failed: bool
    reason: str
    iterations: int
    final_time_s: float
    final_mass_kg: float
    wall_time_s: float


class GuidanceSchedule:
    """Calls a closed-loop guidance at a fixed period and serves its reference.

    Parameters
    ----------
    guidance : ClosedLoopGuidance
        ``update(t, x)``: never raises, returns the reference to fly.
    period_s : float
        1 / f_gui [s].
    last_call_time_to_go_s : float, optional
        No call is made once the reference flown has less time to go than
        this [s]: the terminal seconds are flown on the last reference rather
        than re-solved over a horizon of a few nodes' worth of seconds.
    """

    def __init__(self, guidance: ClosedLoopGuidance, period_s: float, last_call_time_to_go_s: float = 0.0):
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise ValueError(f"period_s must be positive and finite, got {period_s!r}")
        self.guidance = guidance
        self.period_s = float(period_s)
        self.last_call_time_to_go_s = float(last_call_time_to_go_s)
        self.calls: list[GuidanceCall] = []
        self.solution: GuidanceSolution | None = None
        self.track: ReferenceTrack | None = None
        self.wall_time_s = 0.0

    @property
    def failures(self) -> int:
        """Calls that did not produce a new valid reference."""
        return sum(call.failed for call in self.calls)

    def due(self, time_s: float) -> bool:
        """Whether a call is due at ``time_s`` (the first tick, then every period
        until the terminal time to go)."""
        if not self.calls:
            return True
        if self.solution.final_time_s - time_s < self.last_call_time_to_go_s:
            return False
        return time_s >= self.calls[0].time_s + len(self.calls) * self.period_s - 1e-9

    def update(self, time_s: float, state: np.ndarray) -> ReferenceTrack:
        """Call the guidance if a call is due; return the look-up table of the solution to fly."""
        if self.due(time_s):
            start = time.perf_counter()
            solution = self.guidance.update(time_s, np.array(state, dtype=float))
            elapsed = time.perf_counter() - start
            self.wall_time_s += elapsed
            failed = bool(solution.stale or not solution.feasible)
            self.calls.append(
                GuidanceCall(
                    time_s=float(time_s),
                    failed=failed,
                    reason=solution.failure if failed else "",
                    iterations=int(solution.iterations),
                    final_time_s=float(solution.final_time_s),
                    final_mass_kg=float(solution.final_mass_kg),
                    wall_time_s=elapsed,
                )
            )
            if solution is not self.solution:
                self.solution = solution
                self.track = ReferenceTrack(solution)
        return self.track
