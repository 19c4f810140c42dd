"""PID tuner: analytic loop-shaping seeds, then a bounded search on the worst slack.

python-control has no PID tuner. This one works in two stages on the fast
evaluator (:mod:`.evaluator`), in the coordinates ``[Kp, Ti, Td, Tf]``
(``Ki = Kp/Ti``, ``Kd = Kp Td``), where the design limits are box bounds:

1. **Seeds.** For each crossover frequency ``w_c`` (log-spaced grid), phase
   margin target ``phi_m``, integral time ``Ti = r/w_c`` and derivative filter
   ``Tf = 1/(N w_c)`` (both clipped to their bounds), the PID that puts
   ``L(j w_c)`` at ``1 / (phi_m - 180 deg)`` follows from a 2 x 2 linear solve
   for ``Kp, Kd`` (the frequency-domain design MATLAB's pidtune starts from).
   Seeds with a negative gain are dropped.
2. **Refinement.** The best seeds start a differential-evolution population
   over ``log [Kp, Ti, Td, Tf]`` (``Kp`` and ``Td`` within the seeds' range
   widened by a factor, ``Ti`` and ``Tf`` within their design bounds), scored
   in batches, that maximises the worst normalised requirement slack; a
   bounded Nelder-Mead search polishes the best member. For every feedback
   candidate the setpoint weights ``b, c`` are picked on a coarse grid refined
   locally (they change only the reference response, which is linear in
   them). The search aims at a settling band tightened by
   ``settling_band_guard``: the settling time jumps where an overshoot peak
   touches the band, and a design tuned onto that edge would fail on the
   slightest change; the reported metrics use the true band.

The plant's control sign is taken out first (positive gains then mean negative
feedback) and put back into the returned gains. The result says which
requirement binds and by how much, met or not; nothing is hidden.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.optimize import differential_evolution, minimize

from ..designs import Evaluation, Requirements, Tuning
from .evaluator import LoopEvaluator
from .metrics import LoopMetrics, binding, slacks
from .pid import PidGains
from .plant import SisoPlant

#: Seeds are scored in batches of this many candidates (bounds the memory of
#: the batch of step responses times the grid of setpoint weights).
SEED_BATCH = 16

#: Grid candidates scored per batch by :func:`grid_search`.
GRID_BATCH = 512

#: Fewest members differential evolution works with (random members fill up).
POPULATION_MINIMUM = 5

#: Seed of the evolution's random mutations, fixed so that a regeneration
#: reproduces the committed tables.
EVOLUTION_SEED = 0

#: Local setpoint-weight grid, in coarse grid steps around the best coarse pair.
LOCAL_WEIGHT_FRACTIONS = np.array([-0.5, -0.25, 0.0, 0.25, 0.5])


@dataclass(frozen=True)
class TuningResult:
    """Outcome of tuning one loop.

    Attributes
    ----------
    gains : PidGains
        Tuned controller, with the plant's control sign included.
    metrics : LoopMetrics
        Metrics from the fast evaluator.
    slacks : ndarray, shape (5,)
        Normalised slack per requirement (:data:`.metrics.REQUIREMENTS`).
    evaluations : int
        Feedback candidates scored.
    """

    gains: PidGains
    metrics: LoopMetrics
    slacks: np.ndarray
    evaluations: int

    @property
    def meets_requirements(self) -> bool:
        """All five requirements met (and the loop stable)."""
        return bool(np.all(self.slacks > 0.0) and self.metrics.stable)

    @property
    def binding(self) -> tuple[str, float]:
        """Name and normalised slack of the binding requirement."""
        return binding(self.slacks)


def setpoint_weight_grid(tuning: Tuning) -> np.ndarray:
    """The coarse grid of ``[b, c]`` pairs the tuner tries first, shape (Q, 2)."""
    b = np.linspace(*tuning.setpoint_weight_b, tuning.setpoint_weight_b_count)
    c = np.linspace(*tuning.setpoint_weight_c, tuning.setpoint_weight_c_count)
    return np.stack(np.meshgrid(b, c, indexing="ij"), axis=-1).reshape(-1, 2)


def local_weight_offsets(tuning: Tuning) -> np.ndarray:
    """Offsets of the local grid around the best coarse pair: quarter steps up to half a step."""
    steps = []
    for (low, high), count in ((tuning.setpoint_weight_b, tuning.setpoint_weight_b_count), (tuning.setpoint_weight_c, tuning.setpoint_weight_c_count)):
        spacing = (high - low) / (count - 1) if count > 1 else 0.0
        steps.append(spacing * LOCAL_WEIGHT_FRACTIONS)
    return np.stack(np.meshgrid(*steps, indexing="ij"), axis=-1).reshape(-1, 2)


class WeightSearch:
    """Best setpoint weights of feedback candidates on a set of plants.

    The reference response is linear in ``b`` and ``c``, so one analysis per
    candidate serves every pair: a coarse grid first, then a local grid of
    quarter steps around the best coarse pair (within the weight bounds).
    """

    def __init__(self, evaluators: Sequence[LoopEvaluator], tuning: Tuning):
        self.evaluators = evaluators
        self.coarse = setpoint_weight_grid(tuning)
        self.offsets = local_weight_offsets(tuning)
        self.low = np.array([tuning.setpoint_weight_b[0], tuning.setpoint_weight_c[0]])
        self.high = np.array([tuning.setpoint_weight_b[1], tuning.setpoint_weight_c[1]])

    def __call__(self, coordinates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Best ``[b, c]`` (M, 2) and worst slack over requirements and plants there (M,)."""
        feedback = feedback_gains(coordinates)
        analyses = [e.analyse(feedback) for e in self.evaluators]

        def scores(weights: np.ndarray) -> np.ndarray:
            return np.min(
                [e.weight_slacks(a, weights)[1].min(axis=-1) for e, a in zip(self.evaluators, analyses)], axis=0
            )

        coarse = scores(self.coarse)
        centre = self.coarse[np.argmax(coarse, axis=1)]
        local = np.clip(centre[:, None, :] + self.offsets[None, :, :], self.low, self.high)
        fine = scores(local)
        pick = np.argmax(fine, axis=1)
        rows = np.arange(len(pick))
        return local[rows, pick], fine[rows, pick]


def loop_shaping_seeds(plant: SisoPlant, tuning: Tuning) -> np.ndarray:
    """Analytic PID seeds ``[Kp, Ti, Td, Tf]`` with all gains positive.

    Parameters
    ----------
    plant : SisoPlant
        Plant with its control sign normalised.
    tuning : Tuning
        Seed grids and bounds.

    Returns
    -------
    ndarray, shape (S, 4)
        Rows ``[Kp, Ti, Td, Tf]`` [-, s, s, s].
    """
    crossover = np.geomspace(*tuning.seed_crossover_rad_s, tuning.seed_crossover_count)
    grids = np.meshgrid(
        crossover,
        np.radians(tuning.seed_phase_margin_deg),
        tuning.seed_integral_time_ratio,
        tuning.seed_derivative_filter_ratio,
        indexing="ij",
    )
    wc, pm, ti_ratio, tf_ratio = (g.ravel() for g in grids)
    ti = np.clip(ti_ratio / wc, *tuning.integral_time_s)
    tf_s = np.clip(1.0 / (tf_ratio * wc), *tuning.derivative_filter_time_s)
    target = np.exp(1j * (pm - np.pi)) / plant.frequency_response(wc)
    denominator = 1.0 + (wc * tf_s) ** 2
    # C(j wc) = Kp (1 - j/(wc Ti)) + Kd wc (wc Tf + j) / D  =  target
    a11, a12 = np.ones_like(wc), wc**2 * tf_s / denominator
    a21, a22 = -1.0 / (wc * ti), wc / denominator
    det = a11 * a22 - a12 * a21
    kp = (target.real * a22 - a12 * target.imag) / det
    kd = (a11 * target.imag - a21 * target.real) / det
    seeds = np.column_stack([kp, ti, kd / kp, tf_s])
    keep = (kp > 0.0) & (kd > 0.0)
    return np.unique(seeds[keep], axis=0)


def feedback_gains(coordinates: np.ndarray) -> np.ndarray:
    """``[Kp, Ti, Td, Tf]`` rows to ``[kp, ki, kd, tf_s]`` rows."""
    kp, ti, td, tf_s = np.moveaxis(np.atleast_2d(coordinates), -1, 0)
    return np.stack([kp, kp / ti, kp * td, tf_s], axis=-1)


def worst_case(metrics: Sequence[LoopMetrics]) -> LoopMetrics:
    """Per requirement, the worst of several loops' metrics (stable only if all are)."""
    return LoopMetrics(
        stable=bool(all(m.stable for m in metrics)),
        overshoot_percent=max(m.overshoot_percent for m in metrics),
        settling_time_s=max(m.settling_time_s for m in metrics),
        gain_margin_db=min(m.gain_margin_db for m in metrics),
        phase_margin_deg=min(m.phase_margin_deg for m in metrics),
        min_damping=min(m.min_damping for m in metrics),
    )


@dataclass(frozen=True)
class SearchSpace:
    """What the tuner searches for one loop: signed plants, weight search, seeds and box.

    Attributes
    ----------
    sign : float
        The plants' control sign (taken out of ``signed``, put back into the gains).
    signed : list of SisoPlant
        The plants with positive gains meaning negative feedback.
    search : WeightSearch
        Best setpoint weights and worst slack of feedback candidates.
    seeds : ndarray, shape (S, 4)
        Loop-shaping seeds ``[Kp, Ti, Td, Tf]``.
    log_bounds : ndarray, shape (4, 2)
        Box of the refinement in ``log [Kp, Ti, Td, Tf]``: Kp and Td over the
        seeds' range widened by ``refinement_gain_factor``, Ti and Tf over
        their design bounds.
    """

    sign: float
    signed: list[SisoPlant]
    search: WeightSearch
    seeds: np.ndarray
    log_bounds: np.ndarray

    @classmethod
    def of(
        cls, plants: SisoPlant | Sequence[SisoPlant], requirements: Requirements, evaluation: Evaluation, tuning: Tuning
    ) -> "SearchSpace":
        """The search space of a loop on a plant or on a set of plants (sharing the control sign)."""
        plants = [plants] if isinstance(plants, SisoPlant) else list(plants)
        signs = {p.high_frequency_sign() for p in plants}
        if len(signs) != 1:
            raise ValueError("the plants of one loop must share the control sign")
        sign = signs.pop()
        signed = [p.scaled_input(sign) for p in plants]
        evaluators = [LoopEvaluator(p, requirements, evaluation, tuning.settling_band_guard) for p in signed]
        seeds = np.concatenate([loop_shaping_seeds(p, tuning) for p in signed])
        if seeds.size == 0:
            raise ValueError("no loop-shaping seed has positive gains: widen the seed grids in the tuning settings")
        logs = np.log(seeds)
        widen = np.log(tuning.refinement_gain_factor)
        bounds = np.array(
            [
                (logs[:, 0].min() - widen, logs[:, 0].max() + widen),
                tuple(np.log(tuning.integral_time_s)),
                (logs[:, 2].min() - widen, logs[:, 2].max() + widen),
                tuple(np.log(tuning.derivative_filter_time_s)),
            ]
        )
        return cls(sign, signed, WeightSearch(evaluators, tuning), seeds, bounds)

    def worst_slacks(self, coordinates: np.ndarray, batch: int) -> np.ndarray:
        """Worst slack of every candidate ``[Kp, Ti, Td, Tf]`` row (M,), scored ``batch`` rows at a time."""
        return np.concatenate([self.search(coordinates[i : i + batch])[1] for i in range(0, len(coordinates), batch)])


@dataclass(frozen=True)
class GridSearchResult:
    """Every PID of a log grid over the tuner's box, scored like the tuner scores.

    Attributes
    ----------
    candidates : int
        Feedback designs on the grid.
    meeting : int
        How many meet every requirement (worst slack above 0), with their best
        setpoint weights, on the tuner's tightened settling band.
    best_worst_slack : float
        The largest worst slack on the grid.
    best : ndarray, shape (4,)
        Its ``[Kp, Ti, Td, Tf]`` [-, s, s, s], control sign taken out.
    """

    candidates: int
    meeting: int
    best_worst_slack: float
    best: np.ndarray


def grid_search(
    plants: SisoPlant | Sequence[SisoPlant],
    requirements: Requirements,
    evaluation: Evaluation,
    tuning: Tuning,
    counts: Sequence[int] = (24, 24, 24, 8),
) -> GridSearchResult:
    """Exhaustive check of a loop the tuner could not meet: a log grid over its search box.

    Parameters
    ----------
    plants, requirements, evaluation, tuning
        As for :func:`tune`.
    counts : sequence of 4 int
        Grid points along ``Kp, Ti, Td, Tf``.

    Returns
    -------
    GridSearchResult
    """
    space = SearchSpace.of(plants, requirements, evaluation, tuning)
    axes = [np.exp(np.linspace(low, high, count)) for (low, high), count in zip(space.log_bounds, counts)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    worst = space.worst_slacks(grid, GRID_BATCH)
    best = int(np.argmax(worst))
    return GridSearchResult(len(grid), int(np.count_nonzero(worst > 0.0)), float(worst[best]), grid[best])


def tune(
    plants: SisoPlant | Sequence[SisoPlant],
    requirements: Requirements,
    evaluation: Evaluation,
    tuning: Tuning,
) -> TuningResult:
    """Tune one 2-DOF PID on a plant, or on a set of plants it must all satisfy.

    Parameters
    ----------
    plants : SisoPlant or sequence of SisoPlant
        Actuator command to attitude angle, actuator lag included; with
        several, the worst slack over all of them is maximised (they must share
        the control sign).
    requirements : Requirements
        The five requirements.
    evaluation : Evaluation
        Evaluator settings.
    tuning : Tuning
        Seed grids, bounds, weight grid and search budget.

    Returns
    -------
    TuningResult
        The best design found, whether or not it meets every requirement;
        its metrics are the worst case over the plants.
    """
    space = SearchSpace.of(plants, requirements, evaluation, tuning)
    sign, signed, search, seeds, bounds = space.sign, space.signed, space.search, space.seeds, space.log_bounds

    def worst_slack(coordinates: np.ndarray) -> np.ndarray:
        return search(coordinates)[1]

    scores = space.worst_slacks(seeds, SEED_BATCH)
    logs = np.log(seeds)
    population = logs[np.argsort(scores)[::-1][: tuning.population]]
    rng = np.random.default_rng(EVOLUTION_SEED)
    missing = max(POPULATION_MINIMUM - len(population), 0)
    population = np.vstack([population, rng.uniform(bounds[:, 0], bounds[:, 1], size=(missing, 4))])
    evolved = differential_evolution(
        lambda x: -worst_slack(np.exp(np.atleast_2d(x.T))),
        bounds,
        init=np.clip(population, bounds[:, 0], bounds[:, 1]),
        maxiter=tuning.generations,
        vectorized=True,
        updating="deferred",
        polish=False,
        tol=0.0,
        seed=EVOLUTION_SEED,
    )
    polished = minimize(
        lambda x: -float(worst_slack(np.exp(x)[None, :])[0]),
        evolved.x,
        method="Nelder-Mead",
        bounds=bounds,
        options={"maxfev": tuning.polish_evaluations, "xatol": 1e-4, "fatol": 1e-5},
    )
    best_x = polished.x if polished.fun <= evolved.fun else evolved.x
    evaluations = len(seeds) + len(population) * (evolved.nit + 1) + polished.nfev
    coordinates = np.exp(best_x)[None, :]
    chosen = search(coordinates)[0][0]
    feedback = feedback_gains(coordinates)[0]
    design = np.concatenate([feedback, chosen])[None, :]
    per_plant = [LoopEvaluator(p, requirements, evaluation).evaluate(design) for p in signed]
    metrics = worst_case(
        [LoopMetrics(*(np.asarray(getattr(m, f))[0].item() for f in LoopMetrics.__dataclass_fields__)) for m in per_plant]
    )
    kp, ki, kd, tf_s = feedback
    gains = PidGains(*(float(v) for v in (sign * kp, sign * ki, sign * kd, tf_s, chosen[0], chosen[1])))
    return TuningResult(gains, metrics, slacks(metrics, requirements), evaluations)
