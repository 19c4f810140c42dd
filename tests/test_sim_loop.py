"""Loop mechanics of the closed-loop simulator on plants with known solutions.

The plants here are test doubles with closed-form motion (free fall, a
constant body rate, a constant mass flow), so the event times, the state at
the events and the integrator's accuracy can be checked against exact values.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from rlvdesign.dynamics.layout import ALTITUDE, MASS, QUATERNION, RATE, VELOCITY
from rlvdesign.frames import quaternion_product, quaternion_rate
from rlvdesign.sim.events import Ending, EventMonitor, tilt_rad
from rlvdesign.sim.integrator import normalise_attitude, rk4, substep_count
from rlvdesign.sim.loop import LoopTiming, run_loop
from rlvdesign.sim.recorder import Channel

G = 9.81
EXHAUST_SPEED = 2700.0
UPRIGHT = np.array([0.0, 0.0, 0.0, 1.0])


def toy_rate(x, u, wind):
    """Point mass with a vertical thrust u[0], constant g, free rotation at constant body rate."""
    rate = np.zeros(14)
    rate[MASS] = -u[0] / EXHAUST_SPEED
    rate[1:4] = x[VELOCITY]
    rate[VELOCITY] = np.array([u[0] / x[MASS] - G, 0.0, 0.0]) + 0.0 * wind
    rate[QUATERNION] = quaternion_rate(x[QUATERNION], x[RATE])
    return rate


class StillAir:
    def velocity(self, t, altitude_m):
        return np.zeros(3)

    def turbulence_step(self, dt, altitude_m, air_velocity_m_s):
        return np.zeros(3)


class ConstantInputs:
    """Flight software that holds one input vector and records its tick times."""

    telemetry_channels = (Channel("tick_time", "s", "time seen by the software"),)

    def __init__(self, thrust_n=0.0):
        self.inputs = np.array([thrust_n, 0.0, 0.0, 0.0, 0.0])
        self.times = []

    def tick(self, time_s, state, wind_m_s):
        self.times.append(time_s)
        return self.inputs, np.array([time_s])


def state(mass=10000.0, altitude=100.0, up_speed=0.0, quaternion=UPRIGHT, rate=(0.0, 0.0, 0.0)):
    x = np.zeros(14)
    x[MASS], x[ALTITUDE], x[VELOCITY.start] = mass, altitude, up_speed
    x[QUATERNION] = quaternion
    x[RATE] = rate
    return x


MONITOR = EventMonitor(touchdown_altitude_m=0.0, dry_mass_kg=2750.0, max_tilt_rad=math.pi / 2)
TIMING = LoopTiming(control_hz=100.0, max_flight_time_s=400.0, max_substep_s=0.01)


def fly(x0, software, timing=TIMING, monitor=MONITOR):
    return run_loop(x0, toy_rate, StillAir(), software, monitor, timing)


def test_touchdown_is_located_between_ticks_at_the_exact_time():
    h0, v0 = 100.0, 3.0
    outcome = fly(state(altitude=h0, up_speed=v0), ConstantInputs())
    t_exact = (v0 + math.sqrt(v0**2 + 2 * G * h0)) / G
    assert outcome.ending is Ending.TOUCHDOWN
    assert outcome.final_time_s == pytest.approx(t_exact, abs=1e-8)
    assert abs(outcome.final_state[ALTITUDE]) < 1e-6
    assert outcome.final_state[VELOCITY.start] == pytest.approx(v0 - G * t_exact, abs=1e-7)
    ticks = outcome.final_time_s / TIMING.dt_s
    assert abs(ticks - round(ticks)) > 1e-3, "the final state must not sit on a tick"


def test_one_software_call_per_tick_at_exact_multiples_of_the_period():
    software = ConstantInputs()
    outcome = fly(state(altitude=50.0), software)
    expected = np.arange(len(software.times)) / TIMING.control_hz
    np.testing.assert_array_equal(software.times, expected)
    assert len(software.times) == math.floor(outcome.final_time_s * TIMING.control_hz) + 1
    recorded = outcome.recorder.to_dataset()
    assert recorded.sizes["time"] == len(software.times) + 1
    np.testing.assert_array_equal(recorded["tick_time"].values[:-1], expected)
    assert recorded["time"].values[-1] == outcome.final_time_s


def test_attitude_stays_unit_and_follows_the_exact_rotation():
    rate = np.array([0.0, 0.4, -0.3])
    outcome = fly(state(altitude=60.0, rate=rate), ConstantInputs())
    ds = outcome.recorder.to_dataset()
    q = np.column_stack([ds[c].values for c in ("q1", "q2", "q3", "q4")])
    assert np.max(np.abs(np.linalg.norm(q, axis=1) - 1.0)) < 1e-12
    # constant body rate: q(t) = q0 (x) [sin(|w| t / 2) w/|w|, cos(|w| t / 2)]
    t = ds["time"].values
    angle = np.linalg.norm(rate) * t / 2
    step = np.column_stack([np.outer(np.sin(angle), rate / np.linalg.norm(rate)), np.cos(angle)])
    exact = np.array(quaternion_product(UPRIGHT, step))
    assert np.max(np.abs(q - exact)) < 1e-9


def test_tilt_failure_at_ninety_degrees_of_a_constant_pitch_rate():
    pitch_rate = 0.5
    outcome = fly(state(altitude=1e5, rate=(0.0, pitch_rate, 0.0)), ConstantInputs())
    assert outcome.ending is Ending.TILT
    assert outcome.final_time_s == pytest.approx((math.pi / 2) / pitch_rate, abs=1e-8)
    assert tilt_rad(outcome.final_state) == pytest.approx(math.pi / 2, abs=1e-8)


def test_dry_mass_failure_when_the_propellant_runs_out():
    thrust, m0 = 3.0e5, 14000.0
    outcome = fly(state(mass=m0, altitude=1e6), ConstantInputs(thrust_n=thrust))
    assert outcome.ending is Ending.DRY_MASS
    assert outcome.final_time_s == pytest.approx((m0 - MONITOR.dry_mass_kg) * EXHAUST_SPEED / thrust, abs=1e-8)
    assert outcome.final_state[MASS] == pytest.approx(MONITOR.dry_mass_kg, abs=1e-6)


def test_time_limit_ends_a_hover():
    timing = LoopTiming(control_hz=50.0, max_flight_time_s=3.0, max_substep_s=0.02)
    hover = ConstantInputs()
    hover.inputs = np.zeros(5)

    def weightless(x, u, wind):
        return np.zeros(14)

    outcome = run_loop(state(altitude=10.0), weightless, StillAir(), hover, MONITOR, timing)
    assert outcome.ending is Ending.TIME_LIMIT
    assert outcome.final_time_s == pytest.approx(3.0)
    assert len(hover.times) == 150


def test_a_start_on_an_event_is_refused():
    with pytest.raises(ValueError, match="ending event"):
        fly(state(altitude=-1.0), ConstantInputs())


def test_events_met_at_the_tick_start_are_located_there():
    x0 = state(altitude=-0.5)
    located = MONITOR.locate(x0, x0, 0.01, lambda tau: x0)
    assert located[0] is Ending.TOUCHDOWN and located[1] == 0.0


def test_rk4_is_fourth_order_on_a_weathervane_like_oscillation():
    # x'' = -omega^2 x at omega = 5 rad/s (the weathervane band), carried in two state components
    omega = 5.0

    def oscillator(t, x):
        rate = np.zeros(14)
        rate[ALTITUDE] = x[VELOCITY.start]
        rate[VELOCITY.start] = -(omega**2) * x[ALTITUDE]
        return rate

    def error(substep):
        x = rk4(oscillator, 0.0, state(altitude=1.0), 2.0, substep)
        return math.hypot(x[ALTITUDE] - math.cos(2 * omega), x[VELOCITY.start] / omega + math.sin(2 * omega))

    assert error(0.02) / error(0.01) == pytest.approx(16.0, rel=0.05)
    assert error(0.01) < 1e-6


def test_rk4_on_the_state_matches_free_fall_exactly():
    # free fall is quadratic in t, which RK4 integrates exactly
    x0 = state(altitude=1000.0, up_speed=-20.0)
    x1 = rk4(lambda t, x: toy_rate(x, np.zeros(5), np.zeros(3)), 0.0, x0, 1.37, 0.01)
    assert x1[ALTITUDE] == pytest.approx(1000.0 - 20.0 * 1.37 - G * 1.37**2 / 2, abs=1e-9)
    assert substep_count(0.01, 0.01) == 1 and substep_count(0.0101, 0.01) == 2


def test_normalise_attitude_leaves_a_unit_quaternion():
    x = state(quaternion=np.array([0.1, -0.2, 0.3, 0.9]))
    normalise_attitude(x)
    assert np.linalg.norm(x[QUATERNION]) == pytest.approx(1.0, abs=1e-15)


def test_recording_round_trips_through_netcdf_with_units(tmp_path):
    outcome = fly(state(altitude=20.0), ConstantInputs())
    ds = outcome.recorder.to_dataset({"scenario": "free fall"})
    path = tmp_path / "flight.nc"
    ds.to_netcdf(path, engine="scipy")
    back = xr.open_dataset(path, engine="scipy")
    assert back["position_up"].attrs["units"] == "m"
    assert back.attrs["scenario"] == "free fall"
    np.testing.assert_allclose(back["velocity_up"].values, ds["velocity_up"].values)
    frame = back.to_dataframe()
    assert frame.index.name == "time" and "mass" in frame.columns
    back.close()
