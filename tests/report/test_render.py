"""Report figures drawn once to PNG and SVG (``render.drawn``), against ``savefig``."""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np
import pytest
from PIL import Image

from papa_analysis.report.document import Figure
from papa_analysis.report.render import FIGURE_DPI, drawn


def _figure(legend_outside: bool = False, facecolor: str = "white") -> plt.Figure:
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained", facecolor=facecolor)
    ax.plot([0, 1, 2], [2, 0, 1], label="a line")
    ax.set_title("a title")
    if legend_outside:
        ax.legend(loc="center left", bbox_to_anchor=(1.4, 0.5))
    return fig


def _savefig_tight(fig: plt.Figure) -> Image.Image:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=FIGURE_DPI, bbox_inches="tight")
    plt.close(fig)
    return Image.open(buffer).convert("RGB")


@pytest.mark.parametrize("legend_outside", [False, True])
def test_png_is_the_tight_figure_savefig_draws(legend_outside):
    expected = _savefig_tight(_figure(legend_outside))
    figure = _figure(legend_outside)
    out = drawn(Figure("f", figure, "caption"))
    png = Image.open(io.BytesIO(out.png)).convert("RGB")
    assert abs(png.width - expected.width) <= 2 and abs(png.height - expected.height) <= 2
    # PNG stores dots per metre
    assert png.info["dpi"] == pytest.approx((FIGURE_DPI, FIGURE_DPI), abs=0.1)
    # the same picture: the same share of ink, the legend's included when it is outside
    ink = [(np.asarray(im) < 128).any(axis=2).mean() for im in (png, expected)]
    assert ink[0] == pytest.approx(ink[1], rel=0.1)
    assert out.svg.startswith(b"<?xml")
    assert figure.number not in plt.get_fignums()  # drawn closes the figure


def test_the_padding_is_the_figure_background():
    out = drawn(Figure("f", _figure(facecolor="#ffe0c0"), "caption"))
    png = np.asarray(Image.open(io.BytesIO(out.png)).convert("RGB"))
    for corner in (png[0, 0], png[0, -1], png[-1, 0], png[-1, -1]):
        assert tuple(corner) == (0xFF, 0xE0, 0xC0)
