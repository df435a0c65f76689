"""The explorer window: sliders, input switch, animated drawing and live plots.

:class:`ExplorerView` is a thin matplotlib view of an :class:`ExplorerModel`:
every slider move calls ``model.update(name, value)`` (a re-simulation through
the FMUs) and redraws the curves; the radio buttons call ``model.set_kind``.
Slider ranges are the controls' ranges (declared unit ranges clipped to finite
bounds): dragging cannot leave them and :meth:`BoundedSlider.set_val` refuses
values outside them with a ValueError.

Headless use (tests, benchmarks) works on any backend: with a non-interactive
canvas the updates run at once instead of after the debounce delay, and the
drawing moves only when :meth:`ExplorerView.show_time` is called.
"""

from __future__ import annotations

import math
import time

from matplotlib.animation import FuncAnimation
from matplotlib.widgets import Button, CheckButtons, RadioButtons, Slider

from .model import Control, ExplorerModel
from .readout import refused_text, status_text
from .scene import Scene

#: Playback length of one pass of the animated drawing [s of wall time].
PLAYBACK_SECONDS = 8.0
FRAME_MS = 40


class BoundedSlider(Slider):
    """A Slider whose ``set_val`` refuses values outside ``[valmin, valmax]``.

    matplotlib's own Slider clips only values dragged with the mouse; a value set
    programmatically would be shown and passed on as it is.
    """

    def __init__(self, ax, control: Control, value: object, **kwargs) -> None:
        self.control = control
        valfmt = None
        if control.choices is not None:
            valfmt = lambda position: control.choices[int(round(position))]  # noqa: E731
        elif control.integer:
            valfmt = "%d"
        super().__init__(ax, control.label, control.minimum, control.maximum,
                         valinit=control.to_slider(value),
                         valstep=1 if control.integer else None, valfmt=valfmt, **kwargs)

    def set_val(self, val) -> None:
        c = self.control
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
            raise ValueError(f"slider {c.name}: {val!r} is not a finite number")
        if not self.valmin <= val <= self.valmax:
            unit = f" {c.unit}" if c.unit else ""
            raise ValueError(f"slider {c.name}: {val:g}{unit} is outside its range "
                             f"[{self.valmin:g}, {self.valmax:g}]{unit}")
        if (c.integer or c.choices is not None) and val != int(val):
            raise ValueError(f"slider {c.name}: {val!r} is not a whole number")
        super().set_val(val)


class _Player(FuncAnimation):
    """FuncAnimation that stops quietly once its window is gone (a tick may come after)."""

    def _step(self, *args):
        if not is_interactive(self._fig):
            self.event_source.stop()
            return False
        return super()._step(*args)


def is_interactive(figure) -> bool:
    """Whether the figure's canvas belongs to a GUI (its timers fire, it has a window)."""
    return getattr(type(figure.canvas), "required_interactive_framework", None) is not None


class ExplorerView:
    """The matplotlib window of an :class:`ExplorerModel`.

    Parameters
    ----------
    model : ExplorerModel
    figure : matplotlib Figure, optional
        Default: a new pyplot figure (a window on an interactive backend).
    debounce : float, optional
        Seconds to wait after the last slider event before re-simulating (None:
        0.06 s on an interactive canvas, 0 otherwise).
    exaggeration : float
        quarter_car: factor on the drawn displacements.

    Attributes
    ----------
    sliders : dict
        Parameter name -> BoundedSlider (the generator's follow the input kind).
    radio : RadioButtons
        The input kind.
    lines : dict
        ``instance.variable`` -> Line2D of the live plots.
    timings : list of (simulate_seconds, total_seconds)
        One entry per applied update: the FMU simulation and the whole update
        (simulation and redraw of the curves).
    """

    def __init__(self, model: ExplorerModel, figure=None, debounce: float | None = None,
                 exaggeration: float = 1.0) -> None:
        if figure is None:
            import matplotlib.pyplot as plt

            figure = plt.figure(figsize=(13.0, 7.5))
        self.model, self.figure = model, figure
        interactive = is_interactive(figure)
        self.debounce = (0.06 if interactive else 0.0) if debounce is None else float(debounce)
        setup = model.setup
        try:
            figure.canvas.manager.set_window_title(f"orchestrate explore {model.unit}")
        except AttributeError:
            pass
        figure.suptitle(f"{model.unit} ({model.parameter_set}) driven by {model.generator}: "
                        "move a slider to re-simulate through the FMUs", fontsize=11)
        drawing_rect = ((0.02, 0.42, 0.26, 0.50) if model.unit == "quarter_car"
                        else (0.055, 0.47, 0.225, 0.45))  # room for the phase plane's labels
        self.scene = Scene(figure, model, drawing_rect,
                           [(0.34, 0.70, 0.63, 0.22), (0.34, 0.42, 0.63, 0.22)],
                           exaggeration=exaggeration)
        self.lines = self.scene.lines
        self.status = figure.text(0.34, 0.355, "", fontsize=9, va="center")
        self.timings: list[tuple[float, float]] = []
        self._kinds = list(setup.kinds)
        radio_ax = figure.add_axes((0.02, 0.09, 0.12, 0.25))
        radio_ax.set_title("input", fontsize=9)
        self.radio = RadioButtons(radio_ax, [setup.kind_labels[k] for k in self._kinds],
                                  active=self._kinds.index(model.kind) if model.kind in self._kinds
                                  else 0)
        self.radio.on_clicked(self._on_kind)
        self.check = None
        if "fixed_body" in model.values[model.unit]:
            check_ax = figure.add_axes((0.02, 0.02, 0.12, 0.06))
            self.check = CheckButtons(check_ax, ["fixed body"], [model.fixed_body])
            self.check.on_clicked(self._on_fixed_body)
        pause_ax = figure.add_axes((0.155, 0.025, 0.07, 0.045))
        self.pause_button = Button(pause_ax, "pause")
        self.pause_button.on_clicked(self._on_pause)
        self.sliders: dict[str, BoundedSlider] = {}
        self._slider_axes: dict[str, object] = {}
        self._reverting = False
        self._pending: dict[str, object] = {}
        self._timer = None
        self._player = None
        self._playing = True
        self._build_sliders(setup.unit_controls, left=0.34, width=0.22)
        self._build_generator_sliders()
        self._say_timing()

    # -- widgets ------------------------------------------------------------------------
    def _build_sliders(self, names, left: float, width: float) -> None:
        top, bottom = 0.30, 0.02
        step = min(0.05, (top - bottom) / max(len(names), 1))
        for i, name in enumerate(names):
            control = self.model.control(name)
            ax = self.figure.add_axes((left, top - i * step, width, step * 0.6))
            slider = BoundedSlider(ax, control, self.model.value(name))
            slider.drawon = False  # the view redraws once per change (see _on_slider)
            slider.label.set_fontsize(8)
            slider.valtext.set_fontsize(8)
            slider.on_changed(lambda position, name=name: self._on_slider(name, position))
            self.sliders[name] = slider
            self._slider_axes[name] = ax

    def _build_generator_sliders(self) -> None:
        for name in list(self.sliders):
            if name not in self.model.setup.unit_controls:
                self.sliders.pop(name).disconnect_events()
                self._slider_axes.pop(name).remove()
        if self.model.kind in self.model.setup.kinds:
            self._build_sliders(self.model.setup.kinds[self.model.kind], left=0.72, width=0.22)

    def _set_quietly(self, name: str) -> None:
        """Move a slider back to the model's value without firing an update."""
        slider = self.sliders[name]
        self._reverting = True
        try:
            slider.set_val(slider.control.to_slider(self.model.value(name)))
        finally:
            self._reverting = False

    # -- events -------------------------------------------------------------------------
    def _on_slider(self, name: str, position: float) -> None:
        if self._reverting:
            return
        value = self.sliders[name].control.from_slider(position)
        if self.debounce > 0:
            self.figure.canvas.draw_idle()  # move the handle now, re-simulate when it rests
            self._pending[name] = value
            if self._timer is None:
                self._timer = self.figure.canvas.new_timer(interval=int(self.debounce * 1000))
                self._timer.single_shot = True
                self._timer.add_callback(self._flush)
            self._timer.stop()
            self._timer.start()
            return
        self._apply(lambda: self.model.update(name, value), revert=name)

    def _flush(self) -> None:
        pending, self._pending = self._pending, {}
        for name, value in pending.items():
            self._apply(lambda: self.model.update(name, value), revert=name)

    def _on_kind(self, label: str) -> None:
        kind = self._kinds[[self.model.setup.kind_labels[k] for k in self._kinds].index(label)]
        if kind == self.model.kind:
            return
        if self._apply(lambda: self.model.set_kind(kind), revert=None):
            self._build_generator_sliders()
            self.figure.canvas.draw_idle()
        elif self.model.kind in self._kinds:  # refused: show the kind still in use
            self.radio.set_active(self._kinds.index(self.model.kind))

    def _on_fixed_body(self, label: str) -> None:
        wanted = not self.model.fixed_body
        self._apply(lambda: self.model.update("fixed_body", wanted), revert=None)

    def _on_pause(self, event) -> None:
        """Pause or resume the drawing.  While paused nothing is blitted, so the
        toolbar's save button writes the whole picture, moving parts included."""
        self._playing = not self._playing
        if self._player is not None:
            if self._playing:
                self._player.resume()
            else:
                self._player.pause()
        self.pause_button.label.set_text("pause" if self._playing else "play")
        self.figure.canvas.draw_idle()

    def _apply(self, change, revert: str | None) -> bool:
        """Run one model change and redraw; on a refused value restore the widget."""
        began = time.perf_counter()
        try:
            change()
        except ValueError as error:
            if revert is not None:
                self._set_quietly(revert)
            self.status.set_text(refused_text(error))
            self.status.set_color("tab:red")
            self.figure.canvas.draw_idle()
            return False
        self.scene.refresh()
        self.figure.canvas.draw_idle()
        self.timings.append((self.model.update_seconds, time.perf_counter() - began))
        self._say_timing()
        return True

    def _say_timing(self) -> None:
        self.status.set_color("black")
        self.status.set_text(status_text(self.model))

    # -- time ---------------------------------------------------------------------------
    def show_time(self, t: float) -> None:
        """Move the drawing and the cursors to time ``t``."""
        self.scene.show(t)
        self.figure.canvas.draw_idle()

    def _frame(self, _index: int) -> list:
        """Next frame of the animated drawing (FuncAnimation callback); returns the artists."""
        m = self.model
        if self._playing and m.result is not None:
            end = float(m.result.time[-1])
            t = self.scene.t + (m.experiment.stop_time - m.experiment.start_time) * FRAME_MS / 1000 / PLAYBACK_SECONDS
            return self.scene.show(m.experiment.start_time if t > end else t)
        return self.scene.show(self.scene.t)

    def start(self) -> None:
        """Start the animated drawing (interactive canvases): blitted, one pass per 8 s.

        Only the moving parts are redrawn each frame; a slider move redraws the
        whole window once.  Blitted artists are left out of saved pictures:
        press pause before saving from the toolbar.
        """
        if self._player is None:
            self._player = _Player(self.figure, self._frame, interval=FRAME_MS, blit=True,
                                   cache_frame_data=False)
            self.figure.canvas.mpl_connect("close_event", lambda event: self.stop())

    def stop(self) -> None:
        """Stop the animated drawing (also done when the window closes)."""
        if self._player is not None and self._player.event_source is not None:
            self._player.event_source.stop()
