"""Events that end a flight, located inside the control tick where they occur.

A flight ends on the first of

* **touchdown**: the altitude reaches ``touchdown_altitude_m`` (a landing, to be
  judged by the summary);
* **dry mass**: the mass reaches m_dry (failure: the propellant is gone);
* **tilt**: the body axis x_B is more than ``max_tilt_deg`` from the vertical
  (failure: loss of attitude);
* **time limit**: ``max_flight_time_s`` of control.toml (failure).

Each of the first three is a crossing ``g(x) = 0`` of an event function that is
negative during normal flight. When a tick ends with ``g >= 0``, the crossing
time is found by Brent's method on ``tau -> g(x(t0 + tau))``, where ``x(t0 +
tau)`` is the simulator's own RK4 integration from the start of the tick with
the tick's held inputs; the final state is that integration at the root, so it
lies on the event (altitude 0 to the root tolerance) and on the same discrete
dynamics as the rest of the flight, not on the next tick.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import brentq

from ..dynamics.layout import ALTITUDE, MASS, QUATERNION

#: Tolerance of the located event time [s].
EVENT_TIME_TOLERANCE_S = 1e-9


class Ending(enum.Enum):
    """How a flight ended."""

    TOUCHDOWN = "touchdown"
    DRY_MASS = "dry-mass"
    TILT = "tilt"
    TIME_LIMIT = "time-limit"


def tilt_rad(x: np.ndarray) -> float:
    """Angle between the body axis x_B and the local vertical x_I [rad], in [0, pi].

    ``cos(tilt)`` is the (1, 1) element of R_B^I, ``q4^2 + q1^2 - q2^2 - q3^2``
    for a unit quaternion.
    """
    q1, q2, q3, q4 = x[QUATERNION]
    return math.acos(min(1.0, max(-1.0, q4 * q4 + q1 * q1 - q2 * q2 - q3 * q3)))


@dataclass(frozen=True)
class EventMonitor:
    """Event functions of a flight.

    Parameters
    ----------
    touchdown_altitude_m : float
        Altitude of the touchdown event [m].
    dry_mass_kg : float
        m_dry [kg].
    max_tilt_rad : float
        Tilt failure limit [rad].
    """

    touchdown_altitude_m: float
    dry_mass_kg: float
    max_tilt_rad: float

    def functions(self) -> dict[Ending, Callable[[np.ndarray], float]]:
        """Event functions ``g(x)``, negative in normal flight, by ending."""
        return {
            Ending.TOUCHDOWN: lambda x: self.touchdown_altitude_m - float(x[ALTITUDE]),
            Ending.DRY_MASS: lambda x: self.dry_mass_kg - float(x[MASS]),
            Ending.TILT: lambda x: tilt_rad(x) - self.max_tilt_rad,
        }

    def triggered(self, x: np.ndarray) -> list[Ending]:
        """Endings whose event function is >= 0 at ``x``."""
        return [ending for ending, g in self.functions().items() if g(x) >= 0.0]

    def locate(
        self, x0: np.ndarray, x1: np.ndarray, duration_s: float, propagate: Callable[[float], np.ndarray]
    ) -> tuple[Ending, float, np.ndarray] | None:
        """Earliest event crossed during a tick, its time and the state there.

        Parameters
        ----------
        x0, x1 : ndarray, shape (14,)
            States at the start and the end of the tick.
        duration_s : float
            Length of the tick [s].
        propagate : callable
            ``propagate(tau) -> x(t0 + tau)`` for ``0 < tau <= duration_s``:
            the simulator's integration from ``x0`` with the tick's inputs.

        Returns
        -------
        (Ending, float, ndarray) or None
            The ending, the time from the start of the tick [s] and the state
            at the event; ``None`` when no event function reached 0 at ``x1``.
            An event already met at ``x0`` is located at ``tau = 0``.
        """
        found = []
        for ending, g in self.functions().items():
            if g(x1) < 0.0:
                continue
            if g(x0) >= 0.0:
                found.append((0.0, ending))
                continue
            tau = brentq(lambda s: g(propagate(s)), 0.0, duration_s, xtol=EVENT_TIME_TOLERANCE_S)
            found.append((tau, ending))
        if not found:
            return None
        tau, ending = min(found, key=lambda item: item[0])
        state = np.array(x0, dtype=float) if tau == 0.0 else propagate(tau)
        return ending, tau, state
