"""The Pareto front of candidates scored on several objectives, every one to be maximised.

A candidate is *dominated* when another is at least as good on every objective and better on
one; the front is the candidates no other dominates. Equal score vectors dominate neither
other, so both stay on the front. Used by the thumb-axis search (:mod:`mjhand.search.axes`),
which keeps the front instead of one weighted sum of its scores.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def dominates(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether score vector ``a`` dominates ``b`` (all objectives maximised)."""
    u, v = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.all(u >= v) and np.any(u > v))


def pareto_front(scores: Sequence[Sequence[float]]) -> list[int]:
    """The indices of the non-dominated rows of ``scores`` (one row per candidate, one column
    per objective, all maximised), in their order."""
    table = np.asarray(scores, dtype=float)
    if table.size == 0:
        return []
    if table.ndim != 2 or not np.all(np.isfinite(table)):
        raise ValueError("pareto_front: accepted: a table of finite scores, one row each")
    # Row j dominates row i: j >= i everywhere and > somewhere.
    at_least = np.all(table[None, :, :] >= table[:, None, :], axis=2)
    better = np.any(table[None, :, :] > table[:, None, :], axis=2)
    dominated = np.any(at_least & better, axis=1)
    return [int(i) for i in np.flatnonzero(~dominated)]


def dominators(scores: Sequence[Sequence[float]], i: int) -> list[int]:
    """The indices of the rows of ``scores`` that dominate row ``i``."""
    table = np.asarray(scores, dtype=float)
    return [j for j in range(len(table)) if dominates(table[j], table[i])]
