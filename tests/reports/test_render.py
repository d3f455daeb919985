"""The one renderer of reports: blocks in reading order, to Markdown and to HTML."""

import base64
import math

import matplotlib.pyplot as plt
import pandas as pd

from prr_experiments.io import write_figure
from prr_experiments.reports.render import (
    Figure,
    Section,
    format_value,
    markdown_table,
    render_html,
    render_markdown,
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


def test_html_is_self_contained_and_in_reading_order(tmp_path):
    figure, axes = plt.subplots()
    axes.plot([0, 1], [1, 0])
    write_figure(tmp_path / "plot.png", figure)
    plt.close(figure)
    sections = [Section("S & T", ["p <1>", "- item", "p2", Figure("plot.png")])]
    page = render_html("Report", sections, tmp_path)
    inline = base64.b64encode((tmp_path / "plot.png").read_bytes()).decode()
    assert f"<img alt='plot.png' src='data:image/png;base64,{inline}'>" in page
    body = page.split("<h2>S &amp; T</h2>", 1)[1]
    positions = [body.index(part) for part in ("<p>p &lt;1&gt;</p>", "<ul><li>item</li></ul>")]
    positions += [body.index("<p>p2</p>"), body.index("<img")]
    assert positions == sorted(positions)
