import math

import numpy as np
import pytest

from prr_experiments.tuning.normalization import (
    NormalizationError,
    check_references,
    mean_normalized_error,
    normalized_errors,
)


def test_each_condition_weighs_the_same_whatever_its_replicates():
    # Condition 0: one replicate, 2 / 4 = 0.5. Condition 1: three replicates,
    # (1/1 + 3/1 + 2/4) / 3 = 1.5. J = (0.5 + 1.5) / 2 = 1 (not the mean of all four ratios,
    # (0.5 + 1 + 3 + 0.5) / 4 = 1.25). Signs are dropped (signed maxima).
    errors = [[2.0], [1.0, -3.0, 2.0]]
    references = [[4.0], [1.0, 1.0, -4.0]]
    assert normalized_errors(errors, references) == pytest.approx([0.5, 1.5])
    assert mean_normalized_error(errors, references) == pytest.approx(1.0)


def test_mismatched_shapes_and_unusable_references_are_refused():
    with pytest.raises(ValueError, match="2 conditions of errors and 1 of references"):
        normalized_errors([[1.0], [1.0]], [[1.0]])
    with pytest.raises(ValueError, match="condition 0: 2 replicates of errors and 1"):
        normalized_errors([[1.0, 2.0]], [[1.0]])
    with pytest.raises(NormalizationError, match=r"condition b: the reference error is 0\.0 in"):
        check_references([[1.0], [2.0, 0.0]], ["a", "b"])
    with pytest.raises(NormalizationError, match="is nan in replicate 0"):
        check_references([[math.nan]], ["a"])
    check_references([np.array([1e-9, 3.0])], ["a"])  # small but nonzero is fine
