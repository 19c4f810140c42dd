"""Plant limits of a loop closed on the angle: parity interlacing and zero dynamics.

Each limit is checked against what it claims: no PID of a wide gain grid
stabilises a plant that fails the parity test, while a plant that passes it
has a stabilising PID in the same grid; a lightly damped plant zero holds the
least-damped pole of a high-gain design, and a well-damped zero does not.
"""

from __future__ import annotations

import control
import numpy as np
import pytest

from rlvdesign.control.limits import damping, interlacing_violation, plant_limit, zero_dynamics_limit
from rlvdesign.control.pid import PidGains
from rlvdesign.control.plant import SisoPlant


def plant_from(numerator, denominator) -> SisoPlant:
    system = control.tf2ss(control.tf(numerator, denominator))
    return SisoPlant(np.asarray(system.A), np.asarray(system.B)[:, 0], np.asarray(system.C)[0])


def stabilising_gains(plant: SisoPlant) -> list[PidGains]:
    """The PIDs of a log grid of both signs that give a stable closed loop."""
    found = []
    for kp in np.geomspace(1e-2, 1e3, 11):
        for ki in np.geomspace(1e-3, 1e3, 9):
            for kd in (0.0, *np.geomspace(1e-3, 1e2, 6)):
                for sign in (1.0, -1.0):
                    gains = PidGains(sign * kp, sign * ki, sign * kd, 0.01, 1.0, 1.0)
                    closed = control.feedback(control.series(gains.feedback_tf(), plant.to_control()), 1)
                    if np.max(np.real(closed.poles())) < 0.0:
                        found.append(gains)
    return found


# zero +0.5 rad/s, pole +2 between it and infinity: fails the parity test
UNSTABILISABLE = plant_from([1.0, -0.5], np.polymul([1.0, -2.0], [1.0, 10.0]))
# zero +2, pole +0.5 below it: passes
STABILISABLE = plant_from([1.0, -2.0], np.polymul([1.0, -0.5], [1.0, 10.0]))


def test_parity_violation_is_reported_and_no_pid_stabilises_the_plant():
    finding = interlacing_violation(UNSTABILISABLE)
    assert finding is not None and "+0.5 rad/s" in finding and "+2" in finding
    assert stabilising_gains(UNSTABILISABLE) == []


def test_plant_passing_the_parity_test_is_not_reported_and_a_pid_stabilises_it():
    assert interlacing_violation(STABILISABLE) is None
    assert stabilising_gains(STABILISABLE)


def test_minimum_phase_plant_passes_the_parity_test():
    assert interlacing_violation(plant_from([1.0, 1.0], [1.0, 0.0, -4.0])) is None


# double integrator with a zero pair at 1 rad/s, damped 0.1 (lightly) or 0.7
LIGHT_ZERO = plant_from([1.0, 0.2, 1.0], [1.0, 3.0, 0.0, 0.0])
WELL_DAMPED_ZERO = plant_from([1.0, 1.4, 1.0], [1.0, 3.0, 0.0, 0.0])
HIGH_GAIN = PidGains(400.0, 400.0, 40.0, 0.005, 1.0, 1.0)


def test_light_plant_zero_holds_the_least_damped_pole():
    closed = control.feedback(control.series(HIGH_GAIN.feedback_tf(), LIGHT_ZERO.to_control()), 1)
    poles = closed.poles()
    assert np.max(poles.real) < 0.0
    assert min(damping(p) for p in poles) < 0.3
    finding = zero_dynamics_limit(LIGHT_ZERO, HIGH_GAIN, 0.3)
    assert finding is not None and "damping 0.100" in finding


def test_well_damped_plant_zero_is_no_limit():
    assert zero_dynamics_limit(WELL_DAMPED_ZERO, HIGH_GAIN, 0.3) is None


def test_plant_limit_names_the_plant_that_has_it():
    finding = plant_limit([WELL_DAMPED_ZERO, UNSTABILISABLE], HIGH_GAIN, 0.3, ["tvc", "fins"])
    assert finding.startswith("fins plant: real unstable zero")
    assert plant_limit([WELL_DAMPED_ZERO], HIGH_GAIN, 0.3) is None


@pytest.mark.parametrize(("root", "expected"), [(-1.0 + 0.0j, 1.0), (1.0j, 0.0), (-0.6 + 0.8j, 0.6), (2.0, -1.0)])
def test_damping_of_a_root(root, expected):
    assert damping(root) == pytest.approx(expected)
