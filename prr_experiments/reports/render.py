"""One renderer for every report: a title and a list of :class:`Section` s, to Markdown and to
self-contained HTML (figures inlined as base64 PNG).

A section holds blocks in reading order: a paragraph (``str``; it may span several lines,
which Markdown joins), a list item (a ``str`` starting with ``"- "``; consecutive items form
one list), a table (:class:`pandas.DataFrame`, cells formatted by :func:`format_value`) or a
:class:`Figure`.
"""

from __future__ import annotations

import base64
import html
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

BULLET = "- "


@dataclass(frozen=True)
class Figure:
    """An image of the report.

    Parameters
    ----------
    path : str
        The PNG file, relative to the report folder.
    caption : str or None
        Alternative text; the file name when None.
    """

    path: str
    caption: str | None = None

    @property
    def alt(self) -> str:
        return self.caption if self.caption is not None else self.path


Block = str | pd.DataFrame | Figure


@dataclass
class Section:
    """A part of a report: an optional ``##`` heading and its blocks, in reading order.

    Parameters
    ----------
    heading : str or None
        None for the lead, the text between the title and the first heading.
    blocks : list of str, pandas.DataFrame or Figure
        Paragraphs, list items, tables and figures.
    """

    heading: str | None
    blocks: list[Block] = field(default_factory=list)


def format_value(value) -> str:
    """A table cell or a number in a sentence: floats to 4 significant digits, NaN as ``-``.

    Whole floats print without a decimal point (``5000.0`` -> ``5000``); anything else is
    ``str(value)``.
    """
    if isinstance(value, float | np.floating):
        if math.isnan(value):
            return "-"
        if float(value).is_integer() and abs(value) < 1e9:
            return str(int(value))
        return f"{value:.4g}"
    return str(value)


def _grouped(blocks: list[Block]) -> list[Block | list[str]]:
    """The blocks with each run of consecutive list items gathered into one list."""
    grouped: list[Block | list[str]] = []
    for block in blocks:
        if isinstance(block, str) and block.startswith(BULLET):
            if grouped and isinstance(grouped[-1], list):
                grouped[-1].append(block)
            else:
                grouped.append([block])
        else:
            grouped.append(block)
    return grouped


def _markdown_cell(text: str) -> str:
    # A pipe or a line break inside a cell would end the cell or the table row.
    return text.replace("|", "\\|").replace("\n", " ")


def _markdown_row(cells: list[str]) -> str:
    return "|" + "|".join(f" {cell} " if cell else " " for cell in cells) + "|"


def markdown_table(table: pd.DataFrame) -> str:
    """A pipe table: a header row, a rule, one row per table row."""
    header = _markdown_row([_markdown_cell(str(column)) for column in table.columns])
    rule = _markdown_row(["---"] * len(table.columns))
    body = [
        _markdown_row([_markdown_cell(format_value(value)) for value in row])
        for row in table.itertuples(index=False)
    ]
    return "\n".join([header, rule, *body])


def render_markdown(title: str, sections: list[Section]) -> str:
    """The report as Markdown: ``# title``, then each section; blocks end with a blank line."""
    lines = [f"# {title}", ""]
    for section in sections:
        if section.heading is not None:
            lines += [f"## {section.heading}", ""]
        for block in _grouped(section.blocks):
            if isinstance(block, list):
                lines += [*block, ""]
            elif isinstance(block, str):
                lines += [block, ""]
            elif isinstance(block, pd.DataFrame):
                lines += [markdown_table(block), ""]
            else:
                lines += [f"![{block.alt}]({block.path})", ""]
    return "\n".join(lines)


def render_html(title: str, sections: list[Section], report_dir: Path) -> str:
    """The report as one HTML page, figures read from ``report_dir`` and inlined."""
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
        "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
        "padding:0.2em 0.5em;font-size:0.9em}img{max-width:100%}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    for section in sections:
        if section.heading is not None:
            parts.append(f"<h2>{html.escape(section.heading)}</h2>")
        for block in _grouped(section.blocks):
            if isinstance(block, list):
                items = "".join(f"<li>{html.escape(item[len(BULLET) :])}</li>" for item in block)
                parts.append(f"<ul>{items}</ul>")
            elif isinstance(block, str):
                parts.append(f"<p>{html.escape(block)}</p>")
            elif isinstance(block, pd.DataFrame):
                parts.append(block.map(format_value).to_html(index=False, escape=True))
            else:
                data = base64.b64encode((Path(report_dir) / block.path).read_bytes()).decode()
                parts.append(
                    f"<img alt='{html.escape(block.alt)}' src='data:image/png;base64,{data}'>"
                )
    parts.append("</body></html>")
    return "\n".join(parts)
