"""Plant limits of a loop closed on the attitude angle: why a tuned loop misses.

When the tuner's best design misses a requirement, the miss is either the
tuner's (a better PID exists) or the plant's. Two plant properties decide it
for every controller of the PID family, whatever its gains:

* **Parity interlacing** (Youla, Bongiorno and Lu 1974). A PID is
  ``C(s) = C'(s) / s`` with ``C'`` stable (its only other pole is the
  derivative filter's, ``-1/Tf``), so it stabilises ``P`` only if the stable
  ``C'`` stabilises ``P / s``. A plant is stabilisable by a stable controller
  exactly when between every pair of its real zeros in the closed right half
  plane (infinity included) lies an even number of real poles. A real
  unstable zero with an odd number of real poles between it and the next such
  zero (or infinity) therefore rules out every PID: the closed loop is
  unstable whatever the gains.
* **Zero dynamics.** As the loop gain at a frequency grows, closed-loop poles
  there move onto the plant's zeros: the zeros are the motion left when the
  angle is held exactly (here the slow translational modes with the attitude
  fixed). A PID has unbounded gain at low frequency, so the slow closed-loop
  poles of any design fast enough to settle in a second sit on the slow plant
  zeros. When such a zero is damped below the requirement's floor, a loop
  closed on the angle alone cannot meet the floor: the diagnosis checks that
  the stored design's least-damped closed-loop pole is on such a zero.

:func:`plant_limit` returns a sentence naming the limit and its numbers, or
``None`` when neither applies (the miss is then the tuner's best, not shown to
be out of reach).
"""

from __future__ import annotations

from typing import Sequence

import control
import numpy as np

from .pid import PidGains
from .plant import SisoPlant

#: Imaginary part [rad/s], relative to the magnitude, below which a root is real.
REAL_ROOT_TOLERANCE = 1e-8

#: Distance from a zero, relative to its magnitude, within which a closed-loop
#: pole "sits on" it.
ZERO_PROXIMITY = 0.1


def damping(root: complex) -> float:
    """Damping ratio of a root (1 on the negative real axis, negative when unstable)."""
    magnitude = abs(root)
    return 1.0 if magnitude == 0.0 else float(-root.real / magnitude)


def _real_roots(roots: np.ndarray) -> np.ndarray:
    scale = np.maximum(np.abs(roots), 1.0)
    return np.sort(roots[np.abs(roots.imag) <= REAL_ROOT_TOLERANCE * scale].real)


def interlacing_violation(plant: SisoPlant) -> str | None:
    """Why no PID stabilises the plant, or None when the parity test allows one.

    Parameters
    ----------
    plant : SisoPlant
        Strictly proper plant (a zero at infinity).

    Returns
    -------
    str or None
        The unstable real zero, the odd set of real poles of ``P / s`` between
        it and the next unstable real zero or infinity.
    """
    zeros = _real_roots(plant.zeros())
    unstable_zeros = zeros[zeros >= 0.0]
    poles = np.concatenate([_real_roots(plant.poles()), [0.0]])
    bounds = list(unstable_zeros) + [np.inf]
    for low, high in zip(bounds[:-1], bounds[1:]):
        between = poles[(poles > low) & (poles < high)]
        if between.size % 2:
            upper = "infinity" if np.isinf(high) else f"{high:+.3g} rad/s"
            listed = ", ".join(f"{p:+.3g}" for p in between)
            return (
                f"real unstable zero {low:+.3g} rad/s with {between.size} real pole(s) of P/s ({listed} rad/s) "
                f"between it and {upper}: no PID stabilises the plant (parity interlacing)"
            )
    return None


def zero_dynamics_limit(plant: SisoPlant, gains: PidGains, min_damping: float) -> str | None:
    """The plant zero that holds the loop's least-damped pole below the floor, if any.

    Parameters
    ----------
    plant : SisoPlant
        Plant, signed as the gains expect.
    gains : PidGains
        The stored design.
    min_damping : float
        Closed-loop damping floor [-].

    Returns
    -------
    str or None
        The closed-loop pole, the zero it sits on and that zero's damping.
    """
    closed = control.feedback(control.series(gains.feedback_tf(), plant.to_control()), 1)
    poles = np.asarray(closed.poles())
    least = poles[np.argmin([damping(p) for p in poles])]
    if damping(least) >= min_damping:
        return None
    for zero in plant.zeros():
        if damping(zero) < min_damping and abs(least - zero) <= ZERO_PROXIMITY * abs(zero):
            return (
                f"closed-loop pole {least:.3g} sits on the plant zero {zero:.3g} rad/s (damping "
                f"{damping(zero):.3f} < {min_damping:g}): the motion with the angle held, which a loop on "
                "the angle cannot damp"
            )
    return None


def plant_limit(
    plants: Sequence[SisoPlant], gains: PidGains, min_damping: float, names: Sequence[str] | None = None
) -> str | None:
    """The plant limit behind a missed requirement, over the plants of a loop.

    Parameters
    ----------
    plants : sequence of SisoPlant
        The loop's plants (the design must hold on each).
    gains : PidGains
        The stored design.
    min_damping : float
        Closed-loop damping floor [-].
    names : sequence of str, optional
        What each plant is (its actuator), prefixed to the finding.

    Returns
    -------
    str or None
        The first limit found; None when neither limit applies.
    """
    for index, plant in enumerate(plants):
        found = interlacing_violation(plant) or zero_dynamics_limit(plant, gains, min_damping)
        if found:
            return found if names is None else f"{names[index]} plant: {found}"
    return None
