"""Products of the small matrices of the compiled core (3x3, 3x6, 6x6, 3x12).

numba compiles ``a @ b`` on arrays into a BLAS call, whose fixed cost (about 0.25 us on this
project's machine) is thirty times that of the arithmetic on a 3x3 matrix; these loops cost
the arithmetic and one allocation. Shapes are not checked (the callers' shapes are fixed).
"""

from __future__ import annotations

import numpy as np

from prr_experiments._jit import jit


@jit(inline=True)
def mat_vec(a, x):
    """``a @ x`` for ``a`` (m, n) and ``x`` (n,): a new (m,) array."""
    rows, cols = a.shape
    out = np.empty(rows)
    for r in range(rows):
        total = 0.0
        for c in range(cols):
            total += a[r, c] * x[c]
        out[r] = total
    return out


@jit(inline=True)
def mat_t_vec(a, x):
    """``a.T @ x`` for ``a`` (m, n) and ``x`` (m,): a new (n,) array."""
    rows, cols = a.shape
    out = np.zeros(cols)
    for r in range(rows):
        value = x[r]
        for c in range(cols):
            out[c] += a[r, c] * value
    return out


@jit(inline=True)
def mat_mat(a, b):
    """``a @ b`` for ``a`` (m, k) and ``b`` (k, n): a new (m, n) array."""
    rows, inner = a.shape
    cols = b.shape[1]
    out = np.zeros((rows, cols))
    for r in range(rows):
        for j in range(inner):
            value = a[r, j]
            for c in range(cols):
                out[r, c] += value * b[j, c]
    return out


@jit(inline=True)
def mat_mat_t(a, b):
    """``a @ b.T`` for ``a`` (m, k) and ``b`` (n, k): a new (m, n) array."""
    rows, inner = a.shape
    cols = b.shape[0]
    out = np.empty((rows, cols))
    for r in range(rows):
        for c in range(cols):
            total = 0.0
            for j in range(inner):
                total += a[r, j] * b[c, j]
            out[r, c] = total
    return out
