"""A twice continuously differentiable reading of the body aerodynamic table, for the guidance.

The truth model reads :class:`rlvdesign.vehicle.aerodynamics.AeroTable`
bilinearly: its coefficients are continuous, but their slopes jump at every
grid line (every 2.5 deg of alpha_eff in the shipped table). A linearisation
taken on one side of a grid line then mispredicts a step that crosses it, and
the trust region of the successive convexification shrinks at each crossing.
:class:`SplineAeroTable` interpolates the same grid values with bicubic
splines (``scipy.interpolate.RectBivariateSpline``, through every grid value),
so that the guidance model's Jacobians vary continuously. It has the methods
the look-ups read (``coefficients``, ``gradients``, ``tail_first_axial``) and
the arrays :func:`.aero_loads.require_axisymmetric_lift` checks, so it stands
in for the table in :class:`.physical_models.PhysicalModels`.

Outside the Mach range the coefficients are held at the edge and their Mach
slopes are 0, as for the bilinear table; alpha_eff always lies in [0, pi].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import RectBivariateSpline

from ..vehicle.aerodynamics import AeroCoefficients, AeroGradients, AeroTable

#: Polynomial degree of the splines along each axis (fewer along an axis with few nodes).
SPLINE_DEGREE = 3


class SplineAeroTable:
    """Bicubic-spline interpolation of the grid values of an
    :class:`~rlvdesign.vehicle.aerodynamics.AeroTable`.

    Parameters
    ----------
    table : AeroTable
        The bilinear table (possibly ``scaled``); its grid values are interpolated.

    Attributes
    ----------
    table : AeroTable
    alpha_rad, mach, cd, cl, xcp_m : ndarray
        The table's grid and values.
    source : str
    """

    def __init__(self, table: AeroTable):
        self.table = table
        self.alpha_rad, self.mach = table.alpha_rad, table.mach
        self.cd, self.cl, self.xcp_m = table.cd, table.cl, table.xcp_m
        self.source = table.source
        degrees = {"kx": min(SPLINE_DEGREE, self.alpha_rad.size - 1), "ky": min(SPLINE_DEGREE, self.mach.size - 1)}
        self._splines = tuple(RectBivariateSpline(self.alpha_rad, self.mach, v, **degrees) for v in (self.cd, self.cl, self.xcp_m))

    def _points(self, alpha_eff_rad: ArrayLike, mach: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        alpha, mach = np.broadcast_arrays(np.asarray(alpha_eff_rad, dtype=float), np.asarray(mach, dtype=float))
        held = np.clip(mach, self.mach[0], self.mach[-1])
        return np.clip(alpha, self.alpha_rad[0], self.alpha_rad[-1]), held, held == mach

    def coefficients(self, alpha_eff_rad: ArrayLike, mach: ArrayLike) -> AeroCoefficients:
        """``cd``, ``cl``, ``xcp_m`` at ``(alpha_eff [rad], M)``, arrays shaped like the broadcast inputs."""
        alpha, mach, _ = self._points(alpha_eff_rad, mach)
        return AeroCoefficients(*(spline.ev(alpha, mach) for spline in self._splines))

    def gradients(self, alpha_eff_rad: ArrayLike, mach: ArrayLike) -> AeroGradients:
        """Partial derivatives of :meth:`coefficients` in alpha_eff [1/rad] and Mach [-]."""
        alpha, mach, inside = self._points(alpha_eff_rad, mach)
        along_alpha = tuple(spline.ev(alpha, mach, dx=1) for spline in self._splines)
        along_mach = tuple(np.where(inside, spline.ev(alpha, mach, dy=1), 0.0) for spline in self._splines)
        return AeroGradients(*along_alpha, *along_mach)

    def coefficients_and_gradients(self, alpha_eff_rad: ArrayLike, mach: ArrayLike) -> tuple[AeroCoefficients, AeroGradients]:
        """:meth:`coefficients` and :meth:`gradients` together, as the bilinear table offers them."""
        return self.coefficients(alpha_eff_rad, mach), self.gradients(alpha_eff_rad, mach)

    def tail_first_xcp(self, mach: ArrayLike) -> np.ndarray:
        """Centre of pressure tail-first, :meth:`coefficients` ``(pi, mach).xcp_m`` [m]."""
        alpha, mach, _ = self._points(np.pi, mach)
        return self._splines[2].ev(alpha, mach)

    def tail_first_axial(self, mach: ArrayLike, with_slope: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """The table's own ``c_ax(M)`` and slope (already C1; see
        :meth:`rlvdesign.vehicle.aerodynamics.AeroTable.tail_first_axial`)."""
        return self.table.tail_first_axial(mach, with_slope)
