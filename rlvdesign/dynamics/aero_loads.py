"""Aerodynamic force and moment laws of the body: table model (8)-(10), spherical (22)-(23).

Both laws are backend-generic (arithmetic on component tuples only), so the
SymPy derivation and the numeric code call the same functions. Coefficients
are inputs: numerically they come from :class:`rlvdesign.vehicle.aerodynamics.AeroTable`
through :func:`body_coefficients` / ``AeroTable.tail_first_axial``; in the
derivation they are opaque symbols whose partial derivatives are supplied by the
same functions (chain rule through the interpolant).

Table model, paper eqs. (8)-(10), written so that it is smooth in tail-first flight
-----------------------------------------------------------------------------
With the air-relative velocity ``v = v_air,B = R_B^I (v_I - w_I) = [u, v_y, v_z]``,
``V = |v|``, ``v_hat = v / V`` and the drag and lift conventions of the table
(drag along ``-v_hat``, lift along the part of x_B normal to ``v``)::

    F_B = Q S_ref (-C_D v_hat + C_L l_hat),   l_hat = (e_x - kappa v_hat) / sin(alpha_t)
        = (rho S_ref / 2) (-C_D V v + Lambda (V^2 e_x - u v)),
    M_B = (x_CP - x_CG) e_x x F_B,

where ``kappa = cos(alpha_t) = u / V`` and ``alpha_t`` in [0, pi] is the total
angle between x_B and the air-relative velocity (0 nose-first, pi tail-first),
the table's ``alpha_eff``, and ``Lambda = C_L / sin(alpha_t)`` is the lift per
unit crossflow sine.

Why this form. The paper's angles ``alpha = atan2(v_z, u)``,
``beta = asin(v_y / V)``, ``alpha_eff = sqrt(alpha^2 + beta^2)`` and the wind-axis
rotation (8) are singular exactly where the booster flies: tail-first
(``alpha = +-pi``), with ``beta = 0`` in pitch-plane flight. ``atan2`` jumps by
2 pi there, ``sqrt(alpha^2 + beta^2)`` has a cone point at the origin of
``(alpha, beta)`` and exceeds pi when ``|alpha|`` is near pi and ``beta != 0``,
and the lift direction is 0/0 when the velocity is along the axis. Written as
above,

* the force is a polynomial in ``v`` given ``V`` and the coefficients: no angle
  and no direction vector appears;
* the coefficients are functions of ``kappa = u / V`` (and of Mach), which is
  smooth in the state; their partial derivatives with respect to ``kappa`` are
  ``dC/dkappa = -(dC/dalpha_t) / sin(alpha_t)`` and enter the Jacobians
  multiplied by ``d kappa / d v = (V^2 e_x - u v) / V^3``, which vanishes like
  ``sin(alpha_t)`` along the crossflow and like ``sin^2(alpha_t)`` along ``u``;
* ``C_L`` vanishes at both ends of the table (by symmetry of the body), so
  ``Lambda`` is finite there: its limit is ``dC_L/dalpha_t / cos(alpha_t)``
  (L'Hopital), and the crossflow force ``-(rho S / 2) (C_D V + Lambda u) (0, v_y, v_z)``
  is continuously differentiable through tail-first flight, with the Jacobian
  ``-(rho S / 2) (C_D V + Lambda u)`` times the identity on the crossflow there.

One kink remains, and it belongs to the data: the bilinear table has a
non-zero slope ``dC_D/dalpha_t`` at 180 deg (0.083 per rad for the shipped
table), so the axial force has a cone-shaped kink of that size in the crossflow
angle at exactly tail-first flight. Its Jacobian there is taken as the
symmetric value, zero (what central differences give); away from that single
direction every Jacobian is exact for the interpolant.

Relation to the paper. For pitch-plane flight (``beta = 0``) with
``0 < alpha < pi`` this is the paper's (10) exactly, once the sign typo in the
third row of (8) is fixed (``[-sin(alpha), 0, cos(alpha)]``; the printed
``+sin(alpha)`` makes the matrix non-orthogonal). Elsewhere it departs from the
paper in two deliberate ways, both demanded by the axial symmetry of the body:
the table is read at the total angle ``alpha_t = acos(u / V)`` rather than at
``sqrt(alpha^2 + beta^2)``, and the lift lies in the plane of x_B and the
velocity (the table's convention) rather than in the body x-z plane.

Spherical model, paper eqs. (22)-(23), for the guidance
--------------------------------------------------------
::

    A_B = -(rho S_ref / 2) |v_I| c_ax(M) R_B^I v_I,      c_ax(M) = C_D(pi, M),
    M_A,B = (x_CP - x_CG) e_x x A_B,

with ``x_CP`` the table's centre of pressure in tail-first flight,
``x_CP(pi, M)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ..vehicle.vector_components import Vector3, moment_about_station

if TYPE_CHECKING:
    from ..vehicle.aerodynamics import AeroTable

#: Below this sine of the total angle the flow is taken as exactly axial: the
#: coefficients take their end limits and the partials that multiply vanishing
#: factors are set to zero (a numerical guard against 0/0, not a model choice).
AXIAL_FLOW_SINE = 1e-12


def table_aero_loads_body(
    v_air_body: Vector3,
    airspeed: Any,
    density: Any,
    drag_coefficient: Any,
    lift_per_sine: Any,
    xcp_m: Any,
    x_cg_m: Any,
    reference_area_m2: Any,
) -> tuple[Vector3, Vector3]:
    """Body aerodynamic force and moment from the table, paper eqs. (8)-(10).

    Backend-generic (arithmetic only). See the module docstring for the form.

    Parameters
    ----------
    v_air_body : tuple of 3
        Air-relative velocity in body axes ``R_B^I (v_I - w_I)`` [m/s].
    airspeed : float, array or expression
        ``V = |v_air_body|`` [m/s].
    density : float, array or expression
        Air density [kg/m^3].
    drag_coefficient : float, array or expression
        ``C_D(alpha_t, M)`` [-].
    lift_per_sine : float, array or expression
        ``Lambda = C_L(alpha_t, M) / sin(alpha_t)`` [-] (:func:`body_coefficients`).
    xcp_m, x_cg_m : float, array or expression
        Centre-of-pressure and centre-of-gravity stations [m from the base].
    reference_area_m2 : float or expression
        S_ref [m^2].

    Returns
    -------
    force : tuple of 3
        F_aero,B [N].
    moment : tuple of 3
        M_aero,B about the centre of gravity [N m].
    """
    half_rho_s = density * reference_area_m2 / 2
    axial_speed = v_air_body[0]
    normal_basis = (airspeed**2 - axial_speed * v_air_body[0], -axial_speed * v_air_body[1], -axial_speed * v_air_body[2])
    force = tuple(
        half_rho_s * (-drag_coefficient * airspeed * component + lift_per_sine * basis)
        for component, basis in zip(v_air_body, normal_basis)
    )
    return force, moment_about_station((xcp_m, 0, 0), x_cg_m, force)


def spherical_aero_loads_body(
    v_body: Vector3,
    speed: Any,
    density: Any,
    axial_coefficient: Any,
    xcp_m: Any,
    x_cg_m: Any,
    reference_area_m2: Any,
) -> tuple[Vector3, Vector3]:
    """Spherical aerodynamic force and moment of the guidance model, eqs. (22)-(23).

    Backend-generic (arithmetic only).

    Parameters
    ----------
    v_body : tuple of 3
        ``R_B^I v_I`` [m/s] (no wind in the guidance model).
    speed : float, array or expression
        ``|v_I|`` [m/s].
    density : float, array or expression
        Air density [kg/m^3].
    axial_coefficient : float, array or expression
        ``c_ax(M) = C_D(pi, M)`` [-].
    xcp_m, x_cg_m : float, array or expression
        Centre-of-pressure and centre-of-gravity stations [m from the base].
    reference_area_m2 : float or expression
        S_ref [m^2].

    Returns
    -------
    force : tuple of 3
        A_B [N], anti-parallel to the velocity.
    moment : tuple of 3
        M_A,B about the centre of gravity [N m].
    """
    factor = -density * reference_area_m2 * speed * axial_coefficient / 2
    force = tuple(factor * component for component in v_body)
    return force, moment_about_station((xcp_m, 0, 0), x_cg_m, force)


# ---------------------------------------------------------------------------
# numeric inputs of the table law
# ---------------------------------------------------------------------------


class BodyCoefficients(NamedTuple):
    """Inputs of :func:`table_aero_loads_body` and their partial derivatives."""

    drag_coefficient: np.ndarray
    """C_D [-]."""
    lift_per_sine: np.ndarray
    """Lambda = C_L / sin(alpha_t) [-]."""
    xcp_m: np.ndarray
    """x_CP [m]."""
    kappa_partials: tuple[np.ndarray, np.ndarray, np.ndarray] | None
    """d(C_D, Lambda, x_CP) / d kappa at constant Mach (None when not asked for)."""
    mach_partials: tuple[np.ndarray, np.ndarray, np.ndarray] | None
    """d(C_D, Lambda, x_CP) / d M at constant kappa (None when not asked for)."""


def require_axisymmetric_lift(table: AeroTable) -> None:
    """Check that the lift vanishes in axial flow, as it must for an axisymmetric body.

    Raises
    ------
    ValueError
        When ``cl`` at 0 or 180 deg is not zero: ``Lambda = C_L / sin(alpha_t)``
        would be infinite in axial flow.
    """
    ends = np.abs(table.cl[[0, -1]])
    if np.any(ends > 1e-9 * max(1.0, float(np.abs(table.cl).max()))):
        raise ValueError(f"{table.source}: cl must vanish at alpha_eff = 0 and 180 deg for an axisymmetric body")


def body_coefficients(table: AeroTable, kappa, mach, with_partials: bool = True) -> BodyCoefficients:
    """Coefficients of the table law at ``(kappa, M)`` and their partials in ``(kappa, M)``.

    The table is read at ``alpha_t = acos(kappa)``. Chain rule through the
    bilinear interpolant: ``d/dkappa = -(d/dalpha_t) / sin(alpha_t)``.
    At exactly axial flow (``sin(alpha_t) < AXIAL_FLOW_SINE``) ``Lambda`` takes
    its limit ``dC_L/dalpha_t / cos(alpha_t)`` and the partials are set to zero:
    there they multiply factors that vanish (module docstring).

    Parameters
    ----------
    table : AeroTable
        Body aerodynamic table (possibly ``scaled`` for dispersions).
    kappa : float or array
        ``cos(alpha_t) = u / V`` [-] (:mod:`rlvdesign.dynamics.air_data`).
    mach : float or array
        Mach number [-].
    with_partials : bool
        Whether to compute the partials (``None`` otherwise).

    Returns
    -------
    BodyCoefficients
        The table must satisfy :func:`require_axisymmetric_lift`.
    """
    total_angle = np.arccos(np.clip(kappa, -1.0, 1.0))
    sine = np.sin(total_angle)
    axial_flow = sine < AXIAL_FLOW_SINE
    safe_sine = np.where(axial_flow, 1.0, sine)
    cosine = np.cos(total_angle)
    if with_partials or np.any(axial_flow):
        coefficients, gradients = table.coefficients_and_gradients(total_angle, mach)
    else:
        coefficients, gradients = table.coefficients(total_angle, mach), None
    lift_per_sine = coefficients.cl / safe_sine
    if np.any(axial_flow):
        lift_per_sine = np.where(axial_flow, gradients.cl_alpha / cosine, lift_per_sine)
    if not with_partials:
        return BodyCoefficients(coefficients.cd, lift_per_sine, coefficients.xcp_m, None, None)
    lift_per_sine_alpha = (gradients.cl_alpha * sine - coefficients.cl * cosine) / safe_sine**2

    def per_kappa(alpha_partial):
        return np.where(axial_flow, 0.0, -alpha_partial / safe_sine)

    return BodyCoefficients(
        coefficients.cd,
        lift_per_sine,
        coefficients.xcp_m,
        (per_kappa(gradients.cd_alpha), per_kappa(lift_per_sine_alpha), per_kappa(gradients.xcp_alpha)),
        (gradients.cd_mach, np.where(axial_flow, 0.0, gradients.cl_mach / safe_sine), gradients.xcp_mach),
    )
