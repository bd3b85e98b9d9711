"""Write sections as ``index.html`` (self-contained), ``report.md``, figures and tables."""

from __future__ import annotations

import base64
import html
import io
import re
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from papa_analysis.report.document import Code, Figure, Missing, Section, Table, Text

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{margin-top:2em;border-bottom:1px solid #bbb}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.2em .5em;text-align:right}th{background:#f2f2f2}
td:first-child,th:first-child{text-align:left}
figure{margin:1em 0}figcaption,.caption{color:#555;font-size:.9em}
img{max-width:100%}pre{background:#f7f7f7;padding:.6em;overflow-x:auto}
.missing{background:#fff4e5;border-left:4px solid #f0a020;padding:.4em .8em}
.banner{background:#e8f0fe;border-left:4px solid #3a6fd8;padding:.6em 1em}
.same{color:#137333}.differs{color:#b3261e}code{background:#f4f4f4;padding:0 .2em}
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
        html_parts.append(f"<h2 id='{section.key}'>{html.escape(section.title)}</h2>")
        md_parts += [f"## {section.title}", ""]
        if section.paper_ref:
            html_parts.append(f"<p class='caption'>Paper: {html.escape(section.paper_ref)}</p>")
            md_parts += [f"*Paper: {section.paper_ref}*", ""]
        for block in section.blocks:
            h, m = _render_block(block, out)
            html_parts.append(h)
            md_parts += [m, ""]
    page = (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>"
        + "\n".join(html_parts)
        + "</body></html>\n"
    )
    (out / "index.html").write_text(page, encoding="utf-8")
    (out / "report.md").write_text("\n".join(md_parts) + "\n", encoding="utf-8")


def _toc(sections: Sequence[Section]) -> str:
    items = "".join(f"<li><a href='#{s.key}'>{html.escape(s.title)}</a></li>" for s in sections)
    return f"<nav><ol>{items}</ol></nav>"


def _render_block(block: object, out: Path) -> tuple[str, str]:
    if isinstance(block, Text):
        return f"<p>{_inline(block.text)}</p>", block.text
    if isinstance(block, Code):
        return f"<pre>{html.escape(block.text)}</pre>", f"```\n{block.text}\n```"
    if isinstance(block, Missing):
        text = f"Not computed: {block.what} — {block.why}"
        return (
            f"<p class='missing'>{_inline(text)}</p>",
            f"> **Not computed:** {block.what} — {block.why}",
        )
    if isinstance(block, Figure):
        png = out / "figures" / f"{block.name}.png"
        buffer = io.BytesIO()
        block.figure.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
        png.write_bytes(buffer.getvalue())
        block.figure.savefig(out / "figures" / f"{block.name}.svg", bbox_inches="tight")
        plt.close(block.figure)
        data = base64.b64encode(buffer.getvalue()).decode("ascii")
        cap = html.escape(block.caption)
        h = (
            f"<figure><img alt='{cap}' src='data:image/png;base64,{data}'>"
            f"<figcaption>{cap}</figcaption></figure>"
        )
        return h, f"![{block.caption}](figures/{block.name}.png)\n\n*{block.caption}*"
    if isinstance(block, Table):
        block.data.to_csv(out / "tables" / f"{block.name}.csv", index=False)
        shown = _formatted(block.data, block.float_format)
        h = (
            f"<p class='caption'>{html.escape(block.caption)} "
            f"(<code>tables/{block.name}.csv</code>)</p>"
            + shown.to_html(index=False, escape=True, na_rep="", classes="data")
            .replace("<td>same</td>", "<td class='same'>same</td>")
            .replace("<td>differs</td>", "<td class='differs'>differs</td>")
        )
        return h, f"*{block.caption}* (`tables/{block.name}.csv`)\n\n{_markdown_table(shown)}"
    raise TypeError(f"cannot render {type(block).__name__}")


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
    return re.sub(r"\*([^*]+)\*", r"<em>\1</em>", escaped)
