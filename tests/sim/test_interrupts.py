"""A Ctrl-C never lands inside a compiled call, and one that a callback dropped is not lost."""

from __future__ import annotations

import signal

import pytest

from prr_experiments.sim.interrupts import (
    compiled_calls,
    deferring_handler,
    interruptible,
    only_at_safe_points,
    raise_if_interrupted,
)


def test_a_ctrl_c_inside_a_compiled_call_is_raised_when_the_call_returns():
    reached = []
    with interruptible(), pytest.raises(KeyboardInterrupt):
        with compiled_calls():
            signal.raise_signal(signal.SIGINT)
            reached.append("the rest of the call")  # not interrupted in the middle
    assert reached == ["the rest of the call"]


def test_a_ctrl_c_outside_a_compiled_call_is_raised_at_once():
    reached = []
    with interruptible(), pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)
        reached.append("after the signal")
    assert reached == []


def test_a_ctrl_c_that_a_callback_dropped_is_raised_at_the_next_safe_point():
    with interruptible():
        try:  # what a weak-reference callback does with its exception
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            pass
        with pytest.raises(KeyboardInterrupt):
            raise_if_interrupted()
        with pytest.raises(KeyboardInterrupt), compiled_calls():
            pass


def test_the_previous_handler_and_a_clean_record_come_back_after_the_block():
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt), interruptible():
        signal.raise_signal(signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is before
    raise_if_interrupted()  # nothing pending, and no handler: nothing raised
    with compiled_calls():
        pass


def test_a_nested_block_keeps_the_outer_record():
    with interruptible():
        with interruptible():
            assert signal.getsignal(signal.SIGINT) is deferring_handler
            try:
                signal.raise_signal(signal.SIGINT)
            except KeyboardInterrupt:
                pass
        assert signal.getsignal(signal.SIGINT) is deferring_handler
        with pytest.raises(KeyboardInterrupt):
            raise_if_interrupted()


def test_inside_optunas_loop_a_ctrl_c_lands_only_at_a_safe_point():
    """prr-tune's ``study.optimize``: Optuna's bookkeeping runs to its end; the Ctrl-C comes
    at the next safe point (a trial's start, a compiled call's end), or when the loop ends."""
    reached = []
    with interruptible(), pytest.raises(KeyboardInterrupt), only_at_safe_points():
        signal.raise_signal(signal.SIGINT)
        reached.append("the bookkeeping after the signal")
        with compiled_calls():  # the next trial's simulation: raised as it returns
            reached.append("the simulation")
        reached.append("never")
    assert reached == ["the bookkeeping after the signal", "the simulation"]
    with interruptible(), pytest.raises(KeyboardInterrupt), only_at_safe_points():
        signal.raise_signal(signal.SIGINT)
        reached.append("the loop's last bookkeeping")  # raised when the loop ends
    assert reached[-1] == "the loop's last bookkeeping"
