"""The discrete filters of the control loop, per leg and compiled: a backward difference and
a first-order low-pass. The sensor model's differenced velocity, the printed A-S law's
acceleration estimate and its replay in the decomposition all use these two, so that the
three agree to the bit."""

from __future__ import annotations

from prr_experiments._jit import jit


@jit(inline=True)
def backward_difference(value, previous, period, first):
    """``(value - previous) / period``, or 0 at the first sample (the run starts at rest)."""
    return 0.0 if first else (value - previous) / period


@jit(inline=True)
def low_pass(last_output, new_input, alpha):
    """One sample of the first-order low-pass ``alpha y + (1 - alpha) x``, with
    ``alpha = exp(-rate T)`` (exact for an input held over the period)."""
    return alpha * last_output + (1.0 - alpha) * new_input
