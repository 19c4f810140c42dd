"""Linearisation along the reference trajectory: slots, design points, SISO plants.

The reference trajectory is the first guidance solution from the nominal
initial conditions (paper section 4), kept as its nodes in a CSV file so that
the design can be reproduced and checked without solving the guidance again.
Its altitude range is split into the slots of :class:`~.schedule.Slots`; each
slot is linearised at its **representative point**, where the reference
crosses the slot's mid altitude (first crossing, interpolated like the
guidance's own ``reference(t)``).

At that point the control-design model of :mod:`rlvdesign.dynamics` gives the
reduced pitch and yaw systems (48); the SISO plants are

* **TVC-only**: from ``beta_TVC`` (fins held at 0) to ``theta`` / ``psi``, with
  the TVC lag;
* **control moment**: from ``m_ctr`` (53) to the angle. Which actuator carries
  the moment depends on the allocation (Algorithm 1: TVC or fins primary by
  ``T_ref`` against ``T_HTL``), and the fins-only and TVC+fins configurations
  share this design, so the plant is a *set*: the moment through the TVC (its
  side force, its lag) and through the fins (theirs), each where that
  actuator has authority. The design must meet the requirements on every
  member.

An actuator has authority when its largest control acceleration ``|mu|
beta_max`` reaches the design file's floor; a slot where no actuator of a
configuration has it gets no plant and is reported as such.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..designs import Authority, Vehicle
from ..dynamics.control_design import ControlDesignModel, OperatingPoint, PlaneSystem, control_moment_form
from ..dynamics.layout import ALTITUDE, CONTROL_DESIGN_BODY_VELOCITY, QUATERNION
from .plant import SisoPlant, siso_plant
from .schedule import Slots
from .tables import SlotRecord

#: Columns of the reference trajectory file.
REFERENCE_COLUMNS = (
    "time_s",
    "mass_kg",
    "r_up_m",
    "r_east_m",
    "r_north_m",
    "v_up_m_s",
    "v_east_m_s",
    "v_north_m_s",
    "q1",
    "q2",
    "q3",
    "q4",
    "w_x_rad_s",
    "w_y_rad_s",
    "w_z_rad_s",
    "thrust_x_n",
    "thrust_y_n",
    "thrust_z_n",
)

#: Actuators each design configuration may steer with (a slot uses those with authority).
DESIGN_ACTUATORS = {"tvc": ("tvc",), "control-moment": ("tvc", "fins")}

#: Input column of each actuator in the reduced systems (48).
ACTUATOR_COLUMN = {"tvc": 0, "fins": 1}


@dataclass(frozen=True)
class ReferenceTrajectory:
    """Nodes of a guidance solution, linearly interpolated between them.

    Attributes
    ----------
    time_s : ndarray, shape (K,)
        Node times [s], increasing.
    state : ndarray, shape (K, 14)
        Guidance state ``[m, r_I, v_I, q_B^I, w_B]`` [SI].
    thrust_body_n : ndarray, shape (K, 3)
        Thrust vector in body axes [N].
    """

    time_s: np.ndarray
    state: np.ndarray
    thrust_body_n: np.ndarray

    def at(self, time_s: float) -> tuple[np.ndarray, np.ndarray]:
        """State (quaternion renormalised) and thrust vector at a time, held at the ends."""
        state = np.array([np.interp(time_s, self.time_s, column) for column in self.state.T])
        state[QUATERNION] /= np.linalg.norm(state[QUATERNION])
        thrust = np.array([np.interp(time_s, self.time_s, column) for column in self.thrust_body_n.T])
        return state, thrust

    def time_at_altitude(self, altitude_m: float) -> float:
        """First time the reference descends through an altitude [s]."""
        h = self.state[:, ALTITUDE]
        above = h >= altitude_m
        crossing = np.flatnonzero(above[:-1] & ~above[1:])
        if crossing.size == 0:
            raise ValueError(f"the reference never descends through {altitude_m:g} m")
        k = crossing[0]
        fraction = (h[k] - altitude_m) / (h[k] - h[k + 1])
        return float(self.time_s[k] + fraction * (self.time_s[k + 1] - self.time_s[k]))

    def write_csv(self, path: str | Path) -> None:
        """Write the nodes, one row per node, full precision."""
        with open(path, "w", newline="", encoding="utf-8") as stream:
            writer = csv.writer(stream, lineterminator="\n")
            writer.writerow(REFERENCE_COLUMNS)
            for t, x, u in zip(self.time_s, self.state, self.thrust_body_n):
                writer.writerow([repr(float(v)) for v in (t, *x, *u)])

    @classmethod
    def read_csv(cls, path: str | Path) -> "ReferenceTrajectory":
        """Read a file written by :meth:`write_csv`."""
        with open(path, newline="", encoding="utf-8") as stream:
            rows = list(csv.reader(stream))
        if not rows or tuple(rows[0]) != REFERENCE_COLUMNS:
            raise ValueError(f"{path}: expected the header {','.join(REFERENCE_COLUMNS)}")
        data = np.array(rows[1:], dtype=float)
        return cls(time_s=data[:, 0], state=data[:, 1:15], thrust_body_n=data[:, 15:18])


@dataclass(frozen=True)
class DesignPoint:
    """A slot and its representative point on the reference.

    Attributes
    ----------
    index : int
        Slot number (0 = highest).
    altitude_high_m, altitude_low_m : float
        Slot bounds [m].
    time_s : float
        Time of the representative point [s].
    state : ndarray, shape (14,)
        Guidance state there [SI].
    thrust_body_n : ndarray, shape (3,)
        Reference thrust vector there [N].
    """

    index: int
    altitude_high_m: float
    altitude_low_m: float
    time_s: float
    state: np.ndarray
    thrust_body_n: np.ndarray

    @property
    def altitude_m(self) -> float:
        """Altitude of the representative point [m]."""
        return float(self.state[ALTITUDE])

    def operating_point(self) -> OperatingPoint:
        """The control-design model's operating point (no wind)."""
        return OperatingPoint.from_guidance(self.state, self.thrust_body_n)


def stored_design_point(record: SlotRecord) -> DesignPoint:
    """The design point of a gain-table slot (the plants can be rebuilt from it)."""
    return DesignPoint(
        record.index,
        record.altitude_high_m,
        record.altitude_low_m,
        record.time_s,
        np.array(record.state),
        np.array(record.thrust_body_n),
    )


def reference_slots(reference: ReferenceTrajectory, count: int) -> Slots:
    """Equal-altitude slots over the reference's altitude range."""
    h = reference.state[:, ALTITUDE]
    return Slots.uniform(float(h.min()), float(h.max()), count)


def design_points(reference: ReferenceTrajectory, slots: Slots) -> list[DesignPoint]:
    """Representative point of every slot: where the reference crosses its mid altitude."""
    points = []
    for index, (high, low, middle) in enumerate(zip(slots.upper_m, slots.lower_m, slots.middle_m)):
        time = reference.time_at_altitude(float(middle))
        state, thrust = reference.at(time)
        points.append(DesignPoint(index, float(high), float(low), time, state, thrust))
    return points


@dataclass(frozen=True)
class SlotLinearisation:
    """Plants and effectiveness of a design point.

    Attributes
    ----------
    point : DesignPoint
    systems : dict
        Reduced system (48) of each plane, ``"pitch"`` and ``"yaw"``.
    mu_tvc, mu_fin : float
        Control effectiveness (50), (51) [rad/s^2 per rad].
    dynamic_pressure_pa : float
    """

    point: DesignPoint
    systems: dict[str, PlaneSystem]
    mu_tvc: float
    mu_fin: float
    dynamic_pressure_pa: float


class Linearisation:
    """Linearises the control-design model at design points and builds the SISO plants.

    Parameters
    ----------
    model : ControlDesignModel
        The control-design model (its physical models may be scaled).
    vehicle : Vehicle
        Actuator limits and lags.
    authority : Authority
        Floor on an actuator's control acceleration.
    rank_tolerance : float
        Of the minimal realisation.
    """

    def __init__(self, model: ControlDesignModel, vehicle: Vehicle, authority: Authority, rank_tolerance: float):
        self.model = model
        self.vehicle = vehicle
        self.authority = authority
        self.rank_tolerance = rank_tolerance

    def linearise(self, point: DesignPoint) -> SlotLinearisation:
        """Reduced systems and effectiveness at a design point."""
        operating = point.operating_point()
        mu_tvc, mu_fin = (float(v) for v in self.model.effectiveness(operating))
        altitude = np.asarray(point.altitude_m)
        density = float(self.model.models.atmosphere.density(altitude))
        airspeed = float(np.linalg.norm(operating.state[CONTROL_DESIGN_BODY_VELOCITY]))
        systems = {"pitch": self.model.pitch(operating), "yaw": self.model.yaw(operating)}
        return SlotLinearisation(point, systems, mu_tvc, mu_fin, 0.5 * density * airspeed**2)

    def control_acceleration(self, slot: SlotLinearisation, actuator: str) -> float:
        """An actuator's largest control acceleration ``|mu| beta_max`` at a slot [rad/s^2]."""
        actuators = {"tvc": (slot.mu_tvc, self.vehicle.tvc.actuator), "fins": (slot.mu_fin, self.vehicle.fins.actuator)}
        mu, limits = actuators[actuator]
        return abs(mu) * limits.max_deflection_rad

    def has_authority(self, slot: SlotLinearisation, actuator: str) -> bool:
        """Whether an actuator's largest control acceleration reaches the floor."""
        return self.control_acceleration(slot, actuator) >= np.radians(self.authority.min_control_acceleration_deg_s2)

    def actuators(self, slot: SlotLinearisation, design: str) -> list[str]:
        """The actuators a design steers with at a slot, in the order of :meth:`plants`.

        Parameters
        ----------
        slot : SlotLinearisation
        design : {"tvc", "control-moment"}
        """
        if design not in DESIGN_ACTUATORS:
            raise ValueError(f"unknown design {design!r}; expected one of {', '.join(DESIGN_ACTUATORS)}")
        return [actuator for actuator in DESIGN_ACTUATORS[design] if self.has_authority(slot, actuator)]

    def authority_shortfall(self, slot: SlotLinearisation, design: str) -> str:
        """Each candidate actuator's largest control acceleration against the floor (a sentence).

        Parameters
        ----------
        slot : SlotLinearisation
        design : {"tvc", "control-moment"}
        """
        reach = {name: np.degrees(self.control_acceleration(slot, name)) for name in DESIGN_ACTUATORS[design]}
        listed = ", ".join(f"{name} {value:.3g}" for name, value in reach.items())
        floor = self.authority.min_control_acceleration_deg_s2
        thrust = float(np.linalg.norm(slot.point.thrust_body_n)) / 1e3
        tvc = reach["tvc"]
        # mu_TVC (50) is proportional to the thrust: the thrust at which the TVC reaches the floor
        needed = f"; the TVC reaches it at about {thrust * floor / tvc:.3g} kN" if tvc > 0.0 else ""
        return (
            f"largest control acceleration |mu| beta_max [deg/s^2]: {listed}; floor {floor:g} "
            f"(reference thrust {thrust:.3g} kN{needed})"
        )

    def plants(self, slot: SlotLinearisation, design: str, plane: str, effectiveness_scale: float = 1.0) -> list[SisoPlant]:
        """The SISO plants a loop is designed on (empty: no authority).

        Parameters
        ----------
        slot : SlotLinearisation
        design : {"tvc", "control-moment"}
        plane : {"pitch", "yaw"}
        effectiveness_scale : float, optional
            Multiplier on the input column (robustness checks).
        """
        system = slot.systems[plane]
        lags = {"tvc": self.vehicle.tvc.actuator.lag_s, "fins": self.vehicle.fins.actuator.lag_s}
        if design == "tvc":
            routes = [("tvc", system) for _ in self.actuators(slot, design)]
        else:
            routes = [
                (actuator, control_moment_form(system, slot.mu_tvc, slot.mu_fin, actuator))
                for actuator in self.actuators(slot, design)
            ]
        plants = []
        for actuator, routed in routes:
            column = ACTUATOR_COLUMN[actuator] if design == "tvc" else 0
            b = routed.b[:, column] * effectiveness_scale
            plants.append(siso_plant(routed.a, b, routed.c[0], lags[actuator], self.rank_tolerance))
        return plants
