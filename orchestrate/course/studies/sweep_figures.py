"""Figures of the two parameter studies (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...files import atomic_path


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    _pyplot().close(fig)
    return path


def fishing_map_figure(table, path: str | Path, cases) -> Path:
    """Two heat maps over (v1, v2): predator and prey extinction time; report cases marked."""
    plt = _pyplot()
    v1 = np.unique(table["predator_prey.v1"].to_numpy(float))
    v2 = np.unique(table["predator_prey.v2"].to_numpy(float))
    fig, axes = plt.subplots(1, 2, figsize=(11.5, 4.8), constrained_layout=True)
    stop = 600.0
    for ax, column, title in ((axes[0], "t_predator_extinct", "predator extinction time"),
                              (axes[1], "t_prey_extinct", "prey extinction time")):
        grid = np.full((len(v2), len(v1)), np.nan)
        for _, row in table.iterrows():
            i = int(np.argmin(abs(v2 - row["predator_prey.v2"])))
            j = int(np.argmin(abs(v1 - row["predator_prey.v1"])))
            value = row[column]
            grid[i, j] = value if value >= 0 else np.nan
        cmap = plt.get_cmap("viridis").with_extremes(bad="#d9d9d9")
        dv1 = (v1[1] - v1[0]) if len(v1) > 1 else 0.01
        dv2 = (v2[1] - v2[0]) if len(v2) > 1 else 0.01
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, vmin=0, vmax=stop,
                          extent=(v1[0] - dv1 / 2, v1[-1] + dv1 / 2, v2[0] - dv2 / 2, v2[-1] + dv2 / 2))
        fig.colorbar(image, ax=ax, label=f"{title} [month]")
        for c1, c2 in cases:
            row = table[(abs(table["predator_prey.v1"] - c1) < 1e-12) & (abs(table["predator_prey.v2"] - c2) < 1e-12)]
            text = "no extinction" if not len(row) or row.iloc[0][column] < 0 else f"{row.iloc[0][column]:.1f}"
            ax.plot(c1, c2, marker="o", mfc="none", mec="red", ms=11, mew=2)
            ax.annotate(f"({c1:g}, {c2:g}): {text}", (c1, c2), textcoords="offset points",
                        xytext=(8 if c1 < 0.05 else -110, -14 if c2 > 0.05 else 8),
                        color="red", fontsize=8)
        ax.set_xlabel("v1, prey fishing rate [thousand/month]")
        ax.set_ylabel("v2, predator fishing rate [thousand/month]")
        ax.set_title(f"{title} (grey: never zero, within 600 months or until the prey explodes)")
        ax.title.set_fontsize(9)
    fig.suptitle("Continuous fishing u = 1 from the equilibrium (3, 1.4): when do the species die out?")
    return _save(fig, Path(path))


def suspension_figure(table, path: str | Path) -> Path:
    """Carpet plot of comfort vs road holding, and suspension travel, with Lyapunov lines."""
    from . import ride

    plt = _pyplot()
    done = table[table["status"] == "completed"]
    springs = np.unique(done["quarter_car.c_A"].to_numpy(float))
    dampers = np.unique(done["quarter_car.d"].to_numpy(float))
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)

    def analytic(c, d):
        return ride.lyapunov_rms({"c_A": c, "d": d})

    dense_d = np.geomspace(dampers.min(), dampers.max(), 40)
    dense_c = np.geomspace(springs.min(), springs.max(), 40)
    for c in springs:
        values = [analytic(c, d) for d in dense_d]
        ax.plot([v["F_tyre"] for v in values], [v["a_A_wk"] for v in values], color="C0", lw=1)
        ax2.plot(dense_d, [1e3 * v["deflection"] for v in values], lw=1, label=f"c_A = {c:.0f} N/m")
        ax.annotate(f"c_A={c:.0f}", (values[0]["F_tyre"], values[0]["a_A_wk"]), fontsize=7, color="C0")
    for d in dampers:
        values = [analytic(c, d) for c in dense_c]
        ax.plot([v["F_tyre"] for v in values], [v["a_A_wk"] for v in values], color="C1", lw=1)
        ax.annotate(f"d={d:.0f}", (values[-1]["F_tyre"], values[-1]["a_A_wk"]), fontsize=7, color="C1")
    ax.plot(done["F_tyre_rms"], done["a_w_rms"], "k.", ms=8, label="simulated (FMUs, one 30 s road)")
    ax.plot([], [], color="C0", label="Lyapunov, constant c_A")
    ax.plot([], [], color="C1", label="Lyapunov, constant d")
    nominal = analytic(16000.0, 1000.0)
    ax.plot(nominal["F_tyre"], nominal["a_A_wk"], "r*", ms=12, label="passenger_car (16000, 1000)")
    ax.set_xlabel("RMS dynamic tyre load F_tyre [N]  (road holding: lower is better)")
    ax.set_ylabel("RMS Wk-weighted body acceleration [m/s2]  (comfort: lower is better)")
    ax.set_title("Comfort versus road holding, ISO 8608 class C at 20 m/s")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    for i, c in enumerate(springs):
        rows = done[abs(done["quarter_car.c_A"] - c) < 1e-9]
        ax2.plot(rows["quarter_car.d"], 1e3 * rows["deflection_rms"], "o", color=f"C{i}", ms=5)
    ax2.set_xscale("log")
    ax2.set_xlabel("damping d [N s/m]")
    ax2.set_ylabel("RMS suspension travel [mm]")
    ax2.set_title("Suspension travel (markers simulated, lines Lyapunov)")
    ax2.legend(fontsize=7)
    ax2.grid(alpha=0.3)
    return _save(fig, Path(path))
