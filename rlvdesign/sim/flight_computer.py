"""The flight software of one tick: guidance, reference look-up, autopilot, actuators.

The "D&L Guidance" and "Control" blocks of the paper's Figure 1, with
perfect navigation (the software reads the true state, as in the paper):

1. :class:`~.guidance_schedule.GuidanceSchedule` re-solves the guidance when a
   call is due and returns the reference to fly;
2. the reference is interpolated at the tick: T_ref, theta_ref, psi_ref; the
   thrust command adds a vertical-channel correction from the reference's
   altitude and vertical speed (``[runtime]`` gains of control.toml, 0: the
   paper's open vertical channel);
3. sensed air data (air-relative velocity in body axes with the wind,
   flow angles of eq. (9), dynamic pressure, Mach) and the mass properties at
   the current mass give the effectiveness levels (50) and (51);
4. :class:`~.autopilot.Autopilot` turns the attitude errors into TVC and fin
   commands;
5. :class:`~.actuation.Actuation` steps the thrust loop and the actuators; its
   outputs are the plant inputs held over the tick.
"""

from __future__ import annotations

import math

import numpy as np

from ..designs import Vehicle
from ..dynamics.air_data import flow_angles
from ..dynamics.layout import ALTITUDE, MASS, QUATERNION, VELOCITY
from ..frames import dcm_body_from_inertial, euler_from_dcm
from ..vehicle.effectiveness import fin_effectiveness, tvc_effectiveness
from .actuation import AXES, Actuation
from .autopilot import Autopilot
from .guidance_schedule import GuidanceSchedule, ReferenceTrack
from .loop import INERTIAL_AXES
from .recorder import Channel, vector_channels

#: Smallest cos(tilt) of the vertical correction: no more than twice the vertical need.
_MIN_COS_TILT = 0.5

#: Telemetry recorded at every tick, in the order of :meth:`FlightComputer.tick`'s row.
TELEMETRY_CHANNELS = (
    Channel("thrust_ref", "N", "reference thrust magnitude T_ref"),
    Channel("theta_ref", "rad", "reference pitch angle"),
    Channel("psi_ref", "rad", "reference yaw angle"),
    Channel("phi", "rad", "roll angle"),
    Channel("theta", "rad", "pitch angle"),
    Channel("psi", "rad", "yaw angle"),
    *vector_channels("position_ref", "m", "reference position", INERTIAL_AXES),
    *vector_channels("velocity_ref", "m s-1", "reference velocity", INERTIAL_AXES),
    Channel("engine_command", "N", "thrust loop command to the engine (after its PI)"),
    *vector_channels("command", "rad", "deflection command", AXES),
    *vector_channels("rate", "rad s-1", "deflection rate", AXES),
    *vector_channels("saturated", "1", "1 when the axis is saturated", AXES),
    Channel("control_pitch", "rad or rad s-2", "pitch loop output (TVC deflection or control moment m_ctr)"),
    Channel("control_yaw", "rad or rad s-2", "yaw loop output (TVC deflection or control moment m_ctr)"),
    Channel("mu_tvc", "s-2", "TVC effectiveness mu_TVC, eq. (50)"),
    Channel("mu_fin", "s-2", "fin effectiveness mu_fin, eq. (51)"),
    Channel("gain_slot", "1", "gain-scheduling slot of the current altitude"),
    Channel("dynamic_pressure", "Pa", "dynamic pressure Q of the air-relative velocity"),
    Channel("mach", "1", "Mach number"),
    Channel("alpha", "rad", "angle of attack atan2(v_z, u), eq. (9)"),
    Channel("beta", "rad", "sideslip angle, eq. (9)"),
    Channel("total_angle", "rad", "angle between x_B and the air-relative velocity (pi: tail-first)"),
    Channel("reference_stale", "1", "1 while flying a reference kept after a failed guidance call"),
    Channel("thrust_command", "N", "thrust magnitude command: T_ref plus the vertical-channel correction"),
)


class FlightComputer:
    """Guidance, autopilot and actuators, called once per control tick.

    Parameters
    ----------
    schedule : GuidanceSchedule
    autopilot : Autopilot
    actuation : Actuation
    vehicle : Vehicle
        TVC and fin geometry for the effectiveness levels.
    atmosphere
        ``density(h)`` and ``speed_of_sound(h)`` (the flight's, possibly dispersed).
    mass_properties
        ``properties(m)`` (x_CG, J_A, J_N: :class:`~rlvdesign.vehicle.mass_properties.MassProperties`).
    vertical_gains : tuple of 2 floats, optional
        ``(k_v [1/s], k_h [1/s^2])`` of the thrust correction
        ``m (k_v (v_up,ref - v_up) + k_h (h_ref - h)) / cos(tilt)`` [N].
    """

    telemetry_channels = TELEMETRY_CHANNELS

    def __init__(
        self,
        schedule: GuidanceSchedule,
        autopilot: Autopilot,
        actuation: Actuation,
        vehicle: Vehicle,
        atmosphere,
        mass_properties,
        vertical_gains: tuple[float, float] = (0.0, 0.0),
    ):
        self.schedule = schedule
        self.vertical_gains = vertical_gains
        self.autopilot = autopilot
        self.actuation = actuation
        self.vehicle = vehicle
        self.atmosphere = atmosphere
        self.mass_properties = mass_properties

    def tick(self, time_s: float, state: np.ndarray, wind_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control tick.

        Parameters
        ----------
        time_s : float
            Flight time [s].
        state : ndarray, shape (14,)
            Current state [SI].
        wind_m_s : ndarray, shape (3,)
            Wind at the vehicle (inertial) [m/s].

        Returns
        -------
        plant_inputs : ndarray, shape (5,)
            [T, beta_TVC,y, beta_TVC,z, beta_fin,y, beta_fin,z] held over the tick.
        telemetry : ndarray
            Row of :data:`TELEMETRY_CHANNELS`.
        """
        reference = self.schedule.update(time_s, state).at(time_s)
        dcm = np.array(dcm_body_from_inertial(tuple(state[QUATERNION].tolist())))
        thrust_command = self.thrust_command(reference, state, dcm)
        phi, theta, psi = euler_from_dcm(dcm)
        altitude = float(state[ALTITUDE])
        v_air_body = dcm @ (state[VELOCITY] - wind_m_s)
        airspeed, _, alpha, beta = (float(value) for value in flow_angles(*v_air_body))
        dynamic_pressure = 0.5 * self.atmosphere.density(altitude) * airspeed * airspeed
        (x_cg, _, j_transverse), _ = self.mass_properties.properties(float(state[MASS]))
        x_cg = float(x_cg)
        mu_tvc = tvc_effectiveness(thrust_command, x_cg, float(j_transverse), self.vehicle.tvc)
        mu_fin = float(fin_effectiveness(alpha, beta, dynamic_pressure, x_cg, float(j_transverse), self.vehicle.fins))
        references = (float(reference[ReferenceTrack.THETA]), float(reference[ReferenceTrack.PSI]))
        command = self.autopilot.step(altitude, (float(theta), float(psi)), references, thrust_command, mu_tvc, mu_fin)
        output = self.actuation.step(thrust_command, command.deflections_rad)
        telemetry = np.concatenate(
            [
                reference[: ReferenceTrack.PSI + 1],
                [phi, theta, psi],
                reference[ReferenceTrack.POSITION],
                reference[ReferenceTrack.VELOCITY],
                [output.engine_command_n],
                command.deflections_rad,
                output.rates_rad_s,
                output.saturated,
                command.outputs,
                [mu_tvc, mu_fin, command.slot, dynamic_pressure, airspeed / self.atmosphere.speed_of_sound(altitude)],
                [alpha, beta, math.atan2(math.hypot(v_air_body[1], v_air_body[2]), v_air_body[0]), float(self.schedule.solution.stale)],
                [thrust_command],
            ]
        )
        return output.plant_inputs, telemetry

    def thrust_command(self, reference: np.ndarray, state: np.ndarray, dcm: np.ndarray) -> float:
        """T_ref plus the vertical-channel correction, within [0, T_max] [N]."""
        k_v, k_h = self.vertical_gains
        error = k_v * (reference[ReferenceTrack.VELOCITY][0] - state[VELOCITY][0])
        error += k_h * (reference[ReferenceTrack.POSITION][0] - state[ALTITUDE])
        cos_tilt = max(float(dcm[0, 0]), _MIN_COS_TILT)
        thrust = float(reference[ReferenceTrack.THRUST]) + float(state[MASS]) * error / cos_tilt
        return min(max(thrust, 0.0), self.vehicle.engine.thrust_max_n)
