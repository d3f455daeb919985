"""One renderer for every report: a title and a list of :class:`Section` s, to Markdown, and
from that same Markdown to one self-contained HTML page (markdown-it-py with tables and
footnotes; figures and animations inlined as base64); :func:`write_pages` writes both.

A section holds blocks in reading order: a paragraph (``str``; it may span several lines,
which Markdown joins), a list item (a ``str`` starting with ``"- "``; consecutive items form
one list), a table (:class:`pandas.DataFrame`, cells formatted by :func:`format_value`) or a
:class:`Figure`. Paragraphs and list items are Markdown (code spans, emphasis, footnote
references); table cells are data and are escaped.
"""

from __future__ import annotations

import base64
import html
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from markdown_it import MarkdownIt
from mdit_py_plugins.footnote import footnote_plugin

from prr_experiments.io import write_atomic, write_parquet

BULLET = "- "
#: The pages of every report folder: the Markdown and the HTML page made from it.
MARKDOWN_PAGE = "report.md"
HTML_PAGE = "report.html"

#: The width a figure is shown at on the page (CSS px; the page's text column is about this
#: wide, and ``img { max-width: 100% }`` shrinks a wider image to it), and the width a figure is
#: drawn at so that a label of :data:`FIGURE_FONT_PT` is at least 9 pt there
#: (:func:`displayed_points`).
PAGE_WIDTH_PX = 800
PAGE_WIDTH_IN = 8.0
FIGURE_FONT_PT = 9.5
#: CSS pixels per point (96 px to the inch, 72 pt to the inch).
CSS_PX_PER_PT = 96 / 72

#: Media types of the files a report can embed, by suffix.
MEDIA_TYPES = {".png": "image/png", ".gif": "image/gif", ".svg": "image/svg+xml"}

#: The page's stylesheet: readable line length on screen, no clipped tables or figures when
#: printed.
STYLESHEET = """
body { font: 16px/1.5 system-ui, -apple-system, "Segoe UI", sans-serif; color: #1d1d1f;
       max-width: 62em; margin: 2em auto; padding: 0 1em; }
h1 { font-size: 1.7em; line-height: 1.2; }
h2 { font-size: 1.3em; margin-top: 2em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
code { font: 0.9em ui-monospace, SFMono-Regular, Menlo, monospace; background: #f3f3f5;
       padding: 0.1em 0.3em; border-radius: 3px; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.88em; display: block;
        overflow-x: auto; }
th, td { border: 1px solid #d0d0d5; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f5; }
tbody tr:nth-child(even) { background: #fafafb; }
img { max-width: 100%; height: auto; display: block; margin: 1em 0; }
.footnotes { font-size: 0.9em; color: #444; }
@media print {
  body { max-width: none; margin: 0; font-size: 11pt; }
  h2 { break-after: avoid; }
  table, img, li { break-inside: avoid; }
  table { display: table; overflow: visible; }
  a { color: inherit; text-decoration: none; }
}
"""


@dataclass(frozen=True)
class Figure:
    """An image of the report: a PNG figure or a GIF animation.

    Parameters
    ----------
    path : str
        The image file (a suffix of :data:`MEDIA_TYPES`), relative to the report folder.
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


def displayed_points(font_pt: float, image_width_px: int, dpi: float) -> float:
    """The size (CSS pt) at which a label of ``font_pt`` in an image ``image_width_px`` wide,
    drawn at ``dpi``, shows on the page: the page shrinks an image wider than
    :data:`PAGE_WIDTH_PX` to that width and never enlarges a narrower one."""
    shown_px = font_pt / 72 * dpi * min(1.0, PAGE_WIDTH_PX / image_width_px)
    return shown_px / CSS_PX_PER_PT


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


# Characters that start markup in a table cell: code, emphasis, a link or footnote ("[", its
# "]" is then plain), an autolink ("<"), the cell separator. An underscore only counts at a
# word boundary (x_err_max_mm is plain text, _x_ is emphasis).
_CELL_MARKUP = re.compile(r"([\\`*\[<|]|(?<!\w)_|_(?!\w))")
# A star between two word characters is a unit's product (N*m), never emphasis; Markdown
# would otherwise pair it with the next one ("N*m ... N*m" in italics).
_UNIT_STAR = re.compile(r"(?<=\w)\*(?=\w)")
_CODE_SPAN = re.compile(r"(`+)(?:.+?)\1", re.DOTALL)


def _markdown_cell(text: str) -> str:
    # A line break inside a cell would end the table row.
    return _CELL_MARKUP.sub(r"\\\1", text).replace("\n", " ")


def prose(text: str) -> str:
    """A paragraph or list item as written, with every unit star (``N*m``) escaped outside
    code spans, so that only intended emphasis (``**bold**``) is emphasis."""
    parts, start = [], 0
    for span in _CODE_SPAN.finditer(text):
        parts += [_UNIT_STAR.sub(r"\\*", text[start : span.start()]), span.group(0)]
        start = span.end()
    parts.append(_UNIT_STAR.sub(r"\\*", text[start:]))
    return "".join(parts)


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
                lines += [*map(prose, block), ""]
            elif isinstance(block, str):
                lines += [prose(block), ""]
            elif isinstance(block, pd.DataFrame):
                lines += [markdown_table(block), ""]
            else:
                lines += [f"![{_markdown_cell(block.alt)}]({block.path})", ""]
    return "\n".join(lines)


def data_uri(path: Path) -> str:
    """The file as a ``data:`` URI (its media type from :data:`MEDIA_TYPES`).

    Raises
    ------
    ValueError
        If the suffix is not one of :data:`MEDIA_TYPES`.
    """
    path = Path(path)
    media_type = MEDIA_TYPES.get(path.suffix.lower())
    if media_type is None:
        raise ValueError(
            f"figure {str(path)!r} is not allowed: its suffix must be one of {list(MEDIA_TYPES)}"
        )
    return f"data:{media_type};base64,{base64.b64encode(path.read_bytes()).decode()}"


def _inline_image(renderer, tokens, idx, options, env) -> str:
    """markdown-it's image rule, with the file read from the report folder and inlined."""
    token = tokens[idx]
    token.attrSet("src", data_uri(Path(env["report_dir"]) / token.attrGet("src")))
    return renderer.image(tokens, idx, options, env)


def _parser() -> MarkdownIt:
    # CommonMark with GitHub's pipe tables and footnotes; raw HTML off: a report's text is
    # never markup of its own.
    parser = MarkdownIt("commonmark", {"html": False}).enable("table").use(footnote_plugin)
    parser.add_render_rule("image", _inline_image)
    return parser


def markdown_to_html(title: str, markdown: str, report_dir: Path) -> str:
    """A Markdown report as one standalone HTML page.

    Parameters
    ----------
    title : str
        The page's ``<title>``.
    markdown : str
        The report (:func:`render_markdown`); its images are paths relative to ``report_dir``.
    report_dir : pathlib.Path
        The folder the images are read from, to be inlined as ``data:`` URIs.

    Returns
    -------
    str
        The page: the stylesheet, the rendered body; no reference to any other file.
    """
    body = _parser().render(markdown, {"report_dir": Path(report_dir)})
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}</title>\n<style>{STYLESHEET}</style>\n</head>\n"
        f"<body>\n{body}</body>\n</html>\n"
    )


def render_html(title: str, sections: list[Section], report_dir: Path) -> str:
    """The report as one HTML page: :func:`render_markdown` through :func:`markdown_to_html`,
    figures read from ``report_dir`` and inlined."""
    return markdown_to_html(title, render_markdown(title, sections), report_dir)


def page_title(markdown: str) -> str:
    """The title of a report's Markdown: its first line, ``# <title>``.

    Raises
    ------
    ValueError
        If the first line is not a level-1 heading.
    """
    first = markdown.split("\n", 1)[0]
    if not first.startswith("# "):
        raise ValueError(
            f"a report's first line is {first!r}, which is not allowed: it must be its title, "
            "'# <title>'"
        )
    return first.removeprefix("# ")


def write_pages(folder: Path, markdown: str) -> tuple[Path, Path]:
    """Write a report's two pages into ``folder``, each atomically: :data:`MARKDOWN_PAGE` and
    the self-contained :data:`HTML_PAGE` made from it.

    Parameters
    ----------
    folder : pathlib.Path
        The report folder; it holds the figures the Markdown names (inlined into the page).
    markdown : str
        The report (:func:`render_markdown`); its first line is its title (:func:`page_title`).

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The Markdown and the HTML page.
    """
    folder = Path(folder)
    # The page first: a figure that cannot be inlined stops the report before either is written.
    page = markdown_to_html(page_title(markdown), markdown, folder)
    return (
        write_atomic(folder / MARKDOWN_PAGE, lambda path: path.write_text(markdown, "utf-8")),
        write_atomic(folder / HTML_PAGE, lambda path: path.write_text(page, "utf-8")),
    )


def write_ratio_tables(folder: Path, ratios: pd.DataFrame, condition: str) -> Path:
    """Create the report ``folder`` and write its ratio tables into it, each atomically:
    ``ratios.csv`` and ``ratios.parquet`` (the ``condition`` column as text, as a mixed-type
    column cannot be stored otherwise).

    Returns
    -------
    pathlib.Path
        The folder.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    write_atomic(folder / "ratios.csv", lambda tmp: ratios.to_csv(tmp, index=False))
    write_parquet(folder / "ratios.parquet", ratios.astype({condition: str}))
    return folder
