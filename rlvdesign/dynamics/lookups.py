"""Numeric providers of the look-up groups of the derivation (:mod:`.derivation`).

A provider is ``provide(arguments, with_partials) -> (values, partials)``:
``arguments`` are the values of the group's argument expressions (floats or
arrays), ``values`` a tuple with one entry per output, and ``partials`` (when
asked for) ``partials[i][j] = d values[i] / d arguments[j]``. Every value and
partial comes from the model objects of :class:`.physical_models.PhysicalModels`,
so the generated Jacobians are exact for their interpolants.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from .aero_loads import body_coefficients
from .air_data import air_data, flow_angles
from .physical_models import PhysicalModels

Provider = Callable[[tuple, bool], tuple[tuple, Any]]


def _atmosphere(atmosphere) -> Provider:
    def provide(arguments, with_partials):
        (altitude,) = arguments
        if np.ndim(altitude) == 0 and not with_partials:  # the scalar fast path, plain floats
            return (atmosphere.density(altitude), atmosphere.pressure(altitude), atmosphere.speed_of_sound(altitude)), None
        values, slopes = atmosphere.properties(altitude, with_partials)
        return values, None if slopes is None else tuple((slope,) for slope in slopes)

    return provide


def _mass_properties(mass_properties) -> Provider:
    def provide(arguments, with_partials):
        (mass,) = arguments
        values, derivatives = mass_properties.properties(mass, with_partials)
        return values, None if derivatives is None else tuple((d,) for d in derivatives)

    return provide


def _norm(direction_at_zero: tuple[float, float, float]) -> Provider:
    """Euclidean norm of a 3-vector; its gradient at zero is ``direction_at_zero``."""

    def provide(arguments, with_partials):
        if not with_partials:  # the value alone broadcasts by itself
            return (np.sqrt(sum(a * a for a in arguments)),), None
        components = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arguments))
        norm = np.sqrt(sum(c * c for c in components))
        nonzero = norm > 0.0
        safe = np.where(nonzero, norm, 1.0)
        gradient = tuple(np.where(nonzero, c / safe, d) for c, d in zip(components, direction_at_zero))
        return (norm,), (gradient,)

    return provide


def _tail_first_aero(table) -> Provider:
    def provide(arguments, with_partials):
        (mach,) = arguments
        axial, axial_slope = table.tail_first_axial(mach, with_partials)
        if not with_partials:
            return (axial, table.tail_first_xcp(mach)), None
        coefficients, gradients = table.coefficients_and_gradients(math.pi, mach)
        return (axial, coefficients.xcp_m), ((axial_slope,), (gradients.xcp_mach,))

    return provide


def _air_data(arguments, with_partials):
    if not with_partials:
        return flow_angles(*arguments), None
    data = air_data(np.stack(np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arguments)), axis=-1))
    values = (data.airspeed, data.kappa, data.alpha, data.beta)
    gradients = (data.airspeed_gradient, data.kappa_gradient, data.alpha_gradient, data.beta_gradient)
    return values, tuple(tuple(g[..., j] for j in range(3)) for g in gradients)


def _body_aero(table) -> Provider:
    def provide(arguments, with_partials):
        kappa, mach = arguments
        c = body_coefficients(table, kappa, mach, with_partials)
        values = (c.drag_coefficient, c.lift_per_sine, c.xcp_m)
        if not with_partials:
            return values, None
        return values, tuple(zip(c.kappa_partials, c.mach_partials))

    return provide


def providers(models: PhysicalModels) -> dict[str, Provider]:
    """The provider of every look-up group, bound to a set of models."""
    return {
        "atmosphere": _atmosphere(models.atmosphere),
        "mass_properties": _mass_properties(models.mass_properties),
        "speed": _norm((0.0, 0.0, 0.0)),
        "thrust_magnitude": _norm((1.0, 0.0, 0.0)),
        "tail_first_aero": _tail_first_aero(models.aero_table),
        "air_data": _air_data,
        "body_aero": _body_aero(models.aero_table),
    }
