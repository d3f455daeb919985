"""The one renderer of reports: blocks in reading order, to Markdown and to HTML."""

import base64
import math
import re

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from prr_experiments.io import write_figure
from prr_experiments.reports.render import (
    Figure,
    Section,
    data_uri,
    format_value,
    markdown_table,
    markdown_to_html,
    page_title,
    prose,
    render_html,
    render_markdown,
    write_pages,
)


def test_number_formats():
    assert format_value(5000.0) == "5000"
    assert format_value(0.000696912) == "0.0006969"
    assert format_value(123456.7) == "1.235e+05"
    assert format_value(math.nan) == "-"
    assert format_value(3) == "3" and format_value("as") == "as" and format_value(True) == "True"


def test_markdown_keeps_reading_order_and_separates_lists_from_paragraphs():
    sections = [
        Section(None, ["Lead line one,\nline two."]),
        Section(
            "Results",
            ["Intro.", "- first", "- second", "After the list.", pd.DataFrame({"a": [1.5]})],
        ),
        Section("Figures", [Figure("figures/f.png", "Figure 1: f"), Figure("g.png")]),
    ]
    assert render_markdown("Title", sections) == (
        "# Title\n\nLead line one,\nline two.\n\n"
        "## Results\n\nIntro.\n\n- first\n- second\n\nAfter the list.\n\n"
        "| a |\n| --- |\n| 1.5 |\n\n"
        "## Figures\n\n![Figure 1: f](figures/f.png)\n\n![g.png](g.png)\n"
    )


def test_markdown_table_cells_cannot_break_the_table():
    table = pd.DataFrame({"": ["row"], "reason": ["a | b\nc"], "empty": [""]})
    assert markdown_table(table).splitlines() == [
        "| | reason | empty |",
        "| --- | --- | --- |",
        "| row | a \\| b c | |",
    ]


def _write_plot(path):
    figure, axes = plt.subplots()
    axes.plot([0, 1], [1, 0])
    write_figure(path, figure)
    plt.close(figure)


def test_html_is_self_contained_and_in_reading_order(tmp_path):
    _write_plot(tmp_path / "plot.png")
    sections = [Section("S & T", ["p <1>", "- item", "p2", Figure("plot.png")])]
    page = render_html("Report", sections, tmp_path)
    inline = base64.b64encode((tmp_path / "plot.png").read_bytes()).decode()
    assert f'<img src="data:image/png;base64,{inline}" alt="plot.png" />' in page
    assert "<title>Report</title>" in page and "<h1>Report</h1>" in page
    body = page.split("<h2>S &amp; T</h2>", 1)[1]
    positions = [body.index(part) for part in ("<p>p &lt;1&gt;</p>", "<li>item</li>")]
    positions += [body.index("<p>p2</p>"), body.index("<img")]
    assert positions == sorted(positions)
    # Nothing but inlined data: no file, no network.
    assert not re.search(r"""(src|href)=["'](?!data:|#)""", page)


def test_html_renders_the_markdown_it_is_made_from(tmp_path):
    sections = [
        Section(
            None,
            [
                "Run `prr-run` for **simulation only** results[^n], 24.08 N*m and 0.96 N*m.",
                "[^n]: A footnote.",
            ],
        ),
        Section("T", [pd.DataFrame({"key": ["x_err_max_mm", "*a* | `b`"], "v": [1.5, 2.0]})]),
    ]
    page = render_html("Title", sections, tmp_path)
    assert "<code>prr-run</code>" in page and "<strong>simulation only</strong>" in page
    # A unit's star is a star, never the start of emphasis.
    assert "24.08 N*m and 0.96 N*m." in page and "<em>" not in page
    assert 'class="footnote-ref"' in page and "A footnote." in page
    # Table cells are data: their stars, backticks and pipes are shown as typed.
    rows = re.findall(r"<tr>(.*?)</tr>", page, re.DOTALL)
    assert len(rows) == 3
    assert "<td>*a* | `b`</td>" in rows[2] and "<td>x_err_max_mm</td>" in rows[1]


def test_prose_escapes_unit_stars_outside_code_spans_only():
    assert prose("5 N*m, **bold**, `a*b`") == "5 N\\*m, **bold**, `a*b`"


def test_gif_figures_are_inlined_as_gif_and_other_files_are_refused(tmp_path):
    (tmp_path / "a.gif").write_bytes(b"GIF89a")
    assert (
        data_uri(tmp_path / "a.gif")
        == "data:image/gif;base64," + base64.b64encode(b"GIF89a").decode()
    )
    (tmp_path / "a.bmp").write_bytes(b"BM")
    with pytest.raises(ValueError, match=r"figure '.*a\.bmp' is not allowed: its suffix must be"):
        data_uri(tmp_path / "a.bmp")


def test_write_pages_writes_the_markdown_and_the_page_made_from_it(tmp_path):
    _write_plot(tmp_path / "plot.png")
    markdown = render_markdown("A report", [Section("S", ["Text.", Figure("plot.png")])])
    written = write_pages(tmp_path, markdown)
    assert written == (tmp_path / "report.md", tmp_path / "report.html")
    assert (tmp_path / "report.md").read_text() == markdown
    assert (tmp_path / "report.html").read_text() == markdown_to_html(
        "A report", markdown, tmp_path
    )
    assert "<title>A report</title>" in (tmp_path / "report.html").read_text()
    # Atomic: no temporary file is left beside them.
    assert sorted(path.name for path in tmp_path.iterdir()) == [
        "plot.png",
        "report.html",
        "report.md",
    ]


def test_write_pages_writes_nothing_when_the_page_cannot_be_made(tmp_path):
    with pytest.raises(ValueError, match=r"a report's first line is 'Title', which is not allowed"):
        write_pages(tmp_path, "Title\n\nText.\n")
    markdown = render_markdown("R", [Section("S", [Figure("missing.png")])])
    with pytest.raises(FileNotFoundError, match="missing.png"):
        write_pages(tmp_path, markdown)
    assert list(tmp_path.iterdir()) == []
    assert page_title(markdown) == "R"
