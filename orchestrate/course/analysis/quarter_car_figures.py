"""Figures of the quarter-car analysis: road response, Bode plot, pole map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from . import formatting as fmt
from .quarter_car import QuarterCarAnalysis, frequency_response
from .quarter_car_report import OMEGA, REPORT_ROAD, road_response
from ...plotting import legend_outside
from .style import COLORS, new_figure, save

LABELS = {"y_R": "tyre path y_R", "y_A": "body y_A", "a_A": "body acceleration a_A"}


def step_figure(a: QuarterCarAnalysis, directory: Path, prefix: str) -> str:
    """Response to the report's road (0.1 m from 1 s to 4 s), like report Figures 1-4 and 1-5."""
    t, y = road_response(a)
    road = np.where((t >= REPORT_ROAD["t_on"]) & (t < REPORT_ROAD["t_off"]), REPORT_ROAD["amplitude"], 0.0)
    rows = 2 if a.fixed_body else 3
    figure, axes = new_figure(rows, 1, (8.0, 2.6 * rows + 0.6), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, road, color=COLORS["y_S"], lw=1.2, label="road y_S")
    ax.plot(t, y["y_R"], color=COLORS["y_R"], lw=1.6, label=LABELS["y_R"])
    if not a.fixed_body:
        ax.plot(t, y["y_A"], color=COLORS["y_A"], lw=1.6, label=LABELS["y_A"])
    ax.set_ylabel("displacement [m]")
    ax.legend(loc="upper right")
    ax = axes[1, 0]
    ax.plot(t, y["v_R"], color=COLORS["v_R"], lw=1.4, label="tyre velocity v_R")
    ax.set_ylabel("velocity [m/s]")
    ax.legend(loc="upper right")
    if not a.fixed_body:
        ax = axes[2, 0]
        ax.plot(t, y["a_A"], color=COLORS["a_A"], lw=1.4, label=LABELS["a_A"])
        ax.set_ylabel("acceleration [m/s²]")
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time t [s]")
    figure.suptitle(f"Quarter car ({a.set_name}, {'fixed body' if a.fixed_body else 'two-mass'}): "
                    f"response to a {REPORT_ROAD['amplitude']} m road step on "
                    f"[{REPORT_ROAD['t_on']:g}, {REPORT_ROAD['t_off']:g}) s")
    return save(figure, directory, f"{prefix}_step.png")


def bode_figure(a: QuarterCarAnalysis, directory: Path, prefix: str) -> str:
    """Bode plot of y_S -> y_R, y_A (dimensionless) and a_A, with the natural frequencies."""
    return save(bode_plot(a), directory, f"{prefix}_bode.png")


def bode_plot(a: QuarterCarAnalysis) -> Figure:
    """The figure of :func:`bode_figure`."""
    f_hz = OMEGA / (2 * np.pi)
    live = [out for out, tr in a.transfers.items() if not tr.identically_zero]
    has_acc = "a_A" in live
    rows = 3 if has_acc else 2
    figure, axes = new_figure(rows, 1, (8.0, 2.6 * rows + 0.6), sharex=True)
    for out in live:
        g = frequency_response(a.system, out, OMEGA)
        ax = axes[1, 0] if out == "a_A" else axes[0, 0]
        ax.semilogx(f_hz, 20 * np.log10(np.abs(g)), color=COLORS[out], lw=1.6, label=f"{out}/y_S")
        axes[-1, 0].semilogx(f_hz, np.degrees(np.unwrap(np.angle(g))), color=COLORS[out], lw=1.6,
                             label=f"{out}/y_S")
    axes[0, 0].set_ylabel("|y/y_S| [dB]")
    if has_acc:
        axes[1, 0].set_ylabel("|a_A/y_S| [dB re 1 1/s²]")
    axes[-1, 0].set_ylabel("phase [deg]")
    axes[-1, 0].set_xlabel("frequency f [Hz]")
    seen = set()
    for m in a.modes:
        f = round(m.natural_frequency_hz, 9)
        if f in seen:
            continue
        seen.add(f)
        for ax in axes[:, 0]:
            ax.axvline(m.natural_frequency_hz, color="0.5", ls="--", lw=0.9)
        axes[0, 0].annotate(f"f_n = {fmt.number(m.natural_frequency_hz, 3)} Hz, ζ = "
                            f"{fmt.number(m.damping_ratio, 2)}", (m.natural_frequency_hz, 0.02),
                            xycoords=("data", "axes fraction"), rotation=90, fontsize=8,
                            ha="right", va="bottom", color="0.3")
    for ax in axes[:, 0]:
        legend_outside(ax)
    note = "" if len(live) == len(a.transfers) else "  (body outputs identically zero)"
    figure.suptitle(f"Quarter car ({a.set_name}): frequency response from the road height{note}")
    return figure


def pole_figure(a: QuarterCarAnalysis, directory: Path, prefix: str) -> str:
    """Poles in the complex plane, labelled with natural frequency and damping ratio."""
    figure, axes = new_figure(1, 1, (7.0, 5.5))
    ax = axes[0, 0]
    poles = a.poles
    reach = 1.15 * max(float(np.max(np.abs(poles))), 1.0)
    for zeta in (0.1, 0.2, 0.4, 0.7, 0.9):
        angle, r = np.arccos(zeta), 0.93 * reach
        ax.plot([0, -r * np.cos(angle)], [0, r * np.sin(angle)], color="0.8", lw=0.8)
        ax.plot([0, -r * np.cos(angle)], [0, -r * np.sin(angle)], color="0.8", lw=0.8)
        ax.annotate(f"ζ={zeta}", (-r * np.cos(angle), r * np.sin(angle)), fontsize=7, color="0.5")
    ax.scatter(poles.real, poles.imag, marker="x", s=80, color="tab:red", zorder=3, label="poles")
    for m in a.modes:
        if m.pole.imag >= 0:
            ax.annotate(f"{fmt.complex_number(m.pole, 3)}\nω_n = {fmt.number(m.natural_frequency, 3)} rad/s,"
                        f" ζ = {fmt.number(m.damping_ratio, 2)}", (m.pole.real, m.pole.imag),
                        textcoords="offset points", xytext=(8, 6), fontsize=8)
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlim(-reach, 0.15 * reach)
    ax.set_ylim(-reach, reach)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s [1/s]")
    ax.legend(loc="lower right")
    ax.set_title(f"Quarter car ({a.set_name}): pole map, all poles in the left half-plane"
                 if a.asymptotically_stable else f"Quarter car ({a.set_name}): pole map")
    return save(figure, directory, f"{prefix}_poles.png")


def figures(a: QuarterCarAnalysis, directory: Path) -> list[str]:
    """Write every figure into ``directory``; return the file names."""
    prefix = f"quarter_car_{a.set_name}"
    return [step_figure(a, directory, prefix), bode_figure(a, directory, prefix),
            pole_figure(a, directory, prefix)]
