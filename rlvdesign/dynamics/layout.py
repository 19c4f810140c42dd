"""Names and orderings shared by the derivation and the numeric code (no SymPy here).

Vectors of the generated functions carry their components on the last axis
in the orders below; every quantity is in SI units (angles in rad).
"""

#: State of the guidance and simulation models: [m, r_I, v_I, q_B^I, w_B].
STATE_NAMES = ("m", "rx", "ry", "rz", "vx", "vy", "vz", "q1", "q2", "q3", "q4", "wx", "wy", "wz")

#: Control of the guidance model: thrust vector in body axes [N].
GUIDANCE_INPUT_NAMES = ("thrust_x", "thrust_y", "thrust_z")

#: Inputs of the simulation model: delivered thrust [N] and actual deflections [rad].
SIMULATION_INPUT_NAMES = ("thrust", "beta_tvc_y", "beta_tvc_z", "beta_fin_y", "beta_fin_z")

#: Inputs of the control-design model: the deflections [rad].
DEFLECTION_NAMES = SIMULATION_INPUT_NAMES[1:]

#: Wind in the inertial frame (up, east, north) [m/s].
WIND_NAMES = ("wind_x", "wind_y", "wind_z")

#: State of the control-design model: [m, v_B, w_B, phi, theta, psi].
CONTROL_DESIGN_STATE_NAMES = ("m", "vbx", "vby", "vbz", "wx", "wy", "wz", "phi", "theta", "psi")

#: Operating conditions of the control-design model (held fixed): altitude [m],
#: thrust [N], wind [m/s].
CONTROL_DESIGN_CONDITION_NAMES = ("altitude", "thrust", *WIND_NAMES)

#: Vehicle and environment parameters, in the order of ``p``.
PARAMETER_NAMES = (
    "reference_area_m2",
    "nozzle_exit_area_m2",
    "isp_s",
    "pivot_station_m",
    "fin_station_m",
    "fin_lateral_offset_m",
    "fin_area_m2",
    "fin_aspect_ratio",
    "earth_radius_m",
)


def state_span(first: str, last: str, names: tuple[str, ...] = STATE_NAMES) -> slice:
    """The slice of a state from component ``first`` to ``last`` (both included).

    Parameters
    ----------
    first, last : str
        Component names.
    names : tuple of str
        The state's component order (by default :data:`STATE_NAMES`).
    """
    return slice(names.index(first), names.index(last) + 1)


#: Components of the state: 14 of them, the guidance's control 3.
N_STATES, N_CONTROLS = len(STATE_NAMES), len(GUIDANCE_INPUT_NAMES)
#: Mass [kg].
MASS = STATE_NAMES.index("m")
#: Altitude, the up component of r_I [m].
ALTITUDE = STATE_NAMES.index("rx")
#: Vertical velocity, the up component of v_I [m/s].
VERTICAL_VELOCITY = STATE_NAMES.index("vx")
#: Position r_I (up, east, north) [m].
POSITION = state_span("rx", "rz")
#: Its horizontal components (east, north) [m].
HORIZONTAL_POSITION = state_span("ry", "rz")
#: Inertial velocity v_I (up, east, north) [m/s].
VELOCITY = state_span("vx", "vz")
#: Attitude quaternion q_B^I, scalar last.
QUATERNION = state_span("q1", "q4")
#: Body angular rate w_B [rad/s].
RATE = state_span("wx", "wz")
#: Mass [kg] in the control-design state.
CONTROL_DESIGN_MASS = CONTROL_DESIGN_STATE_NAMES.index("m")
#: Body velocity v_B [m/s] in the control-design state.
CONTROL_DESIGN_BODY_VELOCITY = state_span("vbx", "vbz", CONTROL_DESIGN_STATE_NAMES)
#: Euler angles (phi, theta, psi) [rad] in the control-design state.
CONTROL_DESIGN_EULER_ANGLES = state_span("phi", "psi", CONTROL_DESIGN_STATE_NAMES)


def partial_name(output_name: str, argument: int) -> str:
    """Name of the partial of a look-up output with respect to its ``argument``-th argument."""
    return f"d_{output_name}_d{argument}"
