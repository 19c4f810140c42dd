"""Initial references for the SCvx iteration.

* :func:`straight_line`: the paper's eq. (20), a linear interpolation of the
  states between the current state and the target, the thrust matching
  gravity along the body axis (``u = m g0 e1``), upright attitude where the
  current attitude is free;
* :func:`time_shifted`: the previous solution, resampled on K nodes from the
  current time to its final time, its first node replaced by the measured
  state (the warm start of a closed-loop call).
"""

from __future__ import annotations

import numpy as np

from ..dynamics.layout import MASS, QUATERNION
from ..environment.gravity import STANDARD_GRAVITY_M_S2
from .landing import LandingProblem
from .problem import Trajectory


def _normalise_quaternions(states: np.ndarray) -> np.ndarray:
    states = states.copy()
    q = states[:, QUATERNION]
    states[:, QUATERNION] = q / np.linalg.norm(q, axis=1, keepdims=True)
    return states


def straight_line(problem: LandingProblem, nodes: int, time_of_flight_s: float, final_mass_kg: float) -> Trajectory:
    """Paper eq. (20): straight-line states, thrust balancing gravity.

    Parameters
    ----------
    problem : LandingProblem
        Supplies the current state and the target.
    nodes : int
        K.
    time_of_flight_s : float
        t_f^0 [s].
    final_mass_kg : float
        Mass of the guess at the last node [kg] (the target leaves it free).

    Returns
    -------
    Trajectory
    """
    start = problem.initial_state.copy()
    if not problem.boundary.attitude_fixed:
        start[QUATERNION] = problem.final_state[QUATERNION]
    end = problem.final_state.copy()
    end[MASS] = final_mass_kg
    s = np.linspace(0.0, 1.0, nodes)[:, None]
    states = _normalise_quaternions((1.0 - s) * start + s * end)
    controls = np.zeros((nodes, 3))
    controls[:, 0] = states[:, MASS] * STANDARD_GRAVITY_M_S2
    return Trajectory(states, controls, time_of_flight_s)


def time_shifted(
    times_s: np.ndarray, states: np.ndarray, controls: np.ndarray, current_time_s: float, current_state: np.ndarray, nodes: int
) -> Trajectory:
    """A previous solution resampled from ``current_time_s`` to its final time.

    Parameters
    ----------
    times_s : ndarray, shape (K_prev,)
        Node times of the previous solution [s, flight time].
    states, controls : ndarray
        Its nodes [SI].
    current_time_s : float
        t_c [s]; must lie before the previous final time.
    current_state : ndarray, shape (14,)
        Measured state; replaces the first node.
    nodes : int
        K of the new guess.

    Returns
    -------
    Trajectory
    """
    final_time = float(times_s[-1])
    if not current_time_s < final_time:
        raise ValueError(f"t_c = {current_time_s:g} s is not before the previous final time {final_time:g} s")
    grid = np.linspace(current_time_s, final_time, nodes)
    new_states = np.column_stack([np.interp(grid, times_s, column) for column in states.T])
    new_controls = np.column_stack([np.interp(grid, times_s, column) for column in controls.T])
    new_states[0] = current_state
    return Trajectory(_normalise_quaternions(new_states), new_controls, final_time - current_time_s)
