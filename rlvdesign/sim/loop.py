"""The fixed-rate closed loop: flight software at every tick, RK4 in between, events.

One tick of length dt = 1 / f_control, from t_k = k dt:

1. the Dryden turbulence advances by dt (:meth:`~rlvdesign.environment.WindField.turbulence_step`)
   and is held over the tick; the steady wind (profile and gusts) is a function
   of altitude, evaluated inside the integrator;
2. the flight software samples the state x_k and the wind at t_k and returns
   the plant inputs u_k = [T, beta_TVC,y, beta_TVC,z, beta_fin,y, beta_fin,z],
   held over the tick, and a row of telemetry;
3. the row [x_k, u_k, w_k, telemetry] is recorded at t_k;
4. the dynamics ``x_dot = f(x, u_k; w(t, h))`` are integrated by RK4 to t_k+1
   (:mod:`.integrator`);
5. the events of :mod:`.events` are checked; a crossing inside the tick ends
   the flight at the crossing, whose state is recorded as the last row (with
   the tick's inputs).

The flight also ends, as a failure, when the time reaches the time limit. Times are ``k / f_control`` from the tick count, so they do not drift.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from ..dynamics.layout import ALTITUDE, VELOCITY
from .events import Ending, EventMonitor
from .integrator import rk4
from .recorder import Channel, Recorder, vector_channels

#: Plant rate: ``f(x, u, wind_I) -> x_dot``.
PlantRate = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


class Wind(Protocol):
    """The wind of a flight (:class:`rlvdesign.environment.WindField`)."""

    def velocity(self, t: float, altitude_m: float) -> np.ndarray: ...

    def turbulence_step(self, dt: float, altitude_m: float, air_velocity_m_s) -> np.ndarray: ...


class FlightSoftware(Protocol):
    """Guidance, control and actuators: one call per tick."""

    telemetry_channels: tuple[Channel, ...]

    def tick(self, time_s: float, state: np.ndarray, wind_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Plant inputs held over the tick (5,) and a telemetry row."""
        ...


@dataclass(frozen=True)
class LoopTiming:
    """Rates and limits of the loop.

    Attributes
    ----------
    control_hz : float
        f_control [Hz].
    max_flight_time_s : float
        Time limit [s].
    max_substep_s : float
        Longest RK4 substep [s].
    """

    control_hz: float
    max_flight_time_s: float
    max_substep_s: float

    @property
    def dt_s(self) -> float:
        """Control tick [s]."""
        return 1.0 / self.control_hz


@dataclass(frozen=True)
class LoopOutcome:
    """What the loop produced.

    Attributes
    ----------
    recorder : Recorder
        One row per tick plus the final row.
    ending : Ending
    final_time_s : float
    final_state : ndarray, shape (14,)
    dynamics_wall_time_s, software_wall_time_s : float
        Wall time spent integrating (and locating events) and in the flight software [s].
    """

    recorder: Recorder
    ending: Ending
    final_time_s: float
    final_state: np.ndarray
    dynamics_wall_time_s: float
    software_wall_time_s: float


#: Components of inertial vectors, in the order of the frame (x up, y east, z north).
INERTIAL_AXES = ("up", "east", "north")

#: Channels the loop records before the software's telemetry: state, plant inputs, wind.
STATE_CHANNELS = (
    Channel("mass", "kg", "vehicle mass"),
    *vector_channels("position", "m", "position (up: altitude)", INERTIAL_AXES),
    *vector_channels("velocity", "m s-1", "inertial velocity", INERTIAL_AXES),
    *(Channel(f"q{i}", "1", f"attitude quaternion q_B^I, component {i} (4: scalar)") for i in range(1, 5)),
    *vector_channels("rate", "rad s-1", "body angular rate (x_B roll, y_B pitch, z_B yaw)", ("x", "y", "z")),
)
INPUT_CHANNELS = (
    Channel("thrust", "N", "delivered thrust magnitude held over the tick"),
    *vector_channels("beta", "rad", "deflection held over the tick", ("tvc_y", "tvc_z", "fin_y", "fin_z")),
)
WIND_CHANNELS = vector_channels("wind", "m s-1", "wind (steady, gusts and turbulence)", INERTIAL_AXES)


def run_loop(
    initial_state: np.ndarray,
    plant_rate: PlantRate,
    wind: Wind,
    software: FlightSoftware,
    monitor: EventMonitor,
    timing: LoopTiming,
) -> LoopOutcome:
    """Fly the closed loop from ``initial_state`` at t = 0 until an event.

    Parameters
    ----------
    initial_state : ndarray, shape (14,)
        x(0) = [m, r_I, v_I, q_B^I, w_B] [SI], unit quaternion.
    plant_rate : callable
        ``f(x, u, wind_I) -> x_dot`` of the simulation model.
    wind : Wind
    software : FlightSoftware
    monitor : EventMonitor
    timing : LoopTiming

    Returns
    -------
    LoopOutcome
    """
    dt = timing.dt_s
    capacity = int(math.ceil(timing.max_flight_time_s * timing.control_hz)) + 2
    recorder = Recorder(STATE_CHANNELS + INPUT_CHANNELS + WIND_CHANNELS + tuple(software.telemetry_channels), capacity)
    x = np.array(initial_state, dtype=float)
    if monitor.triggered(x):
        raise ValueError(f"the initial state already meets an ending event: {monitor.triggered(x)}")
    dynamics_time = software_time = 0.0
    tick = 0
    while True:
        t = tick / timing.control_hz
        turbulence = wind.turbulence_step(dt, float(x[ALTITUDE]), x[VELOCITY] - wind.velocity(t, float(x[ALTITUDE])))
        wind_now = wind.velocity(t, float(x[ALTITUDE])) + turbulence
        start = time.perf_counter()
        inputs, telemetry = software.tick(t, x, wind_now)
        software_time += time.perf_counter() - start
        recorder.append(t, np.concatenate([x, inputs, wind_now, telemetry]))

        def rate(s: float, y: np.ndarray) -> np.ndarray:
            return plant_rate(y, inputs, wind.velocity(s, float(y[ALTITUDE])) + turbulence)

        start = time.perf_counter()
        x_next = rk4(rate, t, x, dt, timing.max_substep_s)
        event = monitor.locate(x, x_next, dt, lambda tau: rk4(rate, t, x, tau, timing.max_substep_s))
        dynamics_time += time.perf_counter() - start
        if event is not None:
            ending, tau, x_end = event
            t_end = t + tau
            break
        x = x_next
        tick += 1
        if tick / timing.control_hz >= timing.max_flight_time_s - 1e-9:
            ending, t_end, x_end = Ending.TIME_LIMIT, tick / timing.control_hz, x
            break
    wind_end = wind.velocity(t_end, float(x_end[ALTITUDE])) + turbulence
    recorder.append(t_end, np.concatenate([x_end, inputs, wind_end, telemetry]))
    return LoopOutcome(recorder, ending, t_end, x_end, dynamics_time, software_time)
