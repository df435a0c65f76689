"""The scenarios' figure helpers (:mod:`orchestrate.plotting`), which import matplotlib when a
figure is drawn, not when the scenarios are listed (``orchestrate list``)."""

from __future__ import annotations


def new_figure(*args, **kwargs):
    from ...plotting import new_figure

    return new_figure(*args, **kwargs)


def legend_outside(*args, **kwargs):
    from ...plotting import legend_outside

    return legend_outside(*args, **kwargs)


def save_figure(*args, **kwargs):
    from ...plotting import save_figure

    return save_figure(*args, **kwargs)
