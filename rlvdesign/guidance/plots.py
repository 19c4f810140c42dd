"""Plots of a guidance solution: trajectory, thrust, attitude, constraints, convergence.

Each function draws on a Matplotlib axes it is given (or a new figure) and
returns the figure, so the book and ``rlvdesign guide --plot`` share them.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..dynamics.layout import ALTITUDE, HORIZONTAL_POSITION, MASS, POSITION, QUATERNION, RATE
from .guidance import Guidance
from .landing import body_axis
from .result import GuidanceResult


def trajectory(result: GuidanceResult):
    """Altitude against north and east distance, with the body axis drawn along."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    r = result.states[:, POSITION]
    axis = body_axis(result.states[:, QUATERNION])
    span = float(np.ptp(r[:, 0])) * 0.04
    for ax, column, name in ((axes[0], 2, "north"), (axes[1], 1, "east")):
        ax.plot(r[:, column] / 1e3, r[:, 0] / 1e3, "-o", ms=2)
        every = slice(None, None, max(1, len(r) // 15))
        ax.quiver(r[every, column] / 1e3, r[every, 0] / 1e3, axis[every, column], axis[every, 0],
                  angles="xy", scale_units="xy", scale=1e3 / span, width=0.003, color="C1")
        ax.set_xlabel(f"{name} [km]")
        ax.set_ylabel("altitude [km]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True)
    axes[0].set_title("trajectory (orange: body axis)")
    fig.tight_layout()
    return fig


def thrust_and_attitude(result: GuidanceResult):
    """Thrust magnitude, gimbal angle and the pitch/yaw reference against time."""
    t = np.linspace(result.times_s[0], result.times_s[-1], 400)
    ref = result.reference(t)
    gimbal = np.degrees(np.arccos(np.clip(ref.thrust_body_n[:, 0] / np.maximum(ref.thrust_n, 1e-9), -1.0, 1.0)))
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axes[0].plot(t, ref.thrust_n / 1e3)
    axes[0].set_ylabel("||T|| [kN]")
    axes[1].plot(t, gimbal)
    axes[1].set_ylabel("gimbal [deg]")
    axes[2].plot(t, np.degrees(ref.theta_rad), label="theta (pitch)")
    axes[2].plot(t, np.degrees(ref.psi_rad), label="psi (yaw)")
    axes[2].set_ylabel("attitude [deg]")
    axes[2].set_xlabel("flight time [s]")
    axes[2].legend()
    for ax in axes:
        ax.grid(True)
    fig.tight_layout()
    return fig


def constraint_activity(result: GuidanceResult, guidance: Guidance):
    """Each path constraint's value against its bound at the nodes."""
    s = guidance.settings.constraints
    x, u, t = result.states, result.controls, result.times_s
    problem = guidance.problem(x[0], attitude_fixed=True)
    thrust = np.linalg.norm(u, axis=1)
    lateral = np.linalg.norm(x[:, HORIZONTAL_POSITION] - guidance.target_position_m[1:], axis=1)
    height = x[:, ALTITUDE] - guidance.target_position_m[0]
    rows = [
        ("mass [t]", x[:, MASS] / 1e3, guidance.dry_mass_kg / 1e3, "min"),
        ("glide slope elevation [deg]", np.degrees(np.arctan2(height, lateral)), s.glide_slope_deg, "min"),
        ("tilt [deg]", np.degrees(np.arccos(np.clip(body_axis(x[:, QUATERNION])[:, 0], -1, 1))), s.max_tilt_deg, "max"),
        ("||w|| [deg/s]", np.degrees(np.linalg.norm(x[:, RATE], axis=1)), s.max_angular_rate_deg_s, "max"),
        ("gimbal [deg]", np.degrees(np.arccos(np.clip(u[:, 0] / np.maximum(thrust, 1e-9), -1, 1))), s.max_gimbal_deg, "max"),
        ("||T|| [kN]", thrust / 1e3, (s.thrust_min_n / 1e3, s.thrust_max_n / 1e3), "both"),
        ("Q [kPa]", problem.dynamic_pressure(x) / 1e3, s.max_dynamic_pressure_pa / 1e3, "max"),
    ]
    fig, axes = plt.subplots(math.ceil(len(rows) / 2), 2, figsize=(10, 8), sharex=True)
    for ax, (label, value, bound, kind) in zip(axes.flat, rows):
        ax.plot(t, value, "-o", ms=2)
        for b in np.atleast_1d(bound):
            ax.axhline(b, color="r", ls="--", lw=1)
        ax.set_ylabel(label)
        ax.grid(True)
    for ax in axes.flat[len(rows) :]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("flight time [s]")
    fig.tight_layout()
    return fig


def convergence(results: dict[str, GuidanceResult]):
    """Cost, ||nu||_1 and trust-region radius per iteration for one or more runs."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for label, result in results.items():
        it = [h.index for h in result.history]
        axes[0].plot(it, [-h.terminal_cost * result.states[0, MASS] for h in result.history], "-o", ms=3, label=label)
        axes[1].semilogy(it, [max(h.virtual_control_norm, 1e-16) for h in result.history], "-o", ms=3, label=label)
        axes[2].semilogy(it, [h.radius if np.isfinite(h.radius) else h.step_size for h in result.history], "-o", ms=3, label=label)
    axes[0].set_ylabel("final mass of the reference [kg]")
    axes[1].set_ylabel("||nu||_1 (scaled)")
    axes[2].set_ylabel("trust region (radius, or step for the soft one)")
    for ax in axes:
        ax.set_xlabel("iteration")
        ax.grid(True)
        ax.legend()
    fig.tight_layout()
    return fig


def save_all(result: GuidanceResult, guidance: Guidance, folder: Path) -> list[Path]:
    """Write every plot of a solution as PNG into ``folder``; returns the paths."""
    folder.mkdir(parents=True, exist_ok=True)
    figures = {
        "trajectory": trajectory(result),
        "thrust_attitude": thrust_and_attitude(result),
        "constraints": constraint_activity(result, guidance),
        "convergence": convergence({"SCvx": result}),
    }
    paths = []
    for name, fig in figures.items():
        path = folder / f"guidance_{name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths
