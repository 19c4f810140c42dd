"""Aerodynamic homotopy: reach the guidance problem with the truth aerodynamics from the paper's.

A cold SCvx solve with the table aerodynamics and fins (``aerodynamics =
"table+fins"``) stalls with a large virtual control: its strong
weathervane moment couples attitude and trajectory from the first
iteration. The paper's spherical model (22)-(23) converges from the
point-mass guess. The homotopy solves the spherical problem first, then
a sequence of problems whose dynamics blend the two models,

``f_w(x, u) = (1 - w) f_spherical(x, u) + w f_target(x, u)``,

for the weights ``w`` of ``homotopy_weights`` in ``designs/guidance.toml``
(ending at 1, the target model itself), each warm-started from the last
feasible solution. Blending the rates blends the Jacobians the same way,
so every step is an exact SCvx problem of its own.
"""

from __future__ import annotations

import numpy as np

from .problem import Dynamics


class BlendedDynamics:
    """``(1 - w) f_start + w f_end`` and its Jacobians (the :class:`~.problem.Dynamics` protocol).

    Parameters
    ----------
    start, end : Dynamics
        Models with the same states and controls.
    weight : float
        ``w`` in [0, 1]: 0 is ``start``, 1 is ``end``.

    Raises
    ------
    ValueError
        For a weight outside [0, 1] or models of different sizes.
    """

    def __init__(self, start: Dynamics, end: Dynamics, weight: float):
        if not 0.0 <= weight <= 1.0:
            raise ValueError(f"homotopy weight {weight!r} outside [0, 1]")
        if (start.n_states, start.n_controls) != (end.n_states, end.n_controls):
            raise ValueError("blended models must have the same states and controls")
        self.start, self.end, self.weight = start, end, float(weight)
        self.n_states, self.n_controls = end.n_states, end.n_controls

    def rates(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``f`` of the blend alone (no Jacobians): what the interval propagation needs."""
        if self.weight == 0.0:
            return self.start.rates(x, u)
        if self.weight == 1.0:
            return self.end.rates(x, u)
        return (1.0 - self.weight) * self.start.rates(x, u) + self.weight * self.end.rates(x, u)

    def evaluate(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(f, A, B)`` of the blend at stacked nodes (see :meth:`.problem.Dynamics.evaluate`)."""
        if self.weight == 0.0:
            return self.start.evaluate(x, u)
        if self.weight == 1.0:
            return self.end.evaluate(x, u)
        w = self.weight
        return tuple((1.0 - w) * a + w * b for a, b in zip(self.start.evaluate(x, u), self.end.evaluate(x, u)))
