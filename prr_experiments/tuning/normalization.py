"""The objective of a tuning over one or several conditions, as pure functions.

**Normalized error.** In each condition ``c`` and replicate ``r`` the tuned controller's error
``e[c, r]`` (the ``--objective`` metric, e.g. ``position_err_rms_mm``) is divided by the error
of a fixed reference controller ``e_ref[c, r]`` on the same condition and seeds (by default PD
at its documented gains). The objective is the mean over conditions of each condition's mean
over its replicates::

    J = mean_c ( mean_r  |e[c, r]| / |e_ref[c, r]| )

Why a reference controller, not the move's size: conditions differ by orders of magnitude in
how hard they are (the paper's 20 ms move against a slow one, a 20 N step against none); a sum
of raw errors, or of errors divided by the move, would be the hardest condition's error alone.
Divided by what a fixed controller achieves there, every condition weighs the same, ``J = 1``
means "as good as the reference on average", and the value is comparable between the tuned
controllers because the reference is the same for all of them. Each condition weighs the same
however many replicates it has (the inner mean).

**Without a reference** (``prr-tune`` on one condition, no ``--experiment`` or ``--condition``)
the error is not divided: ``J = mean_c mean_r |e[c, r]|``, the metric itself for one run.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class NormalizationError(ValueError):
    """The reference errors cannot normalize (a zero or non-finite reference error)."""


def check_references(references: Sequence[Sequence[float]], labels: Sequence[str]) -> None:
    """Refuse reference errors that cannot divide.

    Parameters
    ----------
    references : sequence of sequence of float
        ``references[c][r]``, the reference controller's error in condition ``c``, replicate
        ``r``.
    labels : sequence of str
        A label per condition, for the message.

    Raises
    ------
    NormalizationError
        If a condition has no replicate or a reference error is zero or not finite.
    """
    for label, values in zip(labels, references, strict=True):
        values = np.abs(np.asarray(values, dtype=float))
        if values.size == 0:
            raise NormalizationError(f"condition {label}: the reference has no replicate")
        bad = ~np.isfinite(values) | (values == 0.0)
        if bad.any():
            raise NormalizationError(
                f"condition {label}: the reference error is {float(values[bad][0])!r} in replicate "
                f"{int(np.flatnonzero(bad)[0])}; allowed: a finite, nonzero error (choose "
                "another --reference or another --objective)"
            )


def normalized_errors(
    errors: Sequence[Sequence[float]], references: Sequence[Sequence[float]] | None
) -> np.ndarray:
    """Each condition's mean over replicates of ``|error| / |reference error|``.

    Parameters
    ----------
    errors : sequence of sequence of float
        ``errors[c][r]``: the tuned controller's error in condition ``c``, replicate ``r``.
    references : sequence of sequence of float, or None
        ``references[c][r]``: the reference controller's error there (same seeds); None: no
        normalization (every reference error 1).

    Returns
    -------
    numpy.ndarray, shape (conditions,)
        The normalized error of each condition (dimensionless; the metric's unit without a
        reference).

    Raises
    ------
    ValueError
        If the numbers of conditions or of a condition's replicates differ.
    """
    if references is None:
        references = [np.ones(len(error)) for error in errors]
    if len(errors) != len(references):
        raise ValueError(
            f"{len(errors)} conditions of errors and {len(references)} of references: one each"
        )
    out = np.empty(len(errors))
    for c, (error, reference) in enumerate(zip(errors, references, strict=True)):
        error = np.abs(np.asarray(error, dtype=float))
        reference = np.abs(np.asarray(reference, dtype=float))
        if error.shape != reference.shape:
            raise ValueError(
                f"condition {c}: {error.size} replicates of errors and {reference.size} of "
                "references: the same replicates for both"
            )
        out[c] = float(np.mean(error / reference))
    return out


def mean_normalized_error(
    errors: Sequence[Sequence[float]], references: Sequence[Sequence[float]] | None
) -> float:
    """The objective ``J``: the mean over conditions of :func:`normalized_errors`."""
    return float(np.mean(normalized_errors(errors, references)))
