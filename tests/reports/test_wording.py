"""Every report words a ratio and an interval the same way."""

from prr_experiments.reports.wording import percent_change, with_interval


def test_a_ratio_is_worded_as_its_signed_change_or_in_words():
    assert percent_change(0.93) == "-7.0 %" and percent_change(1.02) == "+2.0 %"
    assert percent_change(0.93, words=True) == "7.0 % smaller"
    assert percent_change(1.02, words=True) == "2.0 % larger"
    # No change, and a change that rounds to none, read as no change.
    assert percent_change(1.0) == "+0.0 %" and percent_change(1.0, words=True) == "0.0 % smaller"
    assert percent_change(0.99996) == "-0.0 %"
    assert percent_change(218.2) == "+21720.0 %"


def test_an_interval_is_the_value_then_its_ends_in_brackets():
    assert with_interval(0.9743, 0.95249, 0.985) == "0.974 [0.952, 0.985]"
    assert with_interval(-6.44, -8.1, -4.75, digits=1) == "-6.4 [-8.1, -4.8]"
