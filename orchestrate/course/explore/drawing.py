"""Animated drawings of the systems, driven by a simulation result.

:class:`QuarterCarDrawing` draws the report's Figure 1-2 to scale (metres): the
road under the tyre, the tyre spring ``c_R``, the wheel mass ``m_R``, the
suspension spring ``c_A`` (zig-zag) and damper ``d`` side by side, and the body
``m_A`` (hatched and held when ``fixed_body``).  The road ahead scrolls from right
to left: the horizontal axis is time around the current instant, drawn from the
road height the road_profile FMU produced.

:class:`PredatorPreyDrawing` draws the phase plane: the orbit, the trail up to
the current time, the moving phase point, the coexistence equilibrium of the
unforced model and the initial point.

Both have ``set_result(model)`` (a new simulation) and ``show(t)`` (move every
part to time ``t``); they only change artists' data, so they serve the
interactive explorer and the animation writer alike.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.patches import Polygon, Rectangle

from ..studies.colors import COLORS
from ...results import Result

#: Geometry of the quarter-car drawing at rest [m].
ROAD_WINDOW = 0.8  # half width of the drawing [m]
ROAD_SECONDS = 1.0  # time shown on each side of the tyre [s]
WHEEL_BOTTOM, WHEEL_HEIGHT, WHEEL_WIDTH = 0.30, 0.18, 0.50
BODY_BOTTOM, BODY_HEIGHT, BODY_WIDTH = 0.95, 0.30, 0.80
TOP = BODY_BOTTOM + BODY_HEIGHT + 0.42  # room for the clock above the body
SPRING_X, DAMPER_X = -0.14, 0.14
GROUND = -0.30


def zigzag(x: float, y0: float, y1: float, turns: int = 6, width: float = 0.08,
           lead: float = 0.03) -> tuple[np.ndarray, np.ndarray]:
    """Points of a zig-zag spring from (x, y0) to (x, y1): straight leads, ``turns`` zigs."""
    lead = min(lead, abs(y1 - y0) / 4)
    sign = 1.0 if y1 >= y0 else -1.0
    a, b = y0 + sign * lead, y1 - sign * lead
    n = 2 * turns
    ys = np.concatenate([[y0, a], a + (b - a) * (np.arange(n) + 0.5) / n, [b, y1]])
    xs = np.concatenate([[x, x], x + width / 2 * np.where(np.arange(n) % 2 == 0, -1.0, 1.0),
                         [x, x]])
    return xs, ys


def damper(x: float, y0: float, y1: float, width: float = 0.12,
           cylinder: float = 0.25) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A dashpot from (x, y0) (cylinder end) to (x, y1) (rod end).

    Returns the cylinder polyline (stem and open box) and the rod polyline
    (piston plate and rod), each as (xs, ys); the piston sits inside the cylinder
    at a fixed distance below the rod end, so it slides as the ends move.
    """
    stem = 0.04
    bottom, top = y0 + stem, y0 + stem + cylinder
    half = width / 2
    cx = np.array([x, x, x - half, x - half, np.nan, x - half, x + half, x + half])
    cy = np.array([y0, bottom, bottom, top, np.nan, bottom, bottom, top])
    rest = (BODY_BOTTOM - (WHEEL_BOTTOM + WHEEL_HEIGHT))
    piston = y1 - (rest - stem - cylinder / 2)
    rx = np.array([x - 0.8 * half, x + 0.8 * half, np.nan, x, x])
    ry = np.array([piston, piston, np.nan, piston, y1])
    return cx, cy, rx, ry


def _at(result: Result, column: str, t: float | np.ndarray) -> float | np.ndarray:
    return np.interp(t, result.time, result[column])


class QuarterCarDrawing:
    """The quarter car of the report's Figure 1-2, moving over the road.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw (its limits and aspect are set here).
    exaggeration : float
        Factor on every displacement (1: true scale).
    """

    def __init__(self, ax, exaggeration: float = 1.0) -> None:
        self.ax = ax
        self.exaggeration = float(exaggeration)
        self.result: Result | None = None
        self.fixed_body = True
        ax.set_xlim(-ROAD_WINDOW, ROAD_WINDOW)
        ax.set_ylim(GROUND, TOP)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():
            spine.set_visible(False)
        self.road = Polygon(np.zeros((3, 2)), closed=True, facecolor="#d9d2c3",
                            edgecolor=COLORS["y_S"], linewidth=1.5, zorder=1)
        ax.add_patch(self.road)
        self.tyre_spring, = ax.plot([], [], color="black", lw=1.4, zorder=3)
        self.contact, = ax.plot([], [], "o", color="black", ms=5, zorder=4)
        self.wheel = Rectangle((-WHEEL_WIDTH / 2, WHEEL_BOTTOM), WHEEL_WIDTH, WHEEL_HEIGHT,
                               facecolor=COLORS["y_R"], alpha=0.85, edgecolor="black", zorder=4)
        ax.add_patch(self.wheel)
        self.spring, = ax.plot([], [], color="black", lw=1.4, zorder=3)
        self.cylinder, = ax.plot([], [], color="black", lw=1.6, zorder=3)
        self.rod, = ax.plot([], [], color="black", lw=1.6, zorder=3)
        self.body = Rectangle((-BODY_WIDTH / 2, BODY_BOTTOM), BODY_WIDTH, BODY_HEIGHT,
                              facecolor=COLORS["y_A"], alpha=0.85, edgecolor="black", zorder=4)
        ax.add_patch(self.body)
        rest_style = {"color": "0.55", "lw": 0.8, "ls": "--", "zorder": 2}
        ax.plot([WHEEL_WIDTH / 2 + 0.02, ROAD_WINDOW], [WHEEL_BOTTOM] * 2, **rest_style)
        ax.plot([BODY_WIDTH / 2 + 0.02, ROAD_WINDOW], [BODY_BOTTOM] * 2, **rest_style)
        ax.plot([0.0, 0.0], [GROUND, GROUND + 0.06], color="0.3", lw=1.0, zorder=2)
        self.labels = {
            "m_R": ax.text(0, 0, "m_R", ha="center", va="center", fontsize=9, zorder=5),
            "m_A": ax.text(0, 0, "m_A", ha="center", va="center", fontsize=9, zorder=5),
            "c_R": ax.text(0, 0, "c_R", ha="left", va="center", fontsize=8, zorder=5),
            "c_A": ax.text(0, 0, "c_A", ha="right", va="center", fontsize=8, zorder=5),
            "d": ax.text(0, 0, "d", ha="left", va="center", fontsize=8, zorder=5),
        }
        self.clock = ax.text(0.02, 0.99, "", transform=ax.transAxes, fontsize=8, va="top",
                             family="monospace")
        self.note = ax.text(ROAD_WINDOW - 0.03, GROUND + 0.02, "", fontsize=7, ha="right",
                            va="bottom", color="0.25")

    def set_result(self, result: Result, fixed_body: bool) -> None:
        """Use a new simulation; ``fixed_body`` draws the body held still."""
        self.result = result
        self.fixed_body = bool(fixed_body)
        self.body.set_hatch("///" if self.fixed_body else None)
        self.body.set_alpha(0.35 if self.fixed_body else 0.85)
        self.labels["m_A"].set_text("m_A (held)" if self.fixed_body else "m_A")
        scale = "" if self.exaggeration == 1 else f", displacements x{self.exaggeration:g}"
        self.note.set_text(f"road ahead: \u00b1{ROAD_SECONDS:g} s{scale}")

    def show(self, t: float) -> list:
        """Move every part to time ``t``; return the changed artists."""
        r, k = self.result, self.exaggeration
        if r is None:
            return []
        xs = np.linspace(-ROAD_WINDOW, ROAD_WINDOW, 161)
        road = k * _at(r, "road_profile.y_S", t + xs / ROAD_WINDOW * ROAD_SECONDS)
        self.road.set_xy(np.column_stack([np.r_[xs, xs[-1], xs[0]],
                                          np.r_[road, GROUND, GROUND]]))
        y_s = k * float(_at(r, "road_profile.y_S", t))
        y_r = k * float(_at(r, "quarter_car.y_R", t))
        y_a = 0.0 if self.fixed_body else k * float(_at(r, "quarter_car.y_A", t))
        wheel_bottom, wheel_top = WHEEL_BOTTOM + y_r, WHEEL_BOTTOM + WHEEL_HEIGHT + y_r
        body_bottom = BODY_BOTTOM + y_a
        self.contact.set_data([0.0], [y_s])
        self.tyre_spring.set_data(*zigzag(0.0, y_s, wheel_bottom, turns=5, width=0.10))
        self.wheel.set_y(wheel_bottom)
        self.spring.set_data(*zigzag(SPRING_X, wheel_top, body_bottom, turns=6, width=0.09))
        cx, cy, rx, ry = damper(DAMPER_X, wheel_top, body_bottom)
        self.cylinder.set_data(cx, cy)
        self.rod.set_data(rx, ry)
        self.body.set_y(body_bottom)
        self.labels["m_R"].set_position((0.0, wheel_bottom + WHEEL_HEIGHT / 2))
        self.labels["m_A"].set_position((0.0, body_bottom + BODY_HEIGHT / 2))
        self.labels["c_R"].set_position((0.08, (y_s + wheel_bottom) / 2))
        self.labels["c_A"].set_position((SPRING_X - 0.07, (wheel_top + body_bottom) / 2))
        self.labels["d"].set_position((DAMPER_X + 0.09, (wheel_top + body_bottom) / 2))
        text = f"t   = {t:5.2f} s\ny_S = {y_s / k:+.3f} m\ny_R = {y_r / k:+.3f} m"
        if not self.fixed_body:
            text += f"\ny_A = {y_a / k:+.3f} m"
        self.clock.set_text(text.replace("-0.000", "+0.000"))
        return [self.road, self.contact, self.tyre_spring, self.wheel, self.spring, self.cylinder,
                self.rod, self.body, self.clock, *self.labels.values()]


class PredatorPreyDrawing:
    """The phase plane (prey x1, predators x2) with the phase point moving on its orbit."""

    def __init__(self, ax) -> None:
        self.ax = ax
        self.result: Result | None = None
        ax.set_xlabel("prey x1 [thousand]")
        ax.set_ylabel("predators x2 [thousand]")
        ax.set_title("Phase plane (report Fig. 2-6)", fontsize=10)
        ax.grid(True, alpha=0.3)
        self.orbit, = ax.plot([], [], color="0.75", lw=1.0, label="orbit")
        self.trail, = ax.plot([], [], color=COLORS["x1"], lw=1.6, label="path so far")
        self.point, = ax.plot([], [], "o", color=COLORS["x2"], ms=8, zorder=5, label="state")
        self.start, = ax.plot([], [], "s", color="black", ms=5, label="initial point")
        self.equilibrium, = ax.plot([], [], "x", color="black", ms=8, mew=2,
                                    label="equilibrium (u = 0)")
        ax.legend(loc="upper right", fontsize=6, framealpha=0.6)
        self.clock = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=9,
                             family="monospace")

    def set_result(self, result: Result, parameters: dict[str, object],
                   limit: float | None = None) -> None:
        """Use a new simulation; ``parameters`` give the equilibrium, ``limit`` caps the view."""
        self.result = result
        x1, x2 = result["predator_prey.x1"], result["predator_prey.x2"]
        self.orbit.set_data(x1, x2)
        self.start.set_data([x1[0]], [x2[0]])
        b1, b2 = float(parameters["b1"]), float(parameters["b2"])
        if b1 > 0 and b2 > 0:
            a1, c1, c2 = (float(parameters[k]) for k in ("a1", "c1", "c2"))
            eq = (c2 / b2, (a1 - c1) / b1)
        else:
            eq = (math.nan, math.nan)
        self.equilibrium.set_data([eq[0]], [eq[1]])
        finite = [v for v in (*eq, x1[0], x2[0]) if math.isfinite(v) and v > 0]
        cap = limit if limit is not None else 4.0 * max(finite or [1.0])
        top1 = min(float(np.nanmax(x1)), cap)
        top2 = min(float(np.nanmax(x2)), cap)
        self.ax.set_xlim(0.0, 1.08 * max(top1, eq[0] if math.isfinite(eq[0]) else 0, 1e-3))
        self.ax.set_ylim(0.0, 1.15 * max(top2, eq[1] if math.isfinite(eq[1]) else 0, 1e-3))

    def show(self, t: float, trail: bool = True) -> list:
        """Move the phase point (and the trail) to time ``t``; return the changed artists."""
        r = self.result
        if r is None:
            return []
        x1 = float(_at(r, "predator_prey.x1", t))
        x2 = float(_at(r, "predator_prey.x2", t))
        u = float(_at(r, "fishing_input.u", t))
        self.point.set_data([x1], [x2])
        n = int(np.searchsorted(r.time, t, side="right"))
        if trail:
            self.trail.set_data(np.r_[r["predator_prey.x1"][:n], x1],
                                np.r_[r["predator_prey.x2"][:n], x2])
        else:
            self.trail.set_data([], [])
        self.clock.set_text(f"t = {t:6.2f} months\nx1 = {x1:7.3f}\nx2 = {x2:7.3f}\nu  = {u:g}")
        return [self.point, self.trail, self.clock]
