"""The thumb-base search: which base gives the hand the most opposable thumb.

A space of candidate bases (:mod:`~mjhand.search.space`, TOML) is cut down by a reach screen
(:mod:`~mjhand.search.screen`); the Thumb Opposability Index of each base left is measured
and the Kapandji test verifies them (:mod:`~mjhand.search.task`, on worker processes) in the
grid search (:mod:`~mjhand.search.grid`), whose verifications a resumable SQLite journal
keeps (:mod:`~mjhand.search.journal`). :mod:`mjhand.search.optimiser` searches the same
space by differential evolution (imported from there: it loads ``scipy.optimize``). Both
return a :class:`SearchResult` (:mod:`~mjhand.search.results`), written as CSV, JSON and
maps (:mod:`~mjhand.search.write`, :mod:`~mjhand.search.plots`).

The thumb-axis search (:mod:`~mjhand.search.axes`) keeps the base and searches the thumb's
joint axes and pulp instead, scoring each set by the real Kapandji test, the clinical score
and the TOI, and keeps their Pareto front (:mod:`~mjhand.search.pareto`).
"""

from mjhand.errors import SpaceError
from mjhand.search.axes import AxisResult, run_axes
from mjhand.search.axes_files import write_axes
from mjhand.search.axis_space import AxisSpace
from mjhand.search.grid import run_search
from mjhand.search.pareto import pareto_front
from mjhand.search.results import STATUSES, Row, SearchResult
from mjhand.search.screen import ReachScreen
from mjhand.search.space import (
    Interval,
    SearchSpace,
    default_space,
    load_space,
    parse_space,
)
from mjhand.search.task import VerifyTask, verify_task
from mjhand.search.write import top_table, write_search

__all__ = [
    "STATUSES",
    "AxisResult",
    "AxisSpace",
    "Interval",
    "ReachScreen",
    "Row",
    "SearchResult",
    "SearchSpace",
    "SpaceError",
    "VerifyTask",
    "default_space",
    "load_space",
    "pareto_front",
    "parse_space",
    "run_axes",
    "run_search",
    "top_table",
    "verify_task",
    "write_axes",
    "write_search",
]
