"""Fixed-step RK4 between control ticks, with the attitude kept on the unit sphere.

The closed loop holds its inputs (thrust, deflections, turbulence) over one
control tick and integrates the 14-state model ``x = [m, r_I, v_I, q_B^I, w_B]``
across it with classical fourth-order Runge-Kutta in equal substeps no longer
than ``max_substep_s``. After every substep the quaternion is divided by its
norm: RK4 does not conserve ``|q| = 1``, and the projection keeps the attitude a
rotation to rounding error (the drift it removes is of the order of the RK4
local error, far below anything the dynamics resolve).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..dynamics.layout import QUATERNION

Rate = Callable[[float, np.ndarray], np.ndarray]


def substep_count(duration_s: float, max_substep_s: float) -> int:
    """Number of equal RK4 substeps covering ``duration_s`` with none longer than ``max_substep_s``."""
    return max(1, math.ceil(duration_s / max_substep_s - 1e-9))


def normalise_attitude(x: np.ndarray) -> np.ndarray:
    """The state with its quaternion divided by its norm (in place; returned)."""
    q = x[QUATERNION]
    x[QUATERNION] = q / math.sqrt(float(q @ q))
    return x


def rk4(rate: Rate, t0_s: float, x0: np.ndarray, duration_s: float, max_substep_s: float) -> np.ndarray:
    """Integrate ``dx/dt = rate(t, x)`` over ``duration_s`` with fixed RK4 substeps.

    Parameters
    ----------
    rate : callable
        ``rate(t, x) -> dx/dt`` (inputs held by the caller).
    t0_s : float
        Start time [s].
    x0 : ndarray, shape (14,)
        State at ``t0_s`` (not modified).
    duration_s : float
        Length of the integration [s], > 0.
    max_substep_s : float
        Longest substep [s].

    Returns
    -------
    ndarray, shape (14,)
        State at ``t0_s + duration_s``, unit quaternion.
    """
    steps = substep_count(duration_s, max_substep_s)
    h = duration_s / steps
    x = np.array(x0, dtype=float)
    t = t0_s
    for _ in range(steps):
        k1 = rate(t, x)
        k2 = rate(t + h / 2, x + (h / 2) * k1)
        k3 = rate(t + h / 2, x + (h / 2) * k2)
        k4 = rate(t + h, x + h * k3)
        x = normalise_attitude(x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
        t += h
    return x
