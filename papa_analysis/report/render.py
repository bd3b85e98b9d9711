"""Write sections as ``index.html`` (self-contained), ``report.md``, figures and tables.

The page is laid out for reading, on screen and printed: figures are shown at the size
they were drawn (in inches, so their text keeps its point size), every table longer than
:data:`COLLAPSE_ROWS` rows is folded into a ``<details>`` element with its CSV linked, and
wide tables scroll inside their own box on screen and wrap on paper, never the page. The
print stylesheet leaves folded tables out, so "Save as PDF" gives the readable document.
"""

from __future__ import annotations

import base64
import html
import io
import re
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure as MplFigure
from matplotlib.transforms import Bbox
from PIL import Image

from papa_analysis.report.document import (
    Code,
    DrawnFigure,
    Figure,
    Missing,
    Section,
    Table,
    Text,
)

#: Tables with more rows as shown (and text blocks with more lines) than this are folded
#: into ``<details>``, a table with its CSV linked.
COLLAPSE_ROWS = 15
#: Tables wider than this many columns and at most TRANSPOSE_ROWS long are shown transposed.
TRANSPOSE_COLUMNS = 8
TRANSPOSE_ROWS = 3
#: Resolution of the embedded PNGs: sharp when shown up to 1.5x their drawn size.
FIGURE_DPI = 150
#: Matplotlib style of every report figure: 8-9 pt text stays at 70 % or more of the
#: page's body text both on screen (figures shown 1.2x, body 15 px) and printed (10 pt).
FIGURE_STYLE = {
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 8,
    "figure.titlesize": 10,
}
#: A report figure's widest drawn size: the text width of an A4 page with 12 mm margins.
PAGE_WIDTH_IN = 7.2

CSS = """
*{box-sizing:border-box}
body{font-family:system-ui,-apple-system,Segoe UI,sans-serif;font-size:15px;color:#222;
line-height:1.45;margin:0}
main{max-width:62rem;margin:0 auto;padding:1em 1.2em 3em}
h1{border-bottom:2px solid #444;font-size:1.6em;margin:.3em 0}
h2{margin-top:1.8em;border-bottom:1px solid #bbb;font-size:1.3em}
h3{font-size:1.05em;margin:1.2em 0 .3em}
nav ol{display:flex;flex-wrap:wrap;gap:.2em 1.4em;list-style:none;padding:0;margin:.5em 0;
font-size:.9em}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;margin:.4em 0;font-size:.85em}
td,th{border:1px solid #ccc;padding:.15em .45em;text-align:left;vertical-align:top}
th{background:#f2f2f2}td.n{text-align:right;white-space:nowrap}
figure{margin:1em 0}figure img{display:block;width:calc(1.2*var(--w));max-width:100%;height:auto}
figcaption,.caption{color:#555;font-size:.88em}
pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:.8em}
details{margin:.5em 0}summary{cursor:pointer;color:#333}
.missing{background:#fff4e5;border-left:4px solid #f0a020;padding:.4em .8em}
.banner{background:#e8f0fe;border-left:4px solid #3a6fd8;padding:.6em 1em}
.facts{display:grid;grid-template-columns:repeat(auto-fit,minmax(16rem,1fr));gap:0 1.5em}
.headline{font-size:1.1em;font-weight:600}
.same{color:#137333}.differs{color:#b3261e}code{background:#f4f4f4;padding:0 .2em}
@page{size:A4;margin:12mm}
@media print{
body{font-size:10pt}main{max-width:none;padding:0}
h2{break-after:avoid;margin-top:1.2em}h3{break-after:avoid}
figure,.missing{break-inside:avoid}figure img{width:var(--w)}
.scroll{overflow:visible}table{font-size:7.5pt}td,th{padding:.05em .35em}
td{overflow-wrap:anywhere}td.n{white-space:normal}pre{white-space:pre-wrap;font-size:7.5pt}
details:not([open])>*:not(summary){display:none}
a{color:inherit;text-decoration:none}.print-hide{display:none}
}
"""


def write_outputs(out: Path, title: str, banner: str, sections: Sequence[Section]) -> None:
    """Write ``index.html``, ``report.md``, ``figures/`` and ``tables/`` under ``out``."""
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    html_parts = [
        f"<h1>{html.escape(title)}</h1>",
        f"<p class='banner'>{_inline(banner)}</p>",
        _toc(sections),
    ]
    md_parts = [f"# {title}", "", f"> {banner}", ""]
    for section in sections:
        html_parts.append(f"<section id='{section.key}'><h2>{html.escape(section.title)}</h2>")
        md_parts += [f"## {section.title}", ""]
        if section.paper_ref:
            html_parts.append(f"<p class='caption'>Paper: {html.escape(section.paper_ref)}</p>")
            md_parts += [f"*Paper: {section.paper_ref}*", ""]
        for block in section.blocks:
            h, m = _render_block(block, out)
            html_parts.append(h)
            md_parts += [m, ""]
        html_parts.append("</section>")
    page = (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body><main>"
        + "\n".join(html_parts)
        + "</main></body></html>\n"
    )
    (out / "index.html").write_text(page, encoding="utf-8")
    (out / "report.md").write_text("\n".join(md_parts) + "\n", encoding="utf-8")


def _toc(sections: Sequence[Section]) -> str:
    items = "".join(f"<li><a href='#{s.key}'>{html.escape(s.title)}</a></li>" for s in sections)
    return f"<nav aria-label='Contents'><ol>{items}</ol></nav>"


def _render_block(block: object, out: Path) -> tuple[str, str]:
    if isinstance(block, Text):
        return f"<p>{_inline(block.text)}</p>", block.text
    if isinstance(block, Code):
        pre = f"<pre>{html.escape(block.text)}</pre>"
        n = block.text.count("\n") + 1
        if n > COLLAPSE_ROWS:
            pre = f"<details><summary>As text, {n} lines</summary>{pre}</details>"
        return pre, f"```\n{block.text}\n```"
    if isinstance(block, Missing):
        text = f"Not computed: {block.what} — {block.why}"
        return (
            f"<p class='missing'>{_inline(text)}</p>",
            f"> **Not computed:** {block.what} — {block.why}",
        )
    if isinstance(block, Figure):
        return _render_figure(drawn(block), out)
    if isinstance(block, DrawnFigure):
        return _render_figure(block, out)
    if isinstance(block, Table):
        return _render_table(block, out)
    raise TypeError(f"cannot render {type(block).__name__}")


def drawn(block: Figure) -> DrawnFigure:
    """Draw ``block``'s figure to PNG and SVG bytes, cropped to its tight box, and close it."""
    figure = block.figure
    figure.set_dpi(FIGURE_DPI)
    # One raster draw lays the figure out (its layout engine runs as it draws) and paints
    # the PNG's pixels; the tight box is measured from that draw and the PNG cut from it.
    # ``savefig(bbox_inches="tight")`` would draw every figure twice more, measuring every
    # text again.
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    tight = figure.get_tightbbox(canvas.get_renderer())
    box = tight.padded(plt.rcParams["savefig.pad_inches"])
    figure.set_layout_engine("none")
    png = io.BytesIO()
    if _inside(tight, figure):
        _cut(canvas, box).save(png, format="png", dpi=(FIGURE_DPI, FIGURE_DPI))
    else:  # drawn partly off the canvas (a legend put beside the axes): draw it again
        figure.savefig(png, format="png", dpi=FIGURE_DPI, bbox_inches=box)
    svg = io.BytesIO()
    figure.savefig(svg, format="svg", bbox_inches=box)
    plt.close(figure)
    return DrawnFigure(block.name, png.getvalue(), svg.getvalue(), block.caption)


def _inside(box: Bbox, figure: MplFigure) -> bool:
    """Whether ``box`` (inches) lies on the figure's canvas."""
    width, height = figure.get_size_inches()
    return box.x0 >= 0 and box.y0 >= 0 and box.x1 <= width and box.y1 <= height


def _cut(canvas: FigureCanvasAgg, box: Bbox) -> Image.Image:
    """The canvas's pixels under ``box`` (inches); where the box overhangs the canvas (its
    padding), the figure's background colour, as ``savefig`` paints it there."""
    dpi = canvas.figure.dpi
    pixels = Image.fromarray(np.asarray(canvas.buffer_rgba()))
    left, top = round(box.x0 * dpi), pixels.height - round(box.y1 * dpi)
    size = (round(box.x1 * dpi) - left, pixels.height - round(box.y0 * dpi) - top)
    background = tuple(round(255 * c) for c in to_rgba(canvas.figure.get_facecolor()))
    out = Image.new("RGBA", size, background)
    out.paste(pixels, (-left, -top))
    return out


def _render_figure(block: DrawnFigure, out: Path) -> tuple[str, str]:
    (out / "figures" / f"{block.name}.png").write_bytes(block.png)
    (out / "figures" / f"{block.name}.svg").write_bytes(block.svg)
    buffer = io.BytesIO(block.png)
    width_px, height_px = Image.open(buffer).size
    # Shown 1.2x its drawn size on screen (CSS inches), at its drawn size on paper; never
    # wider than the text column, so a figure cannot widen the page.
    width_in = width_px / FIGURE_DPI
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    cap = html.escape(block.caption)
    h = (
        f"<figure><img style='--w:{width_in:.2f}in' alt='{cap}' width='{width_px}' "
        f"height='{height_px}' src='data:image/png;base64,{data}'>"
        f"<figcaption>{cap} <a class='print-hide' href='figures/{block.name}.svg'>"
        "(SVG, zoomable)</a></figcaption></figure>"
    )
    return h, f"![{block.caption}](figures/{block.name}.png)\n\n*{block.caption}*"


def _render_table(block: Table, out: Path) -> tuple[str, str]:
    csv = f"tables/{block.name}.csv"
    block.data.to_csv(out / csv, index=False)
    shown = _formatted(block.data, block.float_format)
    grid, n = _html_table(block.data, shown)
    caption = html.escape(block.caption)
    link = f"<a href='{csv}'>{csv}</a>"
    if n > COLLAPSE_ROWS and block.fold:
        h = (
            f"<details><summary>{caption} — {len(shown)} rows ({link})</summary>"
            f"<div class='scroll'>{grid}</div></details>"
        )
        md = f"*{block.caption}* — {len(shown)} rows in [`{csv}`]({csv})"
    else:
        h = f"<p class='caption'>{caption} ({link})</p><div class='scroll'>{grid}</div>"
        md = f"*{block.caption}* (`{csv}`)\n\n{_markdown_table(shown)}"
    return h, md


def _html_table(data: pd.DataFrame, shown: pd.DataFrame) -> tuple[str, int]:
    """The table's HTML and its number of rows as shown.

    Numbers align right and headers may break after underscores; a wide table of a few
    rows (an ANOVA line, a fit) is turned on its side, so it reads down the page instead of
    running off it.
    """
    numeric = [pd.api.types.is_numeric_dtype(data[c].dtype) for c in data.columns]
    if len(shown.columns) > TRANSPOSE_COLUMNS and len(shown) <= TRANSPOSE_ROWS:
        header = ["column", *(str(i + 1) for i in range(len(shown)))]
        body = [[str(c), *map(str, shown[c])] for c in shown.columns]
        kinds = [[False, *([num] * len(shown))] for num in numeric]
    else:
        header = [str(c) for c in shown.columns]
        body = [[str(v) for v in row] for row in shown.itertuples(index=False)]
        kinds = [numeric] * len(body)
    head = "".join(f"<th>{html.escape(h).replace('_', '_<wbr>')}</th>" for h in header)
    rows = "".join(
        "<tr>" + "".join(_cell(v, num) for v, num in zip(row, kind, strict=True)) + "</tr>"
        for row, kind in zip(body, kinds, strict=True)
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>", len(body)


def _cell(value: str, numeric: bool) -> str:
    css = "n" if numeric else value if value in ("same", "differs") else ""
    attr = f" class='{css}'" if css else ""
    return f"<td{attr}>{html.escape(value)}</td>"


def _formatted(df: pd.DataFrame, float_format: str) -> pd.DataFrame:
    out = df.copy()
    for col in out.columns:
        if pd.api.types.is_float_dtype(out[col].dtype):
            out[col] = out[col].map(lambda v: "" if pd.isna(v) else float_format.format(v))
    return out.astype(object).where(out.notna(), "")


def _markdown_table(df: pd.DataFrame) -> str:
    header = "| " + " | ".join(str(c) for c in df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    rows = [
        "| " + " | ".join(str(v).replace("|", "\\|") for v in row) + " |"
        for row in df.itertuples(index=False)
    ]
    return "\n".join([header, rule, *rows])


def _inline(text: str) -> str:
    escaped = html.escape(text)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    # emphasis only where the stars hug words, so "x ** 2 * y" stays arithmetic
    return re.sub(r"(?<![\w*])\*(?=[^\s*])([^*]+?)(?<=[^\s*])\*(?![\w*])", r"<em>\1</em>", escaped)
