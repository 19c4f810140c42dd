"""Forces of a recorded flight, evaluated after it from the recorded states and inputs.

The simulator integrates the generated simulation model, which returns state
rates only. For the time series and the Figure 9 plots the individual forces
are evaluated once, vectorised over every recorded tick, with the same
backend-generic laws the model is derived from: TVC (11)
(:func:`rlvdesign.vehicle.tvc.tvc_loads_body`), table aerodynamics (8)-(10)
(:func:`rlvdesign.dynamics.aero_loads.table_aero_loads_body` with the
coefficients of :func:`~rlvdesign.dynamics.aero_loads.body_coefficients`) and
fins (12)-(19) (:func:`rlvdesign.vehicle.fins.fin_loads_body`), rotated to the
inertial frame with R_I^B (eq. 18).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..dynamics.aero_loads import body_coefficients, table_aero_loads_body
from ..dynamics.air_data import air_data
from ..dynamics.layout import ALTITUDE, MASS, QUATERNION, VELOCITY
from ..dynamics.physical_models import PhysicalModels
from ..frames import dcm_body_from_inertial, matvec, transpose
from ..vehicle.fins import fin_loads_body
from ..vehicle.tvc import tvc_loads_body


class InertialLoads(NamedTuple):
    """Forces in the inertial frame (up, east, north), shape (N, 3) each [N]."""

    tvc: np.ndarray
    aerodynamic: np.ndarray
    fins: np.ndarray


def inertial_loads(states: np.ndarray, inputs: np.ndarray, winds: np.ndarray, models: PhysicalModels) -> InertialLoads:
    """TVC, aerodynamic and fin forces at recorded points.

    Parameters
    ----------
    states : ndarray, shape (N, 14)
        States [SI].
    inputs : ndarray, shape (N, 5)
        [T, beta_TVC,y, beta_TVC,z, beta_fin,y, beta_fin,z] [N, rad].
    winds : ndarray, shape (N, 3)
        Inertial wind [m/s].
    models : PhysicalModels
        The flight's models (atmosphere, mass properties, aerodynamic table).

    Returns
    -------
    InertialLoads
    """
    dcm = dcm_body_from_inertial(states[:, QUATERNION] / np.linalg.norm(states[:, QUATERNION], axis=1, keepdims=True))
    v_air_body = np.einsum("nij,nj->ni", dcm, states[:, VELOCITY] - winds)
    air = air_data(v_air_body)
    altitude = states[:, ALTITUDE]
    density = models.atmosphere.density(altitude)
    mach = air.airspeed / models.atmosphere.speed_of_sound(altitude)
    coefficients = body_coefficients(models.aero_table, air.kappa, mach, with_partials=False)
    x_cg = models.mass_properties.cg_station(states[:, MASS])
    vehicle = models.vehicle
    aero_force, _ = table_aero_loads_body(
        tuple(v_air_body.T),
        air.airspeed,
        density,
        coefficients.drag_coefficient,
        coefficients.lift_per_sine,
        coefficients.xcp_m,
        x_cg,
        vehicle.geometry.reference_area_m2,
    )
    thrust, tvc_y, tvc_z, fin_y, fin_z = inputs.T
    tvc_force, _ = tvc_loads_body(thrust, tvc_y, tvc_z, x_cg, vehicle.tvc)
    dynamic_pressure = 0.5 * density * air.airspeed**2
    fin_force, _ = fin_loads_body(air.alpha, air.beta, dynamic_pressure, fin_y, fin_z, x_cg, vehicle.fins)
    to_inertial = transpose(dcm)
    return InertialLoads(*(matvec(to_inertial, force) for force in (tvc_force, aero_force, fin_force)))
