"""matplotlib for every figure, imported lazily (headless backend), and title wrapping."""

from __future__ import annotations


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
