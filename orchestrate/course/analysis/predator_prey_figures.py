"""Figures of the predator-prey analysis: phase portrait, populations, fishing runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from fmus.runtime import predator_prey as pp

from . import formatting as fmt
from .orbits import REPORT_FISHING_RATES, REPORT_WINDOW, orbit, report_fishing_runs
from .predator_prey import PredatorPreyAnalysis
from ...plotting import legend_outside
from .style import COLORS, new_figure, save

MARKERS = {"saddle": "X", "center": "o", "stable focus": "o", "unstable focus": "o",
           "stable node": "s", "unstable node": "s", "degenerate": "D"}


def _box(a: PredatorPreyAnalysis, orbits: list[np.ndarray]) -> tuple[float, float]:
    xs = [x for x in orbits if x.size]
    top1 = max([float(np.max(x[0])) for x in xs] + [e.point[0] for e in a.equilibria]) * 1.15
    top2 = max([float(np.max(x[1])) for x in xs] + [e.point[1] for e in a.equilibria]) * 1.15
    return max(top1, 1.0), max(top2, 1.0)


def phase_portrait(a: PredatorPreyAnalysis, directory: Path, prefix: str) -> str:
    """Vector field, nullclines, equilibria and orbits in the (x1, x2) plane."""
    return save(phase_portrait_figure(a), directory, f"{prefix}_phase_portrait.png")


def phase_portrait_figure(a: PredatorPreyAnalysis) -> Figure:
    """The figure of :func:`phase_portrait`."""
    p, u = a.parameters, a.fishing
    co = a.equilibrium("coexistence") if any(e.name == "coexistence" for e in a.equilibria) else None
    curves = []
    if u == 0.0:
        starts = [a.initial_state]
        if co is not None:
            starts += [(co.point[0] * (1 + e), co.point[1]) for e in (0.15, 0.35, 0.6)]
        period = (a.small_oscillation_period or 5.0) * 1.6
        for x0 in starts:
            curves.append((x0, orbit(p, x0, period, 0.0)[1]))
    else:
        start = tuple(a.equilibrium("coexistence", forced=False).point) if co is not None else a.initial_state
        t_spiral, spiral = orbit(p, start, 600.0, u, 60000)
        curves.append((start, spiral))
    x1_max, x2_max = _box(a, [c for _, c in curves])
    figure, axes = new_figure(1, 1, (11.0 if u > 0 else 10.5, 6.5))
    ax = axes[0, 0]
    g1, g2 = np.meshgrid(np.linspace(1e-3, x1_max, 24), np.linspace(1e-3, x2_max, 24))
    f = np.array([[pp.derivatives([x, y], u, p) for x, y in zip(r1, r2)] for r1, r2 in zip(g1, g2)])
    speed = np.hypot(f[..., 0], f[..., 1])
    ax.quiver(g1, g2, f[..., 0] / (speed + 1e-300), f[..., 1] / (speed + 1e-300), np.log10(speed + 1e-12),
              cmap="Greys", alpha=0.55, angles="xy", pivot="mid", width=0.0025)
    h1, h2 = np.meshgrid(np.linspace(1e-3, x1_max, 300), np.linspace(1e-3, x2_max, 300))
    fine = np.vectorize(lambda x, y, i: pp.derivatives([x, y], u, p)[i])
    ax.contour(h1, h2, fine(h1, h2, 0), levels=[0.0], colors=[COLORS["x1"]], linestyles="--", linewidths=1.3)
    ax.contour(h1, h2, fine(h1, h2, 1), levels=[0.0], colors=[COLORS["x2"]], linestyles="--", linewidths=1.3)
    ax.plot([], [], "--", color=COLORS["x1"], label="prey nullcline x1' = 0")
    ax.plot([], [], "--", color=COLORS["x2"], label="predator nullcline x2' = 0")
    for i, (x0, x) in enumerate(curves):
        label = f"orbit from ({fmt.number(x0[0], 3)}, {fmt.number(x0[1], 3)})"
        if u > 0:
            segments = np.stack([x[:, :-1].T, x[:, 1:].T], axis=1)
            lines = LineCollection(segments, array=t_spiral[:-1], cmap="viridis", linewidths=0.7)
            ax.add_collection(lines)
            figure.colorbar(lines, ax=ax, label=f"time along the orbit from {label[11:]} [month]")
        else:
            ax.plot(x[0], x[1], lw=1.3 if i == 0 else 1.0, alpha=0.9, label=label)
        start = "start points" if len(curves) > 1 else f"start {label[11:]}"
        ax.plot([x0[0]], [x0[1]], ".", color="k", label=start if i == 0 else None)
    for e in a.equilibria:
        if not e.physical:
            continue
        filled = e.classification.startswith("stable") or e.classification == "saddle"
        ax.scatter([e.point[0]], [e.point[1]], s=90, marker=MARKERS[e.classification], zorder=5,
                   facecolors="k" if filled else "white", edgecolors="k",
                   label=f"{e.name} ({fmt.number(e.point[0], 3)}, {fmt.number(e.point[1], 3)}): "
                         f"{e.classification}")
    ax.set_xlim(0, x1_max)
    ax.set_ylim(0, x2_max)
    ax.set_xlabel("prey x1 [thousand]")
    ax.set_ylabel("predator x2 [thousand]")
    legend_outside(ax)
    title = (f"fishing u = {fmt.number(u)} with v1 = {fmt.number(p['v1'])}, v2 = "
             f"{fmt.number(p['v2'])} thousand/month: orbits spiral out" if u > 0
             else "no fishing: closed orbits (V constant)")
    ax.set_title(f"Predator-prey ({a.set_name}) phase portrait,\n{title}")
    return figure


def populations(a: PredatorPreyAnalysis, directory: Path, prefix: str) -> str:
    """Populations over 12 months from x0 (report Figure 2-4) with the equilibrium levels."""
    t, x = orbit(a.parameters, a.initial_state, 12.0, a.fishing, 1200)
    figure, axes = new_figure(1, 1, (8.0, 4.2))
    ax = axes[0, 0]
    ax.plot(t, x[0], color=COLORS["x1"], lw=1.6, label="prey x1")
    ax.plot(t, x[1], color=COLORS["x2"], lw=1.6, label="predator x2")
    for e in a.equilibria:
        if e.name == "coexistence" and e.physical:
            ax.axhline(e.point[0], color=COLORS["x1"], ls=":", lw=1, label=f"x1* = {fmt.number(e.point[0])}")
            ax.axhline(e.point[1], color=COLORS["x2"], ls=":", lw=1, label=f"x2* = {fmt.number(e.point[1])}")
    ax.set_xlabel("time t [month]")
    ax.set_ylabel("population [thousand]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"Predator-prey ({a.set_name}), x0 = ({fmt.number(a.initial_state[0])}, "
                 f"{fmt.number(a.initial_state[1])}), u = {fmt.number(a.fishing)}")
    return save(figure, directory, f"{prefix}_populations.png")


#: Columns of the fishing-runs figure: schedule and what it means.
SCHEDULES = (("continuous", "u = 1 always"),
             ("window", f"u = 1 on [{REPORT_WINDOW[0]:g}, {REPORT_WINDOW[1]:g}) months"))


def fishing_runs(a: PredatorPreyAnalysis, directory: Path, prefix: str) -> str:
    """The report's four continuous-fishing runs (Figure 2-9) and window runs (2-11)."""
    return save(fishing_runs_figure(a), directory, f"{prefix}_fishing_runs.png")


def fishing_runs_figure(a: PredatorPreyAnalysis) -> Figure:
    """One row per fishing-rate pair, continuous fishing left and the window right.

    Each schedule has its own panel, so no curve hides another; the two panels of a row
    share their population axis.
    """
    runs = report_fishing_runs(a.parameters)
    figure, axes = new_figure(len(REPORT_FISHING_RATES), 2, (12.0, 11.0), sharex=True, sharey="row")
    for row, rates in zip(axes, REPORT_FISHING_RATES):
        for ax, (schedule, meaning) in zip(row, SCHEDULES):
            run = runs[(rates, schedule)]
            ax.plot(run.t, run.x[0], color=COLORS["x1"], lw=0.9, label="prey x1")
            ax.plot(run.t, run.x[1], color=COLORS["x2"], lw=0.9, label="predator x2")
            if run.extinct:
                ax.axvline(run.t_extinct, color="k", lw=0.8, ls="--",
                           label=f"{run.extinct} extinct, t = {fmt.number(run.t_extinct)}")
            if schedule == "window":
                ax.axvspan(*REPORT_WINDOW, color="0.9", zorder=0, label="fishing window")
            ax.set_title(f"v1 = {rates[0]:g}, v2 = {rates[1]:g} thousand/month, {meaning}",
                         fontsize=9)
            legend_outside(ax, fontsize=7)
        row[0].set_ylabel("population [thousand]")
    for ax in axes[-1]:
        ax.set_xlabel("time t [month]")
    figure.suptitle(f"Predator-prey ({a.set_name}) from the unforced equilibrium, solve_ivp")
    return figure


def figures(a: PredatorPreyAnalysis, directory: Path) -> list[str]:
    """Write every figure into ``directory``; return the file names."""
    prefix = f"predator_prey_{a.set_name}" + ("_fishing" if a.fishing > 0 else "")
    names = [phase_portrait(a, directory, prefix), populations(a, directory, prefix)]
    if a.fishing > 0:
        names.append(fishing_runs(a, directory, prefix))
    return names
