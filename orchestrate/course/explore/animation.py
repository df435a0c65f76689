"""Render the explorer's drawing and plots to an animated GIF or an MP4 file.

GIFs are written with matplotlib's :class:`~matplotlib.animation.PillowWriter`
(Pillow is a dependency, so this always works), refined to use one shared
palette without dithering: frames then differ only where something moved and
Pillow stores just those rectangles, which keeps a README animation small.
MP4 needs ffmpeg (matplotlib's :class:`~matplotlib.animation.FFMpegWriter`);
without it :func:`render` raises :class:`AnimationError` saying so.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure
from PIL import Image

from ...files import atomic_path
from .model import ExplorerModel
from .scene import Scene

FORMATS = (".gif", ".mp4")


class AnimationError(ValueError):
    """An animation cannot be written as asked (format, writer, settings)."""


@dataclass(frozen=True)
class Rendered:
    """What :func:`render` wrote."""

    path: Path
    frames: int
    size: tuple[int, int]
    fps: float
    seconds: float
    bytes: int


class CompactGifWriter(animation.PillowWriter):
    """PillowWriter with one shared palette and no dithering (small, clean GIFs)."""

    def __init__(self, fps: float = 5, colors: int = 96, **kwargs) -> None:
        super().__init__(fps=fps, **kwargs)
        self.colors = colors

    def finish(self) -> None:
        frames = [frame.convert("RGB") for frame in self._frames]
        if not frames:
            raise AnimationError("no frames to write")
        # the palette comes from the first, middle and last frames side by side, so
        # colours that appear late (curves drawn progressively) have entries too
        sample = [frames[0], frames[len(frames) // 2], frames[-1]]
        width, height = frames[0].size
        montage = Image.new("RGB", (width * len(sample), height))
        for i, frame in enumerate(sample):
            montage.paste(frame, (i * width, 0))
        palette = montage.quantize(colors=self.colors, method=Image.Quantize.MEDIANCUT,
                                   dither=Image.Dither.NONE)
        indexed = [frame.quantize(palette=palette, dither=Image.Dither.NONE) for frame in frames]
        indexed[0].save(self.outfile, format="GIF", save_all=True, append_images=indexed[1:],
                        duration=int(round(1000 / self.fps)), loop=0)


def ffmpeg_available() -> bool:
    """Whether matplotlib can find ffmpeg (for MP4).

    Without an ffmpeg on PATH, the one bundled in the ``imageio-ffmpeg`` wheel (a
    project dependency) is used.
    """
    if not animation.writers.is_available("ffmpeg"):
        try:
            import imageio_ffmpeg
        except ImportError:
            return False
        import matplotlib

        matplotlib.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
    return animation.writers.is_available("ffmpeg")


def make_writer(path: Path, fps: float):
    """The writer for ``path``'s extension; AnimationError if it cannot be written."""
    suffix = path.suffix.lower()
    if suffix == ".gif":
        return CompactGifWriter(fps=fps)
    if suffix == ".mp4":
        if not ffmpeg_available():
            raise AnimationError(
                f"cannot write {path.name}: MP4 needs ffmpeg, which is not installed (not on PATH "
                "nor in rcParams['animation.ffmpeg_path']); install it (e.g. `apt-get install "
                "ffmpeg`) or write a GIF instead: -o " + path.with_suffix(".gif").name)
        return animation.FFMpegWriter(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    raise AnimationError(f"cannot write {path.name!r}: the file name must end in .gif or .mp4")


def layout(unit: str) -> tuple[tuple, list[tuple]]:
    """Figure rectangles of the drawing and the two time plots of an animation frame."""
    if unit == "quarter_car":
        return (0.005, 0.01, 0.38, 0.98), [(0.47, 0.57, 0.51, 0.36), (0.47, 0.10, 0.51, 0.36)]
    return (0.07, 0.11, 0.33, 0.80), [(0.50, 0.57, 0.48, 0.36), (0.50, 0.10, 0.48, 0.36)]


def build_figure(model: ExplorerModel, size: tuple[int, int], dpi: float,
                 exaggeration: float = 1.0) -> tuple[Figure, Scene]:
    """A figure of ``size`` pixels with the model's scene, curves drawn progressively."""
    width, height = size
    # a quarter pixel more so that matplotlib's truncation to whole pixels gives ``size``
    figure = Figure(figsize=((width + 0.25) / dpi, (height + 0.25) / dpi), dpi=dpi)
    drawing_rect, plot_rects = layout(model.unit)
    fontsize = 8 if height < 400 else 9
    scene = Scene(figure, model, drawing_rect, plot_rects, progressive=True,
                  exaggeration=exaggeration, fontsize=fontsize)
    return figure, scene


def frame_times(model: ExplorerModel, frames: int) -> np.ndarray:
    """Times of ``frames`` frames spread evenly over the simulated interval."""
    result = model.result
    return np.linspace(model.experiment.start_time, float(result.time[-1]), frames)


def render(model: ExplorerModel, path: str | Path, fps: float = 12.0, duration: float = 8.0,
           frames: int | None = None, size: tuple[int, int] = (640, 360), dpi: float = 80.0,
           exaggeration: float = 1.0) -> Rendered:
    """Write the animation of ``model``'s result (simulated first if needed).

    Parameters
    ----------
    path : str or Path
        ``.gif`` (always available) or ``.mp4`` (needs ffmpeg).
    fps : float
        Frames per second of the playback.
    duration : float
        Playback length [s]; the simulated interval is spread over it.
    frames : int, optional
        Number of frames (overrides ``duration``).
    size : (width, height)
        Frame size in pixels.
    dpi : float
        Resolution of the drawing (text and line sizes scale with it).
    exaggeration : float
        quarter_car: factor on the drawn displacements.

    Raises
    ------
    AnimationError
        Unknown format, no ffmpeg for MP4, or settings out of range.
    """
    path = Path(path)
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 0 < fps <= 60):
        raise AnimationError(f"fps {fps!r} must be a number in (0, 60]")
    if frames is None:
        if not (math.isfinite(duration) and duration > 0):
            raise AnimationError(f"duration {duration!r} must be a positive number of seconds")
        frames = max(2, int(round(fps * duration)))
    if not (isinstance(frames, int) and 2 <= frames <= 3000):
        raise AnimationError(f"frames {frames!r} must be a whole number from 2 to 3000")
    width, height = size
    if not (120 <= width <= 3840 and 90 <= height <= 2160):
        raise AnimationError(f"size {width}x{height} must be from 120x90 to 3840x2160 pixels")
    if not (20 <= dpi <= 600):
        raise AnimationError(f"dpi {dpi!r} must be from 20 to 600")
    writer = make_writer(path, fps)
    if model.result is None:
        model.simulate()
    began = time.perf_counter()
    figure, scene = build_figure(model, (width, height), dpi, exaggeration)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:  # tmp keeps the suffix: the writers go by it
        with writer.saving(figure, str(tmp), dpi):
            for t in frame_times(model, frames):
                scene.show(float(t))
                writer.grab_frame()
    return Rendered(path, frames, (width, height), float(fps), time.perf_counter() - began,
                    path.stat().st_size)
