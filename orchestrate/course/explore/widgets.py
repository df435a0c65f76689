"""The explorer in a notebook or a Voila page: ipywidgets controls over an ExplorerModel.

:class:`ExplorerWidget` is the second front end of :class:`~.model.ExplorerModel`
beside the window of :mod:`.view`: sliders for the unit's and the generator's
parameters, buttons for the input kind, a fixed-body switch, a play button that
moves the drawing through time, and the same drawing and live plots
(:class:`~.scene.Scene`) on an ipympl canvas.  A slider re-simulates through the
FMUs when it comes to rest (``continuous_update=False``); a value the model
refuses puts the slider back and says why.  Under the plots, a table gives the
range of every plotted signal, also as ``data-`` attributes for a program
reading the page (with the number of simulations, the last one's wall time and
every parameter value as JSON).

>>> from orchestrate.course.explore import ExplorerModel          # doctest: +SKIP
>>> from orchestrate.course.explore.widgets import ExplorerWidget  # doctest: +SKIP
>>> ExplorerWidget(ExplorerModel("quarter_car"))                   # doctest: +SKIP
"""

from __future__ import annotations

import html
import json
import math
import time
from collections.abc import Callable

from ...extras import require_extra

require_extra("notebook", "orchestrate.course.explore.widgets")

import ipywidgets as widgets
from ipympl.backend_nbagg import Canvas, FigureManager
from matplotlib.figure import Figure

from .model import Control, ExplorerModel
from .readout import refused_text, signal_ranges, status_text
from .scene import Scene
from .view import PLAYBACK_SECONDS

#: Frames of one pass of the drawing (the play button's steps).
FRAMES = 80
#: Width of a slider with its label.
SLIDER_WIDTH = "360px"


def slider_step(control: Control) -> float:
    """The step of a Real slider: a power of ten near a thousandth of its range."""
    span = control.maximum - control.minimum
    return 10.0 ** math.floor(math.log10(span / 1000.0)) if span > 0 else 1.0


def make_slider(control: Control, value: object) -> widgets.Widget:
    """An ipywidgets slider for one control, showing ``value``, firing when released."""
    common = {"description": control.label, "continuous_update": False,
              "style": {"description_width": "110px"}, "layout": {"width": SLIDER_WIDTH}}
    if control.choices is not None:
        return widgets.SelectionSlider(options=list(control.choices), value=value, **common)
    if control.integer:
        return widgets.IntSlider(min=int(control.minimum), max=int(control.maximum),
                                 value=int(value), step=1, **common)
    return widgets.FloatSlider(min=control.minimum, max=control.maximum, value=float(value),
                               step=slider_step(control), readout_format=".4g", **common)


class ExplorerWidget:
    """The explorer as ipywidgets over an :class:`ExplorerModel`.

    Parameters
    ----------
    model : ExplorerModel
    exaggeration : float
        quarter_car: factor on the drawn displacements.
    figsize : (float, float)
        Size of the drawing and the plots [inch, at 100 dpi].

    Attributes
    ----------
    sliders : dict
        Parameter name -> slider widget (the generator's follow the input kind).
    kind : ToggleButtons
        The input kind.
    fixed_body : Checkbox or None
        quarter_car: hold the body still.
    play : Play
        Moves the drawing and the time cursors through one pass of the run.
    status : HTML
        The last re-simulation's time, or why a change was refused.
    readout : HTML
        The range of every plotted signal (see :func:`.readout.signal_ranges`).
    timings : list of (simulate_seconds, total_seconds)
        One entry per applied change: the FMU simulation, and the whole change
        with the redraw of the figure.
    """

    def __init__(self, model: ExplorerModel, exaggeration: float = 1.0,
                 figsize: tuple[float, float] = (10.0, 4.6)) -> None:
        self.model = model
        self.figure = Figure(figsize=figsize, dpi=100)
        self.canvas = Canvas(self.figure)
        FigureManager(self.canvas, 0)
        self.canvas.header_visible = False
        self.canvas.resizable = False
        self.canvas.toolbar_position = "right"
        self.scene = Scene(self.figure, model, (0.01, 0.06, 0.25, 0.88),
                           [(0.35, 0.56, 0.63, 0.36), (0.35, 0.1, 0.63, 0.36)],
                           exaggeration=exaggeration)
        self.timings: list[tuple[float, float]] = []
        self._quiet = False
        self.status = widgets.HTML()
        self.readout = widgets.HTML()
        setup = model.setup
        self.kind = widgets.ToggleButtons(
            options=[(setup.kind_labels[k], k) for k in setup.kinds],
            value=model.kind if model.kind in setup.kinds else None,
            description="input", style={"button_width": "90px"})
        self.kind.observe(self._on_kind, names="value")
        self.fixed_body = None
        if "fixed_body" in model.values[model.unit]:
            self.fixed_body = widgets.Checkbox(value=bool(model.fixed_body), description="fixed body",
                                               indent=False)
            self.fixed_body.observe(self._on_fixed_body, names="value")
        self.play = widgets.Play(min=0, max=FRAMES, step=1, interval=int(1000 * PLAYBACK_SECONDS / FRAMES),
                                 repeat=True, description="play the drawing")
        self.frame = widgets.IntSlider(min=0, max=FRAMES, value=0, description="time",
                                       readout=False, layout={"width": "240px"})
        widgets.jslink((self.play, "value"), (self.frame, "value"))
        self.frame.observe(self._on_frame, names="value")
        self.sliders: dict[str, widgets.Widget] = {}
        self.unit_box = widgets.VBox(self._sliders(setup.unit_controls))
        self.generator_box = widgets.VBox()
        self._build_generator_sliders()
        switches = [self.kind] + ([self.fixed_body] if self.fixed_body is not None else [])
        self.box = widgets.VBox([
            widgets.HTML(f"<b>{html.escape(model.describe())}</b>: move a slider and let go "
                         "to re-simulate through the FMUs"),
            widgets.HBox(switches),
            widgets.HBox([self.play, self.frame]),
            self.canvas,
            self.status,
            widgets.HBox([widgets.VBox([widgets.HTML(f"<b>{html.escape(model.unit)}</b>"),
                                        self.unit_box]),
                          widgets.VBox([widgets.HTML(f"<b>{html.escape(model.generator)}</b>"),
                                        self.generator_box])]),
            self.readout,
        ])
        self._say(status_text(model), refused=False)
        self._read_out()

    def _ipython_display_(self) -> None:
        from IPython.display import display

        display(self.box)

    # -- widgets ------------------------------------------------------------------------
    def _sliders(self, names) -> list[widgets.Widget]:
        made = []
        for name in names:
            slider = make_slider(self.model.control(name), self.model.value(name))
            slider.observe(lambda change, name=name: self._on_slider(name, change["new"]),
                           names="value")
            self.sliders[name] = slider
            made.append(slider)
        return made

    def _build_generator_sliders(self) -> None:
        for name in list(self.sliders):
            if name not in self.model.setup.unit_controls:
                self.sliders.pop(name).close()
        names = self.model.setup.kinds.get(self.model.kind, ())
        self.generator_box.children = self._sliders(names)

    def _set_quietly(self, widget: widgets.Widget, value: object) -> None:
        """Show ``value`` on a widget without acting on it."""
        self._quiet = True
        try:
            widget.value = value
        finally:
            self._quiet = False

    # -- events -------------------------------------------------------------------------
    def _on_slider(self, name: str, value: object) -> None:
        if self._quiet:
            return
        if not self._apply(lambda: self.model.update(name, value)):
            self._set_quietly(self.sliders[name], self.model.value(name))

    def _on_kind(self, change) -> None:
        if self._quiet or change["new"] == self.model.kind:
            return
        if self._apply(lambda: self.model.set_kind(change["new"])):
            self._build_generator_sliders()
        else:
            self._set_quietly(self.kind, self.model.kind if self.model.kind in self.model.setup.kinds
                              else None)

    def _on_fixed_body(self, change) -> None:
        if self._quiet:
            return
        if not self._apply(lambda: self.model.update("fixed_body", bool(change["new"]))):
            self._set_quietly(self.fixed_body, bool(self.model.fixed_body))

    def _on_frame(self, change) -> None:
        experiment = self.model.experiment
        end = float(self.model.result.time[-1])
        t = experiment.start_time + change["new"] / FRAMES * (experiment.stop_time - experiment.start_time)
        self.scene.show(min(t, end))
        self.canvas.draw_idle()

    def _apply(self, change: Callable[[], object]) -> bool:
        """Run one model change and redraw; False (and say why) if the model refused it."""
        began = time.perf_counter()
        try:
            change()
        except ValueError as error:
            self._say(refused_text(error), refused=True)
            return False
        self.scene.refresh()
        self.canvas.draw()  # renders and sends the picture before the readout changes
        self.timings.append((self.model.update_seconds, time.perf_counter() - began))
        self._say(status_text(self.model), refused=False)
        self._read_out()
        return True

    # -- what the page says -------------------------------------------------------------
    def _say(self, text: str, refused: bool) -> None:
        color = "#b00020" if refused else "inherit"
        self.status.value = (f'<div class="explorer-status" data-refused="{str(refused).lower()}" '
                             f'style="color: {color}">{html.escape(text)}</div>')

    def _read_out(self) -> None:
        """The range of every plotted signal, as a table and as data- attributes."""
        model = self.model
        rows = "".join(
            f'<tr data-column="{html.escape(r.column)}" data-min="{r.minimum!r}" '
            f'data-max="{r.maximum!r}" data-final="{r.final!r}"><td>{html.escape(r.label)}</td>'
            f"<td>{r.minimum:.4g}</td><td>{r.maximum:.4g}</td><td>{r.final:.4g}</td>"
            f"<td>{html.escape(r.unit)}</td></tr>"
            for r in signal_ranges(model))
        values = {f"{instance}.{name}": value for instance, named in model.values.items()
                  for name, value in named.items()}
        self.readout.value = (
            f'<table class="explorer-readout" data-simulations="{model.simulations}" '
            f'data-simulate-ms="{1000 * model.update_seconds:.1f}" '
            f'data-values="{html.escape(json.dumps(values))}">'
            "<thead><tr><th>signal</th><th>min</th><th>max</th><th>final</th><th>unit</th></tr>"
            f"</thead><tbody>{rows}</tbody></table>")
