"""matplotlib for every figure, imported lazily (headless backend), and title wrapping."""

from __future__ import annotations

from functools import cache


def _pyplot():  # noqa: ANN202
    import matplotlib

    if matplotlib.get_backend().lower() not in (
        "agg",
        "module://matplotlib_inline.backend_inline",
    ):
        try:
            matplotlib.use("Agg")
        except Exception:  # noqa: BLE001 - an interactive session keeps its backend
            pass
    import matplotlib.pyplot as plt

    return plt


def _wrap(text: str, width: int = 100) -> str:
    import textwrap

    return "\n".join(textwrap.fill(line, width) for line in text.splitlines())


TITLE_Y = 1.0
"""Axes titles at a fixed height (``set_title(..., y=TITLE_Y)``): matplotlib otherwise lays
every tick label out again to place them (a third of a figure's drawing time, measured)."""


def fixed_margins(fig, title: str = "", *, left: float = 0.8, right: float = 0.2,  # noqa: ANN001
                  bottom: float = 0.55, axes_title: bool = True,
                  **spacing: float) -> None:  # fmt: skip
    """Place the axes with fixed margins [inch] instead of a layout engine (which lays every
    tick label out again at each draw: a third of a figure's drawing time, measured):
    room at the top for the figure title ``title``'s lines (small type, 0.15 in each) and
    an axes title; ``spacing`` is ``hspace`` / ``wspace`` of ``subplots_adjust``."""
    width, height = fig.get_size_inches()
    lines = title.count("\n") + 1 if title else 0
    top = 0.12 + 0.15 * lines + (0.3 if axes_title else 0.0)
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, bottom=bottom / height,
                        top=1.0 - top / height, **spacing)  # fmt: skip


_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076"
                             "\u2077\u2078\u2079")  # fmt: skip


def plain_log_labels(*axes) -> None:  # noqa: ANN002
    """Label the log axes of ``axes`` in plain text with superscript digits (10⁻⁸, 2×10¹)
    instead of matplotlib's mathematical text (which parses each label anew in every
    figure: a fifth of the isolation figures' drawing time, measured).

    Each axis formatter that is matplotlib's default for a log scale
    (:class:`~matplotlib.ticker.LogFormatterSciNotation`, with whatever base and labelling
    the scale gave it) is wrapped: the labels shown, and where, are still its own, only
    written differently.  Any other formatter is left as it is.  Call it after the last
    change of scale (a new one brings its own formatters).
    """
    from matplotlib.ticker import LogFormatterSciNotation

    plain = _plain_formatter()
    for ax in axes:
        for axis in (ax.xaxis, ax.yaxis):
            if type(axis.get_major_formatter()) is LogFormatterSciNotation:
                axis.set_major_formatter(plain(axis.get_major_formatter()))
            if type(axis.get_minor_formatter()) is LogFormatterSciNotation:
                axis.set_minor_formatter(plain(axis.get_minor_formatter()))


@cache
def _plain_formatter() -> type:
    """The formatter class of :func:`plain_log_labels` (matplotlib imported when first
    needed): it asks the formatter it wraps for every label and rewrites it."""
    from matplotlib.ticker import Formatter

    class PlainLabels(Formatter):
        def __init__(self, inner: Formatter) -> None:
            self.inner = inner

        def set_axis(self, axis) -> None:  # noqa: ANN001
            super().set_axis(axis)
            self.inner.set_axis(axis)

        def set_locs(self, locs) -> None:  # noqa: ANN001
            self.inner.set_locs(locs)

        def __call__(self, x: float, pos: int | None = None) -> str:
            return _plain(self.inner(x, pos))

        def format_data(self, value: float) -> str:
            return self.inner.format_data(value)

        def format_data_short(self, value: float) -> str:
            return self.inner.format_data_short(value)

        def get_offset(self) -> str:
            return self.inner.get_offset()

    return PlainLabels


def _plain(label: str) -> str:
    """``$\\mathdefault{2\\times10^{-8}}$`` -> ``2×10⁻⁸`` (other labels unchanged)."""
    import re

    match = re.fullmatch(r"\$\\mathdefault\{(.*)\}\$", label)
    if match is None:
        return label
    body = match.group(1).replace(r"\times", "\u00d7")
    return re.sub(r"\^\{(-?\d+)\}", lambda m: m.group(1).translate(_SUPERSCRIPT), body)
